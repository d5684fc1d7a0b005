"""Writes a CostNet to the safetensors weights file read by the C++ engine (and reads it back)."""
from __future__ import annotations

import json
from typing import Dict, Optional, Tuple

import numpy as np
import torch

from . import safetensors_io
from .config import ARCHITECTURE, FORMAT_VERSION, CostNetConfig
from .model import CostNet


def state_dict_for_export(model: CostNet) -> Dict[str, torch.Tensor]:
    """The unfolded state_dict, minus training-only counters (num_batches_tracked) and the buffers
    that duplicate the config (normalisation, velocity scale: the config is their source of truth)."""
    out = {}
    for name, t in model.state_dict().items():
        if name.endswith("num_batches_tracked") or name in CostNet.NON_EXPORTED:
            continue
        out[name] = t
    return out


def save_weights(path: str, tensors: Dict[str, torch.Tensor], config_json: str, architecture: str,
                 format_version: int, dtype: str = "F32", extra_meta: Optional[Dict[str, str]] = None) -> None:
    """Writes a network's tensors (F32 or F16) with __metadata__ architecture, format_version and
    config (plus `extra_meta`): the file layout every network of the project shares."""
    np_dtype = {"F32": np.float32, "F16": np.float16}[dtype]
    arrays = {k: v.detach().cpu().numpy().astype(np_dtype) for k, v in tensors.items()}
    meta = {"architecture": architecture, "format_version": str(format_version), "config": config_json}
    meta.update(extra_meta or {})
    safetensors_io.save(path, arrays, meta)


def read_weights(path: str, architecture: str) -> Tuple[Dict[str, np.ndarray], Dict[str, object]]:
    """The tensors and the parsed config of a file written by save_weights(); ValueError when the
    file is of another architecture."""
    tensors, meta = safetensors_io.load(path)
    if meta.get("architecture") != architecture:
        raise ValueError(f"{path}: not a {architecture} file")
    return tensors, json.loads(meta["config"])


def load_state(model: torch.nn.Module, tensors: Dict[str, np.ndarray], path: str) -> torch.nn.Module:
    """Copies the file's tensors (as fp32) into the model's state_dict; ValueError for a name the
    model does not have. Returns the model in eval mode."""
    sd = model.state_dict()
    for k, v in tensors.items():
        if k not in sd:
            raise ValueError(f"{path}: unknown tensor {k}")
        sd[k] = torch.from_numpy(v.astype(np.float32))
    model.load_state_dict(sd)
    return model.eval()


def export(model: CostNet, path: str, dtype: str = "F32", extra_meta: Optional[Dict[str, str]] = None) -> None:
    """Writes `model` with its config in __metadata__ (plus `extra_meta`, e.g. the IMU calibration of
    the training data); dtype F32 or F16 (floats only)."""
    save_weights(path, state_dict_for_export(model), model.config.to_json(), ARCHITECTURE, FORMAT_VERSION, dtype,
                 extra_meta)


def load(path: str) -> CostNet:
    """Rebuilds a CostNet (fp32) from a weights file written by export()."""
    tensors, config = read_weights(path, ARCHITECTURE)
    return load_state(CostNet(CostNetConfig.from_dict(config)), tensors, path)

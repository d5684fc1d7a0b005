"""Writes a CostNet to the safetensors weights file read by the C++ engine (and reads it back)."""
from __future__ import annotations

from typing import Dict, Optional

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


def export(model: CostNet, path: str, dtype: str = "F32", extra_meta: Optional[Dict[str, str]] = None) -> None:
    """Writes `model` with its config in __metadata__ (plus `extra_meta`, e.g. the IMU calibration of
    the training data); dtype F32 or F16 (floats only)."""
    np_dtype = {"F32": np.float32, "F16": np.float16}[dtype]
    tensors = {k: v.detach().cpu().numpy().astype(np_dtype) for k, v in state_dict_for_export(model).items()}
    meta = {"architecture": ARCHITECTURE, "format_version": str(FORMAT_VERSION),
            "config": model.config.to_json()}
    meta.update(extra_meta or {})
    safetensors_io.save(path, tensors, meta)


def load(path: str) -> CostNet:
    """Rebuilds a CostNet (fp32) from a weights file written by export()."""
    tensors, meta = safetensors_io.load(path)
    if meta.get("architecture") != ARCHITECTURE:
        raise ValueError(f"{path}: not a {ARCHITECTURE} file")
    import json
    model = CostNet(CostNetConfig.from_dict(json.loads(meta["config"])))
    sd = model.state_dict()
    for k, v in tensors.items():
        sd[k] = torch.from_numpy(v.astype(np.float32))
    model.load_state_dict(sd)
    return model.eval()

#!/usr/bin/env python3
"""Writes the golden fixtures of the C++ parity tests into test/data/ (run once; commit the output).

For fixed seeds it builds small random CostNets (trunk_width 8 or 4, so files stay < 1 MB), exports
them (F32, and one F16 copy), draws realistic random inputs and writes, per model, a
``<name>_golden.safetensors`` with inputs and the expected outputs. Expected values are computed by
PyTorch in float64 from the exported (fp32 or fp16-rounded) weights, so they are the exact answer the
fp32 C++ engine approximates. Also writes standalone Conv2d / MaxPool2d / LSTM cases and
costnet_default_config.json (the Python defaults, read by `trav_bench inference`).

  /usr/bin/python3 training/make_golden.py [--out test/data]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import safetensors_io  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import export, load  # noqa: E402
from trav_costmap.model import CostNet, randomize_batchnorm  # noqa: E402


def realistic_patches(n: int, cfg: CostNetConfig, g: torch.Generator) -> torch.Tensor:
    """Random patches with each channel in its physical range (colour, slope [deg], flatness [m],
    height difference [m], valid mask); invalid cells have zero features, as the costmap fills them."""
    p = cfg.patch_size
    x = torch.rand(n, cfg.in_channels, p, p, generator=g)
    scale = [1.0, 1.0, 1.0, 45.0, 0.05, 0.15]
    for c in range(min(6, cfg.in_channels - 1)):
        x[:, c] *= scale[c]
    mask = (torch.rand(n, 1, p, p, generator=g) > 0.2).float()
    x[:, : cfg.in_channels - 1] *= mask
    x[:, cfg.in_channels - 1:] = mask
    return x


def make_model(cfg: CostNetConfig, seed: int) -> CostNet:
    torch.manual_seed(seed)
    model = CostNet(cfg)
    randomize_batchnorm(model, torch.Generator().manual_seed(seed + 1000))
    with torch.no_grad():  # a wider output spread than the default init (outputs away from 0.5)
        model.head.weight.mul_(4.0)
        model.head.bias.fill_(0.3)
    return model.eval()


def model_cases(model64: CostNet, cfg: CostNetConfig, g: torch.Generator, per_layer: bool) -> Dict[str, np.ndarray]:
    out: Dict[str, np.ndarray] = {}
    # (patches in the batch, outputs, sequence length)
    shapes = [(1, 1, 1), (1, 1, cfg.seq_len), (10, 6, cfg.seq_len), (7, 7, 1), (5, 3, 3), (40, 33, cfg.seq_len)]
    for k, (n, b, t) in enumerate(shapes):
        patches = realistic_patches(n, cfg, g)
        seq = torch.randint(0, n, (b, t), generator=g, dtype=torch.int32)
        if b == n and t == 1:
            seq = torch.arange(n, dtype=torch.int32).reshape(n, 1)
        vel = torch.tensor([torch.rand(1, generator=g).item() * 1.0,
                            (torch.rand(1, generator=g).item() - 0.5) * 4.0], dtype=torch.float64)
        with torch.no_grad():
            y = model64.forward_indexed(patches.double(), seq, vel)
        out[f"case{k}.patches"] = patches.numpy().astype(np.float32)
        out[f"case{k}.sequences"] = seq.numpy()
        out[f"case{k}.velocity"] = vel.numpy()
        out[f"case{k}.expected"] = y.numpy().astype(np.float32)
    if per_layer:
        patches = realistic_patches(9, cfg, g)
        vel = torch.tensor([[0.7, -0.9]], dtype=torch.float64)
        names = ["stem", "maxpool", "layer1", "layer2", "layer3", "layer4", "features"]
        with torch.no_grad():
            x = (patches.double() - model64.input_mean) / model64.input_std
            stages = model64.trunk.stages(x)
            four = model64.fourier_features(vel)
            u = model64.velocity_mlp(four)
        out["layers.patches"] = patches.numpy().astype(np.float32)
        out["layers.velocity"] = vel.numpy().reshape(2)
        for name, s in zip(names, stages):
            out[f"layers.{name}"] = s.numpy().astype(np.float32)
        out["layers.fourier"] = four.numpy().reshape(-1).astype(np.float32)
        out["layers.velocity_mlp"] = u.numpy().reshape(-1).astype(np.float32)
    return out


def layer_cases(g: torch.Generator) -> Dict[str, np.ndarray]:
    """Standalone layers with shapes the network does not use (odd kernels, strides, bias)."""
    out: Dict[str, np.ndarray] = {}
    convs = [  # (n, cin, cout, h, w, kernel, stride, padding, bias)
        (2, 3, 5, 7, 6, 3, 1, 1, True), (3, 4, 6, 9, 9, 5, 2, 2, True), (1, 6, 4, 4, 5, 1, 2, 0, False),
        (2, 5, 7, 3, 3, 3, 2, 1, True), (4, 2, 3, 6, 6, 2, 1, 0, True), (1, 3, 2, 5, 5, 7, 2, 3, False),
    ]
    for k, (n, ci, co, h, w, ks, s, pd, bias) in enumerate(convs):
        conv = torch.nn.Conv2d(ci, co, ks, s, pd, bias=bias).double()
        x = torch.randn(n, ci, h, w, generator=g, dtype=torch.float64)
        with torch.no_grad():
            y = conv(x)
        out[f"conv{k}.input"] = x.numpy().astype(np.float32)
        out[f"conv{k}.weight"] = conv.weight.detach().numpy().astype(np.float32)
        if bias:
            out[f"conv{k}.bias"] = conv.bias.detach().numpy().astype(np.float32)
        out[f"conv{k}.params"] = np.array([s, pd], dtype=np.int32)
        out[f"conv{k}.expected"] = y.numpy().astype(np.float32)
    x = torch.randn(3, 4, 7, 6, generator=g, dtype=torch.float64)
    out["maxpool.input"] = x.numpy().astype(np.float32)
    out["maxpool.expected"] = torch.nn.functional.max_pool2d(x, 3, 2, 1).numpy().astype(np.float32)
    lstm = torch.nn.LSTM(11, 9, batch_first=True).double()
    x = torch.randn(4, 6, 11, generator=g, dtype=torch.float64)
    with torch.no_grad():
        h, _ = lstm(x)
    out["lstm.input"] = x.numpy().astype(np.float32)
    for name, t in lstm.state_dict().items():
        out[f"lstm.{name}"] = t.numpy().astype(np.float32)
    out["lstm.expected"] = h.numpy().astype(np.float32)
    return out


def fp16_rounded(model: CostNet) -> CostNet:
    """The model with every exported weight rounded to fp16 (what the C++ side sees in an F16 file)."""
    m = make_model(model.config, 0)
    sd = {k: v.half().float() if v.is_floating_point() else v for k, v in model.state_dict().items()}
    for k in CostNet.NON_EXPORTED:  # not exported: come from the config, stay fp32
        sd[k] = model.state_dict()[k]
    m.load_state_dict(sd)
    return m.eval()


def main(argv: Optional[List[str]] = None) -> int:
    root = Path(__file__).resolve().parent.parent
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(root / "test" / "data"), help="fixture directory")
    p.add_argument("--seed", type=int, default=20261213)
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    g = torch.Generator().manual_seed(a.seed)
    models = {
        "costnet_w8": CostNetConfig(trunk_width=8),
        "costnet_w4_nolstm": CostNetConfig(trunk_width=4, use_lstm=False, mlp_widths=[24, 16]),
        "costnet_w4_noomega": CostNetConfig(trunk_width=4, use_omega=False, fourier_m=12,
                                            mlp_widths=[20], lstm_hidden=24),
    }
    for i, (name, cfg) in enumerate(models.items()):
        model = make_model(cfg, a.seed + i)
        export(model, str(out / f"{name}.safetensors"), "F32")
        model64 = load(str(out / f"{name}.safetensors")).double()
        tensors = model_cases(model64, cfg, g, per_layer=True)
        if i == 0:
            tensors.update(layer_cases(g))
        safetensors_io.save(str(out / f"{name}_golden.safetensors"), tensors, {"model": f"{name}.safetensors"})
        if i == 0:
            export(model, str(out / f"{name}_f16.safetensors"), "F16")
            m16 = fp16_rounded(load(str(out / f"{name}.safetensors"))).double()
            safetensors_io.save(str(out / f"{name}_f16_golden.safetensors"),
                                model_cases(m16, cfg, g, per_layer=True), {"model": f"{name}_f16.safetensors"})
    (out / "costnet_default_config.json").write_text(CostNetConfig().to_json() + "\n")
    for f in sorted(out.glob("costnet*")):
        print(f"make_golden: {f} ({f.stat().st_size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Writes the golden fixtures of the C++ Fast-SCNN parity tests into test/data/ (run once; commit them).

 - fastscnn_small.safetensors: a narrow random Fast-SCNN (the published layout, fewer channels, so the
   file stays small) with non-trivial batch norms, exported in F32;
 - fastscnn_small_golden.safetensors: 8-bit RGB images of several sizes (divisible by 32 and not) and
   PyTorch's float64 logits at the input resolution, the argmax labels and, for the first image,
   every stage of FastSCNN.features();
 - fastscnn_layers_golden.safetensors: standalone layers (depthwise 3x3 stride 1/2, pointwise, dense
   3x3 stride 2, bilinear align_corners resizing up and down, adaptive average pooling to 1/2/3/6
   bins including bins larger than the map), float64 references;
 - fastscnn_shipped_golden.safetensors (when weights/fastscnn.safetensors exists): a smooth random
   image and the shipped weights' float64 logits, for test_seg (ShippedSegmenter);
 - fastscnn_default_config.json: the Python defaults (read by `trav_bench segmentation`).

  /usr/bin/python3 training/make_golden_fastscnn.py [--out test/data]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import safetensors_io  # noqa: E402
from trav_costmap.fastscnn import FastSCNN, FastScnnConfig, export, load  # noqa: E402
from trav_costmap.model import randomize_batchnorm  # noqa: E402

SMALL = FastScnnConfig(downsample_channels=[8, 12, 16], block_channels=[16, 24, 32], block_repeats=[2, 1, 2],
                       expansion=3, fusion_channels=16, input_mean=[0.45, 0.5, 0.4], input_std=[0.2, 0.25, 0.3])
#: (width, height) of the small-model cases: divisible by 32, odd, and tiny (1/32 map of 1 x 1).
SIZES = [(64, 48), (70, 45), (33, 40), (96, 64)]


def image(w: int, h: int, g: torch.Generator) -> torch.Tensor:
    """A smooth random 8-bit image with edges (so the network's outputs vary over the image)."""
    base = torch.rand(1, 3, max(2, h // 8), max(2, w // 8), generator=g)
    x = F.interpolate(base, (h, w), mode="bilinear", align_corners=False)
    x = x + 0.15 * torch.rand(1, 3, h, w, generator=g)
    return (x.clamp(0, 1) * 255).round().to(torch.uint8)


def hwc(u8: torch.Tensor) -> np.ndarray:
    return u8[0].permute(1, 2, 0).contiguous().numpy()


def layer_cases(g: torch.Generator) -> Dict[str, np.ndarray]:
    out: Dict[str, np.ndarray] = {}
    k = 0
    for c, h, w, stride in [(8, 9, 11, 1), (16, 10, 7, 2), (5, 1, 1, 1), (4, 3, 8, 2)]:
        x = torch.randn(1, c, h, w, generator=g, dtype=torch.float64)
        wt = torch.randn(c, 1, 3, 3, generator=g, dtype=torch.float64)
        b = torch.randn(c, generator=g, dtype=torch.float64)
        y = F.conv2d(x, wt, b, stride, 1, groups=c)
        out.update({f"dw{k}.input": x, f"dw{k}.weight": wt, f"dw{k}.bias": b, f"dw{k}.expected": y,
                    f"dw{k}.stride": torch.tensor([stride])})
        k += 1
    for k, (ci, co, h, w) in enumerate([(8, 12, 5, 7), (33, 3, 4, 4), (1, 5, 2, 3)]):
        x = torch.randn(1, ci, h, w, generator=g, dtype=torch.float64)
        wt = torch.randn(co, ci, 1, 1, generator=g, dtype=torch.float64)
        b = torch.randn(co, generator=g, dtype=torch.float64)
        out.update({f"pw{k}.input": x, f"pw{k}.weight": wt, f"pw{k}.bias": b, f"pw{k}.expected": F.conv2d(x, wt, b)})
    for k, (ci, co, h, w, stride) in enumerate([(3, 8, 9, 12, 2), (3, 4, 7, 5, 1), (2, 3, 1, 2, 2)]):
        x = torch.randn(1, ci, h, w, generator=g, dtype=torch.float64)
        wt = torch.randn(co, ci, 3, 3, generator=g, dtype=torch.float64)
        b = torch.randn(co, generator=g, dtype=torch.float64)
        out.update({f"dense{k}.input": x, f"dense{k}.weight": wt, f"dense{k}.bias": b,
                    f"dense{k}.expected": F.conv2d(x, wt, b, stride, 1), f"dense{k}.stride": torch.tensor([stride])})
    for k, (c, h, w, oh, ow) in enumerate([(6, 3, 4, 12, 16), (2, 15, 20, 60, 80), (3, 1, 1, 5, 4), (4, 7, 9, 3, 2),
                                           (5, 6, 6, 1, 1), (11, 5, 6, 37, 41)]):
        x = torch.randn(1, c, h, w, generator=g, dtype=torch.float64)
        out.update({f"up{k}.input": x, f"up{k}.size": torch.tensor([oh, ow]),
                    f"up{k}.expected": F.interpolate(x, (oh, ow), mode="bilinear", align_corners=True)})
    for k, (c, h, w, b) in enumerate([(4, 15, 20, 1), (4, 15, 20, 2), (4, 15, 20, 3), (4, 15, 20, 6), (3, 2, 3, 6),
                                      (2, 7, 5, 3)]):
        x = torch.randn(1, c, h, w, generator=g, dtype=torch.float64)
        out.update({f"pool{k}.input": x, f"pool{k}.bins": torch.tensor([b]),
                    f"pool{k}.expected": F.adaptive_avg_pool2d(x, b)})
    return {k: (v.numpy().astype(np.int32) if v.dtype == torch.int64 else v.numpy().astype(np.float32))
            for k, v in out.items()}


def model_cases(model64: FastSCNN, sizes: List[tuple], g: torch.Generator, stages: bool) -> Dict[str, np.ndarray]:
    out: Dict[str, np.ndarray] = {}
    for k, (w, h) in enumerate(sizes):
        u8 = image(w, h, g)
        with torch.no_grad():
            x = u8.double() / 255.0
            logits = model64(x)
            out[f"case{k}.image"] = hwc(u8)
            out[f"case{k}.expected"] = logits[0].numpy().astype(np.float32)
            out[f"case{k}.labels"] = logits[0].argmax(0).numpy().astype(np.uint8)
            if stages and k == 0:
                for name, t in model64.features(x).items():
                    out[f"stage.{name}"] = t[0].numpy().astype(np.float32)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    root = Path(__file__).resolve().parent.parent
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(root / "test" / "data"), help="fixture directory")
    p.add_argument("--weights", default=str(root / "weights" / "fastscnn.safetensors"), help="shipped weights")
    p.add_argument("--seed", type=int, default=20261213)
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    g = torch.Generator().manual_seed(a.seed)
    torch.manual_seed(a.seed)
    model = FastSCNN(SMALL)
    # He init (PyTorch's default shrinks the activations layer by layer until the logits are nearly
    # constant over the image, which would test little) and non-trivial batch norms.
    for m in model.modules():
        if isinstance(m, torch.nn.Conv2d):
            torch.nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
    randomize_batchnorm(model, torch.Generator().manual_seed(a.seed + 1))
    model.eval()
    export(model, str(out / "fastscnn_small.safetensors"), "F32")
    model64 = load(str(out / "fastscnn_small.safetensors")).double()
    safetensors_io.save(str(out / "fastscnn_small_golden.safetensors"), model_cases(model64, SIZES, g, True),
                        {"model": "fastscnn_small.safetensors"})
    safetensors_io.save(str(out / "fastscnn_layers_golden.safetensors"), layer_cases(g), {})
    if Path(a.weights).exists():
        shipped = load(a.weights).double()
        safetensors_io.save(str(out / "fastscnn_shipped_golden.safetensors"),
                            model_cases(shipped, [(96, 72)], g, False), {"model": "weights/fastscnn.safetensors"})
    (out / "fastscnn_default_config.json").write_text(FastScnnConfig().to_json() + "\n")
    for f in sorted(out.glob("fastscnn*")):
        print(f"{f}: {f.stat().st_size} bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())

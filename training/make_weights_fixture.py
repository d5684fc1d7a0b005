#!/usr/bin/env python3
"""Writes the fixture that ties shipped weights to PyTorch: PyTorch's predictions for every test
sequence of a data set file, which the C++ test (test/nn/test_shipped_weights.cpp) reproduces with
the Eigen engine, together with the test MSE that train.py reported.

  make_weights_fixture.py --weights weights/costnet.safetensors --test data/test.safetensors \
      --out test/data/costnet_shipped_golden.safetensors
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap import safetensors_io  # noqa: E402
from trav_costmap.export import load  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights", required=True)
    ap.add_argument("--test", required=True, help="the test split's data set file")
    ap.add_argument("--variant", default="ours", help="whose labels the MSE is against (ours or hdif)")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    torch.set_num_threads(2)
    model = load(args.weights)
    d = dataset.load([args.test])
    target = d.target(args.variant)
    preds = []
    with torch.no_grad():
        for i in range(0, len(d), 256):
            seq = d.sequences[i:i + 256]
            unique, inverse = torch.unique(seq, return_inverse=True)
            f = model.patch_features(d.patches[unique])
            preds.append(model.sequence_head(f[inverse], d.velocity[seq[:, -1]]))
    p = torch.cat(preds)
    mse = float(((p - target[d.sequences[:, -1]]) ** 2).mean())
    safetensors_io.save(args.out, {"traversability": p.numpy().astype(np.float32)},
                        {"weights": Path(args.weights).name, "test": Path(args.test).name, "variant": args.variant,
                         "test_mse": repr(mse), "sequences": str(len(d))})
    print(f"make_weights_fixture.py: {len(d)} sequences, test MSE {mse:.6f} -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

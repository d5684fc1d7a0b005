#!/usr/bin/env python3
"""Test MSE of an exported weights file, overall and per scene, against the constant predictor (the
training split's mean label).

  evaluate.py --weights weights/costnet.safetensors --train data/train.safetensors --test data/test.safetensors
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from train import constant_mse, evaluate, per_scene, per_semantics  # noqa: E402
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.export import load  # noqa: E402


def calibration(model, d, variant: str, batch: int = 256, threshold: float = 0.5):
    """Mean label against mean prediction on the smooth (label >= threshold) and rough sequences, and
    the share predicted on the right side of the threshold: whether the balance biased the model."""
    from train import batch_forward  # noqa: E402
    model.eval()
    target = d.target(variant)
    preds, labels = [], []
    with torch.no_grad():
        for i in range(0, len(d), batch):
            seq = d.sequences[i:i + batch]
            preds.append(batch_forward(model, d, seq))
            labels.append(target[seq[:, -1]])
    p, y = torch.cat(preds), torch.cat(labels)
    out = {}
    for name, mask in (("smooth", y >= threshold), ("rough", y < threshold)):
        n = int(mask.sum())
        right = (p[mask] >= threshold) if name == "smooth" else (p[mask] < threshold)
        out[name] = {"sequences": n, "mean_label": float(y[mask].mean()) if n else float("nan"),
                     "mean_prediction": float(p[mask].mean()) if n else float("nan"),
                     "right_side_of_threshold": float(right.float().mean()) if n else float("nan")}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights", required=True)
    ap.add_argument("--train", nargs="+", required=True)
    ap.add_argument("--test", nargs="+", required=True)
    ap.add_argument("--variant", default="ours", help="ours, no_omega, no_lstm (our labels) or hdif")
    args = ap.parse_args()
    torch.set_num_threads(2)
    model = load(args.weights)
    train, test = dataset.load(args.train), dataset.load(args.test)
    result = {"weights": args.weights, "test_loss": evaluate(model, test, args.variant, 256),
              "test_loss_constant": constant_mse(train, test, args.variant),
              "per_scene": per_scene(model, train, test, args.variant),
              "per_semantics": per_semantics(model, test, args.variant),
              "calibration": calibration(model, test, args.variant)}
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

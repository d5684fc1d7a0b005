#!/usr/bin/env python3
"""Calibrates a CostNet weights file: fits the map from the network's output to
t = P(label >= threshold) on the validation split (isotonic regression), stores it in the file's
metadata, where the C++ engine applies it (costmap/output_calibration.hpp), and checks it on the
test split with a reliability diagram (launch_docs/method.md, "Calibration").

  calibrate.py --weights weights/costnet.safetensors --val data/val.safetensors \
      --test data/test.safetensors --plot results/reliability.png --json weights/training_logs/ours/calibration.json

The file is rewritten in place (or to --out); its tensors are unchanged, so the network's own
output (and PyTorch's parity with the engine) stays as it was.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from train import batch_forward  # noqa: E402
from trav_costmap import calibration, safetensors_io  # noqa: E402
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.export import load  # noqa: E402


def predictions(model, d: dataset.TrajectoryData, batch: int = 256):
    """The network's output for each sequence's last sample, and that sample's label."""
    model.eval()
    out, labels = [], []
    with torch.no_grad():
        for i in range(0, len(d), batch):
            seq = d.sequences[i:i + batch]
            out.append(batch_forward(model, d, seq))
            labels.append(d.label[seq[:, -1]])
    return torch.cat(out).numpy(), torch.cat(labels).numpy()


def plot(path: str, raw_rel: dict, cal_rel: dict, threshold: float, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.2, 5.0))
    ax.plot([0, 1], [0, 1], color="0.6", linestyle="--", label="perfect calibration")
    for rel, name, style in ((raw_rel, "network output", "o-"), (cal_rel, "calibrated t", "s-")):
        xs = [b["mean_t"] for b in rel["bins"]]
        ys = [b["frequency"] for b in rel["bins"]]
        ax.plot(xs, ys, style, label=f"{name} (ECE {rel['ece']:.3f})")
    ax.set_xlabel("predicted t (mean per bin of 0.1)")
    ax.set_ylabel(f"observed share of moments with label >= {threshold}")
    ax.set_xlim(0, 1), ax.set_ylim(0, 1)
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# costmap_2d's highest non-lethal cost, as include/trav_costmap/costmap/cost_conversion.hpp defines
# it (kMaxNonLethal; the conversion is cost = round((1 - t) * 252)); only for the picture's axis.
MAX_NON_LETHAL = 252


def plot_curve(path: str, x, y, raw_val, threshold: float) -> None:
    """The map from the network's output to t and to the costmap cost, over the distribution of
    the validation outputs."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    grid = np.linspace(0.0, 1.0, 501)
    ax.plot(grid, calibration.apply(x, y, grid), label=f"calibrated t = P(label >= {threshold})")
    ax.plot(grid, grid, color="0.6", linestyle="--", label="the output used as t (before calibration)")
    ax.hist(raw_val, bins=60, range=(0, 1), weights=np.full(len(raw_val), 4.0 / len(raw_val)), color="0.85",
            label="network outputs on the validation split (share x 4)")
    ax.set_xlabel("network output")
    ax.set_ylabel("t")
    ax.set_xlim(0, 1), ax.set_ylim(0, 1)
    right = ax.twinx()
    right.set_ylim(MAX_NON_LETHAL, 0)
    right.set_ylabel("costmap_2d cost = 252 (1 - t)")
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights", required=True, help="CostNet weights file (ours)")
    ap.add_argument("--val", nargs="+", required=True, help="the split the map is fitted on")
    ap.add_argument("--test", nargs="+", help="the held-out split it is checked on (reliability diagram)")
    ap.add_argument("--threshold", type=float, default=calibration.DEFAULT_THRESHOLD,
                    help=f"label level of a high-risk moment (default {calibration.DEFAULT_THRESHOLD})")
    ap.add_argument("--bins", type=int, default=40, help="quantile bins of the fit (default 40)")
    ap.add_argument("--out", help="write the calibrated file here instead of in place")
    ap.add_argument("--plot", help="reliability diagram (PNG) on the test split")
    ap.add_argument("--json", help="the knots and reliability numbers as JSON")
    ap.add_argument("--curve", help="the map from output to t and to the costmap cost (PNG)")
    args = ap.parse_args()
    torch.set_num_threads(2)
    model = load(args.weights)
    val = dataset.load(args.val)
    raw, label = predictions(model, val)
    x, y = calibration.fit(raw, label >= args.threshold, args.bins)
    result = {"weights": args.weights, "threshold": args.threshold, "fitted_on": args.val, "sequences": int(raw.size),
              "x": x, "y": y}
    print(f"calibration: {len(x)} knots fitted on {raw.size} validation sequences; "
          f"t from {y[0]:.3f} (output {x[0]:.3f}) to {y[-1]:.3f} (output {x[-1]:.3f})")
    if args.curve:
        plot_curve(args.curve, x, y, raw, args.threshold)
        print(f"calibration curve: {args.curve}")
    if args.test:
        test = dataset.load(args.test)
        raw_t, label_t = predictions(model, test)
        event = label_t >= args.threshold
        raw_rel = calibration.reliability(raw_t, event)
        cal_rel = calibration.reliability(calibration.apply(x, y, raw_t), event)
        result["test"] = {"split": args.test, "raw": raw_rel, "calibrated": cal_rel}
        print(f"test split ({raw_t.size} sequences): ECE {raw_rel['ece']:.3f} raw, {cal_rel['ece']:.3f} calibrated")
        if args.plot:
            plot(args.plot, raw_rel, cal_rel, args.threshold,
                 f"{Path(args.weights).name} on the test split ({raw_t.size} sequences)")
            print(f"reliability diagram: {args.plot}")
    tensors, meta = safetensors_io.load(args.weights)
    meta["calibration"] = calibration.metadata_json(x, y, args.threshold, " ".join(Path(v).name for v in args.val),
                                                    int(raw.size))
    out = args.out or args.weights
    safetensors_io.save(out, tensors, meta)
    print(f"calibrated weights: {out}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

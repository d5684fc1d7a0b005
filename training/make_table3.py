#!/usr/bin/env python3
"""Writes the paper's Table 3 (validation and test loss of ours, ours without omega, ours without LSTM)
and the HDIF baseline's losses as Markdown, from the metrics.json files train.py writes.

  make_table3.py --runs training/runs --out weights/TABLE3.md
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROWS = (("ours", "ours"), ("no_omega", "ours w/o ω"), ("no_lstm", "ours w/o LSTM"), ("hdif", "HDIF (its labels)"))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=Path, required=True, help="folder with one sub-folder per variant")
    ap.add_argument("--out", type=Path, required=True, help="Markdown file to write")
    args = ap.parse_args()
    lines = ["| model | validation loss (MSE) | test loss (MSE) | test MSE of the training mean | best epoch | training time |",
             "|---|---|---|---|---|---|"]
    found = 0
    for variant, label in ROWS:
        f = args.runs / variant / "metrics.json"
        if not f.exists():
            lines.append(f"| {label} | not trained | | | | |")
            continue
        m = json.loads(f.read_text())
        found += 1
        lines.append(f"| {label} | {m['val_loss']:.4g} | {m['test_loss']:.4g} | {m['test_loss_constant']:.4g} | "
                     f"{m['best_epoch']} / {m['epochs']} | {m['seconds'] / 60:.1f} min |")
    lines.append("")
    lines.append("HDIF's losses are against its own labels (1 − normalised band power), so they are not comparable "
                 "with the other rows; the three variants of ours share labels and splits.")
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if found else 1


if __name__ == "__main__":
    sys.exit(main())

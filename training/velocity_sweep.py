#!/usr/bin/env python3
"""How a weights file's prediction depends on the velocity, on a data set file: sweeps of v (omega = 0)
and of omega (v fixed) with one velocity for every sequence, as test/nn/test_shipped_weights.cpp does
on the committed test split. Prints JSON: the mean t per velocity, the largest jump of the mean
between neighbouring velocities, the median per-sequence total variation, and the mean t of the
rough sequences (label < 0.5) with its largest rise over any lower speed. Use it on the validation
split when choosing; the test split is for the final report.

  /usr/bin/python3 training/velocity_sweep.py --weights weights/costnet.safetensors --data data/val.safetensors
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Dict, List

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.export import load  # noqa: E402


def sweep(model, d: dataset.TrajectoryData, velocities: List[List[float]]) -> torch.Tensor:
    """[len(velocities), sequences] predictions, the CNN run once."""
    t = model.config.seq_len if model.config.use_lstm else 1
    seq = d.sequences[:, -t:]
    with torch.no_grad():
        f = model.patch_features(d.patches)[seq]
        out = [model.sequence_head(f, torch.tensor(v).reshape(1, 2).expand(seq.shape[0], 2)) for v in velocities]
    return torch.stack(out)


def summary(t: torch.Tensor, mask: torch.Tensor) -> Dict:
    t = t[:, mask]
    mean = t.mean(1)
    tv = (t[1:] - t[:-1]).abs().sum(0)
    rise = max(float(mean[k] - mean[:k + 1].min()) for k in range(len(mean)))
    return {"mean": [round(float(m), 4) for m in mean], "max_jump": round(float((mean[1:] - mean[:-1]).abs().max()), 4),
            "median_tv": round(float(tv.median()), 4), "largest_rise": round(rise, 4)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--weights", required=True)
    ap.add_argument("--data", nargs="+", required=True, help="data set file(s)")
    ap.add_argument("--v-max", type=float, default=2.0, help="v sweep 0..V_MAX m/s in 0.05 steps")
    ap.add_argument("--omega-max", type=float, default=2.0, help="omega sweep -W..W rad/s in 0.1 steps")
    ap.add_argument("--omega-speed", type=float, default=0.8, help="v of the omega sweep [m/s]")
    a = ap.parse_args()
    torch.set_num_threads(2)
    model = load(a.weights).eval()
    d = dataset.load(a.data)
    rough = d.label[d.sequences[:, -1]] < 0.5
    every = torch.ones_like(rough)
    vs = [[0.05 * k, 0.0] for k in range(int(round(a.v_max / 0.05)) + 1)]
    ws = [[a.omega_speed, 0.1 * k] for k in range(-int(round(a.omega_max / 0.1)), int(round(a.omega_max / 0.1)) + 1)]
    tv, tw = sweep(model, d, vs), sweep(model, d, ws)
    print(json.dumps({"weights": a.weights, "data": a.data, "sequences": int(len(d)), "rough": int(rough.sum()),
                      "v_sweep": {"v": [v[0] for v in vs], **summary(tv, every)},
                      "v_sweep_rough": summary(tv, rough),
                      "omega_sweep": {"omega": [w[1] for w in ws], **summary(tw, every)}}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

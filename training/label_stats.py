#!/usr/bin/env python3
"""Label statistics per speed bin, scene and terrain: does the ride over the same ground get
rougher with speed? Reads data set files (trav_dataset; best an unbalanced one, e.g.
data/train_unbalanced.safetensors from scripts/make_dataset.sh, since balancing keeps the rough
moments preferentially) and prints JSON, or a Markdown table with --markdown.

The terrain of a sample is the majority class of the known cells of its patch (from the semantic
colour channels); the scene is the part of the drive's name before "_s<seed>" (e.g. forest, hill).
For each (scene, terrain, speed bin) it gives the number of samples, the mean label (mean risk level
alpha, 1 = smooth) and the share of high-cost samples (label < 0.5).

  /usr/bin/python3 training/label_stats.py data/train_unbalanced.safetensors [--bins 0.2,0.4,0.6,0.8,1.0]

With --by slope the bins are of the patch's mean slope (its known cells, the slope channel, in
degrees) instead of the speed, and each row adds the mean slip and the share of stalls (slip above
0.75, the robot making less than a quarter of its command): does the label fall where the vehicle
slows or stalls on a climb? (launch_docs/labels.md, "Traction").
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Dict, List

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import data as data_mod  # noqa: E402
from trav_costmap import safetensors_io  # noqa: E402
from trav_costmap.semantic_classes import SEMANTIC_CLASSES  # noqa: E402


def terrain_of(patches: np.ndarray) -> np.ndarray:
    """[N, C, P, P] patches -> [N] majority class id of the known cells (0 where none is known)."""
    colours = np.array([c.rgb for c in SEMANTIC_CLASSES], dtype=np.float32) / 255.0  # [K, 3]
    rgb = patches[:, :3].reshape(len(patches), 3, -1).transpose(0, 2, 1)  # [N, P*P, 3]
    valid = patches[:, -1].reshape(len(patches), -1) > 0.5
    dist = ((rgb[:, :, None, :] - colours[None, None]) ** 2).sum(-1)  # [N, P*P, K]
    cls = dist.argmin(-1)
    out = np.zeros(len(patches), dtype=np.int64)
    for i in range(len(patches)):
        if valid[i].any():
            out[i] = np.bincount(cls[i][valid[i]], minlength=len(colours)).argmax()
    return out


def scene_of(name: str) -> str:
    drive = name.split(":", 1)[-1]
    drive = re.sub(r"^(train|val|test)_", "", drive)
    return re.split(r"_s\d+", drive)[0]


def cells(scenes: np.ndarray, terrain: np.ndarray, value: np.ndarray, edges: List[float], min_samples: int):
    """(scene, class name, [lo, hi], mask) for each scene, patch class and bin of `value` with at
    least min_samples samples."""
    for scene in sorted(set(scenes)):
        for cls in sorted(set(terrain[scenes == scene])):
            for lo, hi in zip(edges[:-1], edges[1:]):
                m = (scenes == scene) & (terrain == cls) & (value >= lo) & (value < hi)
                if m.sum() >= min_samples:
                    yield scene, SEMANTIC_CLASSES[cls].name, [lo, hi], m


def stats(paths: List[str], edges: List[float], min_samples: int) -> Dict:
    d = data_mod.load(paths)
    v = d.velocity[:, 0].numpy()
    label = d.label.numpy()
    terrain = terrain_of(d.patches.numpy())
    scenes = np.array([scene_of(d.names[t]) for t in d.trajectory.numpy()])
    rows = []
    for scene, name, bin_, m in cells(scenes, terrain, v, edges, min_samples):
        rows.append({"scene": scene, "terrain": name, "speed": bin_,
                     "samples": int(m.sum()), "mean_label": round(float(label[m].mean()), 4),
                     "high_cost_share": round(float((label[m] < 0.5).mean()), 4)})
    return {"files": paths, "samples": int(len(label)), "speed_bins": edges, "rows": rows}


SLOPE_CHANNEL, VALID_CHANNEL = 3, 6  # PatchChannel::kSlope [deg], kValid
STALL_SLIP = 0.75


def mean_slope(patches: np.ndarray) -> np.ndarray:
    """[N, C, P, P] -> [N] mean slope [deg] of each patch's known cells (0 where none is known)."""
    valid = patches[:, VALID_CHANNEL] > 0.5
    slope = np.where(valid, patches[:, SLOPE_CHANNEL], 0.0).reshape(len(patches), -1).sum(-1)
    return slope / np.maximum(1, valid.reshape(len(patches), -1).sum(-1))


def slips(paths: List[str]) -> np.ndarray:
    """The samples' slip, the files concatenated in order (NaN for files written without it)."""
    out = []
    for path in paths:
        tensors, _ = safetensors_io.load(str(path))
        n = tensors["label"].shape[0]
        out.append(tensors["slip"].astype(np.float64) if "slip" in tensors else np.full(n, np.nan))
    return np.concatenate(out)


def stats_by_slope(paths: List[str], edges: List[float], min_samples: int) -> Dict:
    d = data_mod.load(paths)
    label = d.label.numpy()
    patches = d.patches.numpy()
    terrain = terrain_of(patches)
    slope = mean_slope(patches)
    slip = slips(paths)
    scenes = np.array([scene_of(d.names[t]) for t in d.trajectory.numpy()])
    rows = []
    for scene, name, bin_, m in cells(scenes, terrain, slope, edges, min_samples):
        known = m & np.isfinite(slip)
        rows.append({"scene": scene, "terrain": name, "slope_deg": bin_,
                     "samples": int(m.sum()), "mean_label": round(float(label[m].mean()), 4),
                     "high_cost_share": round(float((label[m] < 0.5).mean()), 4),
                     "with_slip": int(known.sum()),
                     "mean_slip": round(float(slip[known].mean()), 4) if known.any() else None,
                     "stall_share": round(float((slip[known] > STALL_SLIP).mean()), 4) if known.any() else None})
    return {"files": paths, "samples": int(len(label)), "slope_bins": edges, "rows": rows}


def markdown_by_slope(s: Dict) -> str:
    lines = ["| scene | terrain | slope [deg] | samples | mean label | share < 0.5 | mean slip | stalls |",
             "|---|---|---|---|---|---|---|---|"]
    for r in s["rows"]:
        slip = "–" if r["mean_slip"] is None else f"{r['mean_slip']:.2f}"
        stall = "–" if r["stall_share"] is None else f"{100 * r['stall_share']:.1f} %"
        lines.append(f"| {r['scene']} | {r['terrain']} | {r['slope_deg'][0]:.0f}-{r['slope_deg'][1]:.0f} | "
                     f"{r['samples']} | {r['mean_label']:.3f} | {100 * r['high_cost_share']:.1f} % | {slip} | {stall} |")
    return "\n".join(lines)


def markdown(s: Dict) -> str:
    lines = ["| scene | terrain | speed [m/s] | samples | mean label | share < 0.5 |", "|---|---|---|---|---|---|"]
    for r in s["rows"]:
        lines.append(f"| {r['scene']} | {r['terrain']} | {r['speed'][0]:.1f}-{r['speed'][1]:.1f} | {r['samples']} | "
                     f"{r['mean_label']:.3f} | {100 * r['high_cost_share']:.1f} % |")
    return "\n".join(lines)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", help="data set files (trav_dataset)")
    p.add_argument("--by", choices=("speed", "slope"), default="speed", help="bins of speed (default) or patch slope")
    p.add_argument("--bins", help="bin edges, comma-separated (default: speed 0,0.2,0.4,0.6,0.8,1.05 m/s; "
                                  "slope 0,10,20,30,90 deg)")
    p.add_argument("--min-samples", type=int, default=50, help="leave out cells with fewer samples")
    p.add_argument("--markdown", action="store_true", help="a Markdown table instead of JSON")
    a = p.parse_args()
    bins = a.bins or ("0.0,0.2,0.4,0.6,0.8,1.05" if a.by == "speed" else "0,10,20,30,90")
    try:
        edges = [float(x) for x in bins.split(",")]
    except ValueError:
        p.error(f"--bins: '{bins}' is not a comma-separated list of speeds")
    if len(edges) < 2 or any(b <= c for c, b in zip(edges, edges[1:])):
        p.error("--bins needs at least two increasing edges")
    if a.by == "slope":
        s = stats_by_slope(a.files, edges, a.min_samples)
        print(markdown_by_slope(s) if a.markdown else json.dumps(s, indent=1))
    else:
        s = stats(a.files, edges, a.min_samples)
        print(markdown(s) if a.markdown else json.dumps(s, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

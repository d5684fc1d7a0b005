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


def stats(paths: List[str], edges: List[float], min_samples: int) -> Dict:
    d = data_mod.load(paths)
    v = d.velocity[:, 0].numpy()
    label = d.label.numpy()
    terrain = terrain_of(d.patches.numpy())
    scenes = np.array([scene_of(d.names[t]) for t in d.trajectory.numpy()])
    rows = []
    for scene in sorted(set(scenes)):
        for cls in sorted(set(terrain[scenes == scene])):
            for lo, hi in zip(edges[:-1], edges[1:]):
                m = (scenes == scene) & (terrain == cls) & (v >= lo) & (v < hi)
                if m.sum() < min_samples:
                    continue
                rows.append({"scene": scene, "terrain": SEMANTIC_CLASSES[cls].name, "speed": [lo, hi],
                             "samples": int(m.sum()), "mean_label": round(float(label[m].mean()), 4),
                             "high_cost_share": round(float((label[m] < 0.5).mean()), 4)})
    return {"files": paths, "samples": int(len(label)), "speed_bins": edges, "rows": rows}


def markdown(s: Dict) -> str:
    lines = ["| scene | terrain | speed [m/s] | samples | mean label | share < 0.5 |", "|---|---|---|---|---|---|"]
    for r in s["rows"]:
        lines.append(f"| {r['scene']} | {r['terrain']} | {r['speed'][0]:.1f}-{r['speed'][1]:.1f} | {r['samples']} | "
                     f"{r['mean_label']:.3f} | {100 * r['high_cost_share']:.1f} % |")
    return "\n".join(lines)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", help="data set files (trav_dataset)")
    p.add_argument("--bins", default="0.0,0.2,0.4,0.6,0.8,1.05", help="speed bin edges [m/s], comma-separated")
    p.add_argument("--min-samples", type=int, default=50, help="leave out cells with fewer samples")
    p.add_argument("--markdown", action="store_true", help="a Markdown table instead of JSON")
    a = p.parse_args()
    try:
        edges = [float(x) for x in a.bins.split(",")]
    except ValueError:
        p.error(f"--bins: '{a.bins}' is not a comma-separated list of speeds")
    if len(edges) < 2 or any(b <= c for c, b in zip(edges, edges[1:])):
        p.error("--bins needs at least two increasing edges")
    s = stats(a.files, edges, a.min_samples)
    print(markdown(s) if a.markdown else json.dumps(s, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

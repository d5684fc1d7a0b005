#!/usr/bin/env python3
"""Runs `trav_bench inference` (Eigen engine) and bench_torch.py (PyTorch) side by side, alternating,
for each thread count, and prints each JSON line plus a summary: medians of the per-run medians, the fastest frames (the
better estimate on a shared machine) and the speed-ups. `--model fastscnn` does the same for
`trav_bench segmentation` and `bench_torch.py --model fastscnn` (one 640 x 480 image, the shipped
weights when they exist in both).

  /usr/bin/python3 training/bench_compare.py --trav-bench build/bin/trav_bench --threads 1 2 --rounds 3
  /usr/bin/python3 training/bench_compare.py --trav-bench build/bin/trav_bench --model fastscnn --threads 2 --rounds 5
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Optional


def run_json(cmd: List[str]) -> Dict[str, object]:
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    print(out, flush=True)
    return json.loads(out)


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trav-bench", required=True, help="path of trav_bench")
    p.add_argument("--model", choices=("costnet", "fastscnn"), default="costnet")
    p.add_argument("--patches", type=int, default=2116)
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--rounds", type=int, default=3, help="alternating runs of each program per thread count")
    p.add_argument("--torch-variant", default="auto", help="bench_torch.py --variant (auto times all once)")
    a = p.parse_args(argv)
    torch_script = str(Path(__file__).resolve().parent / "bench_torch.py")
    summary = []
    for t in a.threads:
        ours: List[float] = []
        theirs: List[float] = []
        ours_min: List[float] = []
        theirs_min: List[float] = []
        variant = a.torch_variant
        seg = a.model == "fastscnn"
        key = "ms_per_image" if seg else "ms_per_frame"
        for _ in range(a.rounds):
            work = ["segmentation"] if seg else ["inference", "--patches", str(a.patches)]
            o = run_json([a.trav_bench, *work, "--threads", str(t)])
            ours.append(float(o[key]))
            ours_min.append(float(o["ms_min"]))
            work = ["--model", "fastscnn"] if seg else ["--patches", str(a.patches)]
            r = run_json([sys.executable, torch_script, *work, "--threads", str(t), "--variant", variant])
            variant = str(r["variant"])  # the auto choice is kept for the later rounds
            theirs.append(float(r[key]))
            theirs_min.append(float(r["ms_min"]))
        mo, mt = statistics.median(ours), statistics.median(theirs)
        summary.append({"model": a.model, "threads": t, f"eigen_{key}": mo, f"pytorch_{key}": mt,
                        "speedup": round(mt / mo, 2),
                        "eigen_ms_min": min(ours_min), "pytorch_ms_min": min(theirs_min),
                        "speedup_min": round(min(theirs_min) / min(ours_min), 2), "pytorch_variant": variant,
                        "rounds": a.rounds})
    for s in summary:
        print(json.dumps({"summary": s}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

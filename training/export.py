#!/usr/bin/env python3
"""Exports a CostNet to a safetensors weights file for the C++ engine.

  export.py --checkpoint run/model.pt --out weights/costnet.safetensors [--dtype F16]
  export.py --random --seed 1 --out /tmp/costnet_random.safetensors [--set trunk_width=8]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Dict, List, Optional

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import export  # noqa: E402
from trav_costmap.model import CostNet, randomize_batchnorm  # noqa: E402


def parse_overrides(items: List[str]) -> Dict[str, object]:
    """`key=json_value` pairs, e.g. trunk_width=8 use_lstm=false mlp_widths=[32,32]."""
    out: Dict[str, object] = {}
    for it in items:
        k, _, v = it.partition("=")
        out[k] = json.loads(v)
    return out


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--checkpoint", help="torch.save'd dict with 'config' (dict) and 'state_dict'")
    src.add_argument("--random", action="store_true", help="random weights (benchmarks, tests)")
    p.add_argument("--seed", type=int, default=1, help="seed of --random")
    p.add_argument("--set", nargs="*", default=[], metavar="KEY=JSON", help="config overrides for --random")
    p.add_argument("--dtype", choices=["F32", "F16"], default="F32")
    p.add_argument("--out", required=True, help="output .safetensors")
    a = p.parse_args(argv)
    if a.checkpoint:
        ck = torch.load(a.checkpoint, map_location="cpu")
        model = CostNet(CostNetConfig.from_dict(ck["config"]))
        model.load_state_dict(ck["state_dict"])
    else:
        torch.manual_seed(a.seed)
        cfg = CostNetConfig.from_dict({**CostNetConfig().to_dict(), **parse_overrides(a.set)})
        model = CostNet(cfg)
        randomize_batchnorm(model, torch.Generator().manual_seed(a.seed))
    export(model.eval(), a.out, a.dtype)
    print(f"export: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

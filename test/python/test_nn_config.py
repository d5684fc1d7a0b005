#!/usr/bin/env python3
"""The committed test/data/costnet_default_config.json (read by `trav_bench inference`) must equal the
Python defaults in training/trav_costmap/config.py, the one place where they are defined.
Regenerate it with training/make_golden.py.

  test_nn_config.py ROOT
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import List, Optional


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("root", help="project root")
    a = p.parse_args(argv)
    root = Path(a.root)
    sys.path.insert(0, str(root / "training"))
    from trav_costmap.config import CostNetConfig  # noqa: E402  (pure Python, no torch)
    committed = json.loads((root / "test" / "data" / "costnet_default_config.json").read_text())
    defaults = CostNetConfig().to_dict()
    if committed != defaults:
        print(f"costnet_default_config.json differs from CostNetConfig(): {committed} != {defaults}; "
              "run training/make_golden.py")
        return 1
    CostNetConfig.from_dict(committed)
    print("default config: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The committed test/data/costnet_default_config.json (read by `trav_bench inference`) and
test/data/fastscnn_default_config.json (`trav_bench segmentation`, test_nn) must equal the Python
defaults in training/trav_costmap/config.py and fastscnn_config.py, the one place where they are
defined. Regenerate them with training/make_golden.py and training/make_golden_fastscnn.py.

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
    from trav_costmap.fastscnn_config import FastScnnConfig  # noqa: E402
    for name, cls, script in (("costnet_default_config.json", CostNetConfig, "make_golden.py"),
                              ("fastscnn_default_config.json", FastScnnConfig, "make_golden_fastscnn.py")):
        committed = json.loads((root / "test" / "data" / name).read_text())
        defaults = cls().to_dict()
        if committed != defaults:
            print(f"{name} differs from {cls.__name__}(): {committed} != {defaults}; run training/{script}")
            return 1
        cls.from_dict(committed)
    print("default config: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())

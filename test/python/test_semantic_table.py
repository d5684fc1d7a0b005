#!/usr/bin/env python3
"""Fails when training/trav_costmap/semantic_classes.py drifts from the C++ class table.

usage: test_semantic_table.py PROJECT_ROOT
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

PASSABILITY = {"kNotApplicable": "not_applicable", "kPassable": "passable", "kImpassable": "impassable"}
ROW = re.compile(r'\{\s*(\d+),\s*"(\w+)",\s*Passability::(\w+),\s*(\d+),\s*(\d+),\s*(\d+)\}')


def parse_header(path: Path) -> list[tuple[int, str, str, tuple[int, int, int]]]:
    text = path.read_text()
    body = text[text.index("TABLE-BEGIN"):text.index("TABLE-END")]
    rows = []
    for m in ROW.finditer(body):
        rows.append((int(m[1]), m[2], PASSABILITY[m[3]], (int(m[4]), int(m[5]), int(m[6]))))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path, help="project root")
    args = parser.parse_args()
    header = parse_header(args.root / "include/trav_costmap/core/semantic_classes.hpp")
    sys.path.insert(0, str(args.root / "training"))
    from trav_costmap.semantic_classes import SEMANTIC_CLASSES  # noqa: E402

    python = [(c.id, c.name, c.passability, c.rgb) for c in SEMANTIC_CLASSES]
    if len(header) != 11:
        print(f"FAIL: parsed {len(header)} rows from the header, expected 11 (layout changed?)")
        return 1
    if header != python:
        for h, p in zip(header, python):
            if h != p:
                print(f"FAIL: header {h} != python {p}")
        if len(header) != len(python):
            print(f"FAIL: header has {len(header)} classes, python {len(python)}")
        return 1
    print(f"semantic table: {len(header)} classes agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())

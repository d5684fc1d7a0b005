#!/usr/bin/env python3
"""Runs a pytest folder (or one test file) for ctest: exit 77 (ctest: skipped) with the reason when pytest or PyTorch is
missing, pytest's own exit code otherwise (a run that collects nothing fails).

usage: run_pytest.py TEST_DIR_OR_FILE
"""
from __future__ import annotations

import argparse
import importlib.util
import sys


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tests", help="folder of test_*.py files, or one such file")
    args = ap.parse_args()
    for module in ("pytest", "torch"):
        if importlib.util.find_spec(module) is None:
            print(f"SKIPPED: {module} is not importable by {sys.executable}")
            return 77
    import pytest

    return int(pytest.main(["-q", "-p", "no:cacheprovider", args.tests]))


if __name__ == "__main__":
    sys.exit(main())

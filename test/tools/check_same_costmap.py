#!/usr/bin/env python3
"""Two costmap.safetensors files (trav_demo) hold the same grid: the same states everywhere and the
same traversability (within 1e-5) wherever it is known.

usage: check_same_costmap.py A B
"""
from __future__ import annotations

import json
import struct
import sys
from array import array


def tensors(path: str) -> dict[str, array]:
    data = open(path, "rb").read()
    n = struct.unpack("<Q", data[:8])[0]
    header = json.loads(data[8:8 + n])
    out = {}
    for name, t in header.items():
        if name == "__metadata__":
            continue
        a = array("f" if t["dtype"] == "F32" else "i")
        lo, hi = t["data_offsets"]
        a.frombytes(data[8 + n + lo:8 + n + hi])
        out[name] = a
    return out


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    a, b = tensors(sys.argv[1]), tensors(sys.argv[2])
    same_state = list(a["state"]) == list(b["state"])
    known = [i for i, s in enumerate(a["state"]) if s != 0]
    # Equal up to float rounding (the inference threads may sum in another order).
    same_value = all(abs(a["traversability"][i] - b["traversability"][i]) <= 1e-5 for i in known)
    print(f"{len(known)} known cells; states {'equal' if same_state else 'DIFFER'}, "
          f"traversability {'equal' if same_value else 'DIFFERS'}")
    if same_state and same_value and known:
        print("check_same_costmap: ok")
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main())

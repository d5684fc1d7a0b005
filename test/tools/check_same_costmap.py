#!/usr/bin/env python3
"""Two costmap.safetensors files (trav_demo) hold the same grid: the same states everywhere and the
same traversability (within 1e-5) wherever it is known. With --similar: B is A's scene seen another
way (for example through a map file): at least 90 % of the cells known in either are known in both,
the lethal cells of either agree on at least 70 % of them (the class rule's majorities per cell
come from points in one and from leaves in the other), and the mean |t_A - t_B| on the cells both
call traversable is at most 0.05.

usage: check_same_costmap.py [--similar] A B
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


def similar(a: dict[str, array], b: dict[str, array]) -> int:
    sa, sb = a["state"], b["state"]
    known_a = {i for i, s in enumerate(sa) if s != 0}
    known_b = {i for i, s in enumerate(sb) if s != 0}
    known_iou = len(known_a & known_b) / max(1, len(known_a | known_b))
    lethal_a = {i for i, s in enumerate(sa) if s == 2}
    lethal_b = {i for i, s in enumerate(sb) if s == 2}
    lethal_iou = len(lethal_a & lethal_b) / max(1, len(lethal_a | lethal_b))
    both = [i for i in known_a & known_b if sa[i] == 1 and sb[i] == 1]
    mean_diff = sum(abs(a["traversability"][i] - b["traversability"][i]) for i in both) / max(1, len(both))
    print(f"known {len(known_a)} / {len(known_b)} cells, IoU {known_iou:.3f}; lethal {len(lethal_a)} / "
          f"{len(lethal_b)}, IoU {lethal_iou:.3f}; mean |dt| {mean_diff:.4f} on {len(both)} traversable cells")
    if known_iou >= 0.9 and lethal_iou >= 0.7 and mean_diff <= 0.05 and both:
        print("check_same_costmap: similar")
        return 0
    return 1


def main() -> int:
    args = sys.argv[1:]
    mode_similar = bool(args) and args[0] == "--similar"
    if mode_similar:
        args = args[1:]
    if len(args) != 2:
        print(__doc__)
        return 2
    a, b = tensors(args[0]), tensors(args[1])
    if mode_similar:
        return similar(a, b)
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

"""Minimal safetensors reader/writer (the `safetensors` package is not in Debian 12).

Layout: 8-byte little-endian header length N, N bytes of JSON (name -> {dtype, shape,
data_offsets [begin, end)} relative to the data section, plus ``__metadata__``: str -> str), then the
raw little-endian tensors, contiguous in the order of their offsets, with nothing after the last one.
"""
from __future__ import annotations

import json
import struct
from typing import Dict, Tuple

import numpy as np

DTYPES: Dict[str, np.dtype] = {
    "F64": np.dtype("<f8"), "F32": np.dtype("<f4"), "F16": np.dtype("<f2"),
    "I64": np.dtype("<i8"), "I32": np.dtype("<i4"), "U8": np.dtype("u1"),
}
_NAMES = {v: k for k, v in DTYPES.items()}


def save(path: str, tensors: Dict[str, np.ndarray], metadata: Dict[str, str]) -> None:
    header: Dict[str, object] = {"__metadata__": dict(metadata)}
    offset = 0
    blobs = []
    for name, arr in tensors.items():
        a = np.ascontiguousarray(arr)
        dt = a.dtype.newbyteorder("<") if a.dtype.byteorder not in ("|", "<", "=") else a.dtype
        a = a.astype(dt, copy=False)
        if np.dtype(a.dtype.str) not in _NAMES:
            raise ValueError(f"{path}: tensor {name}: unsupported dtype {a.dtype}")
        raw = a.tobytes()
        header[name] = {"dtype": _NAMES[np.dtype(a.dtype.str)], "shape": list(a.shape),
                        "data_offsets": [offset, offset + len(raw)]}
        blobs.append(raw)
        offset += len(raw)
    hjson = json.dumps(header, separators=(",", ":")).encode()
    hjson += b" " * ((8 - len(hjson) % 8) % 8)  # keeps the data section 8-byte aligned
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(hjson)))
        f.write(hjson)
        for raw in blobs:
            f.write(raw)


def load(path: str) -> Tuple[Dict[str, np.ndarray], Dict[str, str]]:
    with open(path, "rb") as f:
        data = f.read()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8:8 + n])
    meta = header.pop("__metadata__", {})
    out = {}
    base = 8 + n
    for name, info in header.items():
        b, e = info["data_offsets"]
        out[name] = np.frombuffer(data[base + b:base + e], dtype=DTYPES[info["dtype"]]).reshape(info["shape"])
    return out, meta

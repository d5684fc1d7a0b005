#!/usr/bin/env python3
"""Parity of the C++ engine with PyTorch on freshly exported random full-size models.

Exports random default-size CostNets (with LSTM, without LSTM, and F16 weights) with
training/trav_costmap, runs them through the C++ `trav_infer` program and compares its outputs with
PyTorch's float64 forward pass of the same weights (tolerance 1e-5 absolute). Exits 77 (ctest: skipped)
with a message when PyTorch cannot be imported.

  test_nn_parity.py --trav-infer build/bin/trav_infer [--workdir /tmp/x]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import List, Optional

SKIP = 77
TOL = 1e-5  # full-size float32 engine vs float64: measured <= 4.4e-7 (features, AVX-512), 20x below


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trav-infer", required=True, help="path of the trav_infer program")
    p.add_argument("--workdir", default=None, help="where to write the files (default: a temporary directory)")
    p.add_argument("--seed", type=int, default=4242)
    a = p.parse_args(argv)
    try:
        import numpy as np
        import torch
    except ImportError as e:
        print(f"SKIPPED: PyTorch/numpy not importable by {sys.executable} ({e}); "
              "install python3-torch (scripts/setup.sh) to run this check")
        return SKIP
    root = Path(__file__).resolve().parents[2]
    sys.path.insert(0, str(root / "training"))
    from make_golden import realistic_patches  # noqa: E402
    from trav_costmap import safetensors_io  # noqa: E402
    from trav_costmap.config import CostNetConfig  # noqa: E402
    from trav_costmap.export import export, load  # noqa: E402
    from trav_costmap.model import CostNet, randomize_batchnorm  # noqa: E402

    torch.set_num_threads(2)
    work = Path(a.workdir or tempfile.mkdtemp(prefix="trav_nn_parity_"))
    work.mkdir(parents=True, exist_ok=True)
    failures = 0
    for name, overrides, dtype in [("lstm", {}, "F32"), ("nolstm", {"use_lstm": False}, "F32"), ("lstm_f16", {}, "F16")]:
        torch.manual_seed(a.seed)
        cfg = CostNetConfig(**overrides)
        model = CostNet(cfg)
        randomize_batchnorm(model, torch.Generator().manual_seed(a.seed))
        with torch.no_grad():
            model.head.weight.mul_(4.0)
        weights = work / f"{name}.safetensors"
        export(model.eval(), str(weights), dtype)
        g = torch.Generator().manual_seed(a.seed + 1)
        n, b, t = 150, 130, cfg.seq_len  # > 2 chunks of 64 patches, > 1 chunk of 128 sequences
        patches = realistic_patches(n, cfg, g)
        seq = torch.randint(0, n, (b, t), generator=g, dtype=torch.int32)
        vel = torch.tensor([0.55, -0.7], dtype=torch.float64)
        inputs, outputs = work / f"{name}_in.safetensors", work / f"{name}_out.safetensors"
        safetensors_io.save(str(inputs), {"patches": patches.numpy(), "sequences": seq.numpy(), "velocity": vel.numpy()}, {})
        r = subprocess.run([a.trav_infer, "--weights", str(weights), "--inputs", str(inputs), "--out", str(outputs),
                            "--threads", "2"], capture_output=True, text=True)
        if r.returncode != 0:
            print(f"{name}: trav_infer failed ({r.returncode}): {r.stderr}")
            failures += 1
            continue
        got, _ = safetensors_io.load(str(outputs))
        ref = load(str(weights))  # what the file holds (fp16-rounded for F16)
        with torch.no_grad():
            exp64 = ref.double().forward_indexed(patches.double(), seq, vel).numpy()
            f64 = ref.patch_features((patches.double())).numpy()
            exp32 = load(str(weights)).forward_indexed(patches, seq, vel.float()).numpy()
        err = float(np.abs(got["traversability"] - exp64).max())
        ferr = float(np.abs(got["features"] - f64).max())
        err32 = float(np.abs(got["traversability"] - exp32).max())
        ok = err <= TOL and ferr <= TOL
        failures += 0 if ok else 1
        print(f"{name} ({dtype}, width {cfg.trunk_width}, {b} outputs, T={t}): max |C++ - torch float64| = {err:.3g} "
              f"(features {ferr:.3g}), vs torch float32 {err32:.3g}, spread of outputs "
              f"[{got['traversability'].min():.3f}, {got['traversability'].max():.3f}]: {'ok' if ok else 'FAIL'}")
    print("parity: ok" if failures == 0 else f"parity: {failures} failures")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

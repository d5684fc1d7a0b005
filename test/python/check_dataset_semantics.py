#!/usr/bin/env python3
"""Checks a trav_dataset --semantics mix file through the training side's reader (ctest
trav_dataset_semantics_file): every sample carries its drive's semantics, the recording gave one
drive of each, both copies have the same labels at the same times, the segmenter's copy has other
classes somewhere, and train.py reports the test MSE of each half. Exit 77 (skipped) without PyTorch.

usage: check_dataset_semantics.py MIX_FILE [TRUTH_FILE]
  TRUTH_FILE (optional): a file written with --semantics truth, whose samples must all read as truth.
"""
from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def main() -> int:
    if importlib.util.find_spec("torch") is None:
        print(f"SKIPPED: torch is not importable by {sys.executable}")
        return 77
    import torch

    sys.path.insert(0, str(ROOT / "training"))
    from trav_costmap import data as dataset  # noqa: E402
    from trav_costmap.config import CostNetConfig  # noqa: E402
    from trav_costmap.model import CostNet  # noqa: E402
    from train import per_semantics  # noqa: E402

    d = dataset.load([sys.argv[1]])
    meta = d.meta[0]
    assert json.loads(meta["trajectory_semantics"]) == ["truth", "segmenter"], meta.get("trajectory_semantics")
    assert meta["segmenter"].endswith("fastscnn.safetensors"), meta.get("segmenter")
    assert d.names[0] == d.names[1], d.names
    sem = d.sample_semantics()
    assert torch.equal(sem, d.trajectory), "each sample's semantics must be its drive's (0 truth, 1 segmenter)"
    truth, seg = sem == 0, sem == 1
    assert int(truth.sum()) > 20 and int(seg.sum()) > 20, (int(truth.sum()), int(seg.sum()))
    # The same IMU: the samples at the same time in both copies have the same label.
    tensors_time = dataset.safetensors_io.load(sys.argv[1])[0]["time"]
    time = torch.from_numpy(tensors_time.astype("float32"))
    by_time = {round(float(t), 4): float(l) for t, l in zip(time[truth], d.label[truth])}
    same = [(by_time[round(float(t), 4)], float(l)) for t, l in zip(time[seg], d.label[seg]) if round(float(t), 4) in by_time]
    assert len(same) > 20, len(same)
    assert all(a == b for a, b in same), "both copies must carry the same labels at the same times"
    # The classes differ somewhere: the mean colour of the known cells differs between the halves.
    valid = d.patches[:, 6] > 0.5
    colour = [float(d.patches[m][:, 0][valid[m]].mean()) for m in (truth, seg)]
    assert colour[0] != colour[1], colour
    # train.py reports both halves.
    torch.manual_seed(0)
    model = CostNet(CostNetConfig(trunk_width=4))
    report = per_semantics(model, d, "ours")
    assert set(report) == {"truth", "segmenter"}, report
    assert all(r["sequences"] > 0 and r["test_loss"] >= 0 for r in report.values()), report
    assert sum(r["sequences"] for r in report.values()) == len(d)
    if len(sys.argv) > 2:
        t = dataset.load([sys.argv[2]])
        assert int(t.sample_semantics().sum()) == 0 and per_semantics(model, t, "ours") == {}
    print(f"ok: {int(truth.sum())} truth and {int(seg.sum())} segmenter samples, {len(same)} compared labels, "
          f"mean red {colour[0]:.4f} / {colour[1]:.4f}, per_semantics {json.dumps(report)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

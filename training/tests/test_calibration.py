"""The output calibration: isotonic fit, the map as the engine applies it, reliability, and the
calibrate.py round trip into a weights file's metadata."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: the training tests need it")

from trav_costmap import calibration, safetensors_io  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import export  # noqa: E402
from trav_costmap.model import CostNet  # noqa: E402

from test_training import fake_dataset  # noqa: E402

TRAINING = Path(__file__).resolve().parents[1]


def test_pool_adjacent_violators_gives_the_closest_non_decreasing_sequence() -> None:
    y = np.array([0.1, 0.5, 0.3, 0.7, 0.6, 0.9])
    fitted = calibration.pool_adjacent_violators(y, np.ones(6))
    assert np.all(np.diff(fitted) >= 0)
    assert np.allclose(fitted, [0.1, 0.4, 0.4, 0.65, 0.65, 0.9])
    # Weights pull the pooled value towards the heavier point.
    assert np.allclose(calibration.pool_adjacent_violators(np.array([0.8, 0.2]), np.array([3.0, 1.0])), [0.65, 0.65])


def test_fit_recovers_a_known_probability_and_is_monotone() -> None:
    # Outputs in [0, 1]; the event happens with probability p(raw) = raw^2: a compressed network.
    rng = np.random.default_rng(3)
    raw = rng.uniform(0, 1, 20000)
    event = rng.uniform(0, 1, raw.size) < raw ** 2
    x, y = calibration.fit(raw, event, bins=40)
    assert np.all(np.diff(x) > 0) and np.all(np.diff(y) >= 0)
    assert 0.0 <= min(y) and max(y) <= 1.0
    grid = np.linspace(0.1, 0.9, 9)
    assert np.allclose(calibration.apply(x, y, grid), grid ** 2, atol=0.05)
    # Calibrated, the reliability diagram lies on the diagonal; raw, it does not.
    raw_rel = calibration.reliability(raw, event)
    cal_rel = calibration.reliability(calibration.apply(x, y, raw), event)
    assert cal_rel["ece"] < 0.02 < raw_rel["ece"]
    with pytest.raises(ValueError):
        calibration.fit(raw[:10], event[:10], bins=40)


def test_calibrate_writes_the_map_into_the_weights_metadata(tmp_path: Path) -> None:
    for name, seed in (("val", 1), ("test", 2)):
        fake_dataset(tmp_path / f"{name}.safetensors", n=400, drives=2, seed=seed)
    torch.manual_seed(0)
    weights = tmp_path / "w.safetensors"
    export(CostNet(CostNetConfig(trunk_width=4, lstm_hidden=8)), str(weights), "F32")
    before, _ = safetensors_io.load(str(weights))
    r = subprocess.run([sys.executable, str(TRAINING / "calibrate.py"), "--weights", str(weights), "--val",
                        str(tmp_path / "val.safetensors"), "--test", str(tmp_path / "test.safetensors"), "--bins", "8",
                        "--plot", str(tmp_path / "rel.png"), "--json", str(tmp_path / "cal.json")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    tensors, meta = safetensors_io.load(str(weights))
    cal = json.loads(meta["calibration"])
    assert cal["threshold"] == calibration.DEFAULT_THRESHOLD
    assert len(cal["x"]) == len(cal["y"]) >= 2 and np.all(np.diff(cal["x"]) > 0)
    assert set(tensors) == set(before) and all(np.array_equal(tensors[k], before[k]) for k in before)
    assert (tmp_path / "rel.png").stat().st_size > 1000
    assert "calibrated" in json.loads((tmp_path / "cal.json").read_text())["test"]

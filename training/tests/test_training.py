"""The training side: data set reader, model shapes, export round trip, a tiny training run.
Skipped as a whole (with the reason) where PyTorch is not importable."""
from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: the training tests need it")

from trav_costmap import data as dataset  # noqa: E402
from trav_costmap import safetensors_io  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import export, load  # noqa: E402
from trav_costmap.model import CostNet  # noqa: E402

TRAINING = Path(__file__).resolve().parents[1]


def fake_dataset(path: Path, n: int = 40, drives: int = 2, seed: int = 0) -> None:
    """A file in trav_dataset's format: smooth samples (label 0.5, flat patches) and rough ones."""
    rng = np.random.default_rng(seed)
    patches = np.zeros((n, 7, 10, 10), dtype=np.float16)
    patches[:, 6] = 1.0
    rough = np.arange(n) % 3 == 0
    patches[rough, 4] = 0.05  # flatness
    label = np.where(rough, 0.05, 0.5).astype(np.float32) + rng.normal(0, 0.01, n).astype(np.float32)
    traj = (np.arange(n) * drives // n).astype(np.int32)
    seqs = np.array([list(range(i - 4, i + 1)) for i in range(4, n) if traj[i - 4] == traj[i]], dtype=np.int32)
    tensors = {"patches": patches, "velocity": np.tile(np.array([[0.8, 0.0]], np.float32), (n, 1)),
               "label": label, "hdif_bandpower": (1 - label).astype(np.float32), "hdif_cost": (1 - label).astype(np.float32),
               "trajectory": traj, "time": (np.arange(n) * 0.1).astype(np.float32), "sequences": seqs}
    meta = {"format": dataset.FORMAT, "trajectories": json.dumps([f"d{i}" for i in range(drives)]), "config": "{}"}
    safetensors_io.save(str(path), tensors, meta)


def test_reader_concatenates_files_and_offsets_indices(tmp_path: Path) -> None:
    fake_dataset(tmp_path / "a.safetensors", n=20, drives=1)
    fake_dataset(tmp_path / "b.safetensors", n=30, drives=2, seed=1)
    d = dataset.load([tmp_path / "a.safetensors", tmp_path / "b.safetensors"])
    assert d.patches.shape == (50, 7, 10, 10)
    assert d.names == ["a:d0", "b:d0", "b:d1"]
    assert int(d.sequences.min()) >= 0 and int(d.sequences.max()) < 50
    assert int(d.sequences[-1, -1]) == 49  # the second file's indices are shifted
    assert int(d.trajectory[-1]) == 2
    assert torch.allclose(d.target("hdif"), 1 - d.hdif_cost)


def test_reader_gives_each_sample_its_drives_semantics(tmp_path: Path) -> None:
    # A file with the drives' semantics (trav_dataset --semantics mix: truth, then segmenter) and one
    # written before they were recorded (every drive truth).
    fake_dataset(tmp_path / "old.safetensors", n=20, drives=1)
    fake_dataset(tmp_path / "mix.safetensors", n=30, drives=2, seed=1)
    tensors, meta = safetensors_io.load(str(tmp_path / "mix.safetensors"))
    meta["trajectory_semantics"] = json.dumps(["truth", "segmenter"])
    safetensors_io.save(str(tmp_path / "mix.safetensors"), tensors, meta)
    d = dataset.load([tmp_path / "old.safetensors", tmp_path / "mix.safetensors"])
    expected = torch.tensor([0] * 20 + [0] * 15 + [1] * 15)
    assert torch.equal(d.sample_semantics(), expected)
    assert torch.equal(d.to(torch.device("cpu")).sample_semantics(), expected)
    assert [dataset.SEMANTICS[int(k)] for k in d.semantics[[0, 25, 49]]] == ["truth", "truth", "segmenter"]
    meta["trajectory_semantics"] = json.dumps(["truth"])
    safetensors_io.save(str(tmp_path / "bad.safetensors"), tensors, meta)
    with pytest.raises(ValueError, match="1 drive semantics for 2 drives"):
        dataset.load([tmp_path / "bad.safetensors"])
    meta["trajectory_semantics"] = json.dumps(["truth", "lidar"])
    safetensors_io.save(str(tmp_path / "bad.safetensors"), tensors, meta)
    with pytest.raises(ValueError, match="unknown drive semantics"):
        dataset.load([tmp_path / "bad.safetensors"])


def test_reader_refuses_other_files(tmp_path: Path) -> None:
    safetensors_io.save(str(tmp_path / "w.safetensors"), {"x": np.zeros(2, np.float32)}, {"format": "weights"})
    with pytest.raises(ValueError, match="not a trav_costmap data set"):
        dataset.load([tmp_path / "w.safetensors"])


def test_balance_weights_equalise_bins() -> None:
    t = torch.tensor([0.05] * 10 + [0.55] * 90)
    w = dataset.balance_weights(t)
    assert torch.isclose(w[:10].sum(), w[10:].sum())


def test_model_shapes_and_indexed_forward_match() -> None:
    torch.manual_seed(0)
    model = CostNet(CostNetConfig(trunk_width=8)).eval()
    patches = torch.rand(12, 7, 10, 10)
    seqs = torch.tensor([[0, 1, 2, 3, 4], [5, 6, 7, 8, 9], [2, 3, 4, 10, 11]])
    v = torch.tensor([0.7, 0.3])
    with torch.no_grad():
        a = model.forward_indexed(patches, seqs, v)
        b = model(patches[seqs], v.expand(3, 2))
    assert a.shape == (3,)
    assert torch.allclose(a, b, atol=1e-6)
    assert bool(((a >= 0) & (a <= 1)).all())


def test_export_round_trip(tmp_path: Path) -> None:
    torch.manual_seed(1)
    model = CostNet(CostNetConfig(trunk_width=8, use_lstm=False)).eval()
    export(model, str(tmp_path / "m.safetensors"), "F32")
    again = load(str(tmp_path / "m.safetensors"))
    x = torch.rand(6, 7, 10, 10)
    s = torch.tensor([[0, 1, 2, 3, 4], [1, 2, 3, 4, 5]])
    with torch.no_grad():
        assert torch.allclose(model.forward_indexed(x, s, torch.tensor([0.5, 0.0])),
                              again.forward_indexed(x, s, torch.tensor([0.5, 0.0])), atol=1e-6)


def test_tiny_training_run_learns_and_exports(tmp_path: Path) -> None:
    for name, seed in (("train", 0), ("val", 1), ("test", 2)):
        fake_dataset(tmp_path / f"{name}.safetensors", n=60, drives=2, seed=seed)
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, str(TRAINING / "train.py"), "--train", str(tmp_path / "train.safetensors"),
                        "--val", str(tmp_path / "val.safetensors"), "--test", str(tmp_path / "test.safetensors"),
                        "--epochs", "15", "--batch", "16", "--lr", "3e-3", "--set", "trunk_width=4", "lstm_hidden=8",
                        "--out-dir", str(out), "--export", str(out / "w.safetensors")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    metrics = json.loads((out / "metrics.json").read_text())
    # Rough and smooth patches differ in one channel: the model must beat the constant predictor.
    assert metrics["test_loss"] < metrics["test_loss_constant"]
    assert (out / "w.safetensors").exists()
    assert load(str(out / "w.safetensors")).config.trunk_width == 4


def test_mirrored_sequences_are_the_flipped_patches_with_negated_omega(tmp_path: Path) -> None:
    from train import batch_forward  # noqa: E402
    fake_dataset(tmp_path / "a.safetensors", n=20, drives=1)
    d = dataset.load([tmp_path / "a.safetensors"])
    g = torch.Generator().manual_seed(3)
    d.patches = torch.rand(d.patches.shape, generator=g)  # asymmetric patches
    d.velocity[:, 1] = torch.linspace(-0.5, 0.5, d.velocity.shape[0])
    model = CostNet(CostNetConfig.from_dict({**CostNetConfig().to_dict(), "trunk_width": 4})).eval()
    seq = d.sequences[:6]
    mirror = torch.tensor([True, False, True, False, False, True])
    with torch.no_grad():
        got = batch_forward(model, d, seq, mirror)
        plain = batch_forward(model, d, seq)
        omega_negated = d.velocity.clone()
        omega_negated[:, 1] *= -1
        flipped = dataclasses.replace(d, patches=d.patches.flip(-2), velocity=omega_negated)
        by_hand = batch_forward(model, flipped, seq)
    assert torch.allclose(got[~mirror], plain[~mirror], atol=1e-6)
    assert torch.allclose(got[mirror], by_hand[mirror], atol=1e-6)
    assert not torch.allclose(got[mirror], plain[mirror], atol=1e-4)  # the mirror is really applied

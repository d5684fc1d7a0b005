"""Class-aware crop sampling of train_segmentation.py (--rare-crops): on a synthetic label set with a
class at 0.1 % of the pixels, the sampler puts that class into far more crops than uniform crops do,
every rare-centred crop contains its pixel (also at the image borders), and the crops are a function
of the seed alone."""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Tuple

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: the training tests need it")

TRAINING = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(TRAINING))
import train_segmentation as ts  # noqa: E402

CROP = (32, 24)  # W x H
STONE, FALLEN = 5, 9


def synthetic_set() -> Tuple[np.ndarray, np.ndarray]:
    """20 label images of 128 x 96 (245,760 px): ground and trail; stone as one 4 x 4 blob in 16
    images (256 px, 0.104 %), the first four blobs in the image corners; fallen_trunk as one 8 x 8
    blob in 4 images (0.104 %); trunk, at 2.4 %, is not rare."""
    n, h, w = 20, 96, 128
    labels = np.ones((n, h, w), np.uint8)
    labels[:, 60:] = 2
    labels[:, 10:40, 50:60] = 8  # trunk: 300 px per image (2.4 %)
    rng = np.random.default_rng(7)
    corners = [(0, 0), (0, w - 4), (h - 4, 0), (h - 4, w - 4)]
    for k in range(16):
        y, x = corners[k] if k < 4 else (int(rng.integers(h - 4)), int(rng.integers(w - 4)))
        labels[k, y:y + 4, x:x + 4] = STONE
    for k in range(16, 20):
        labels[k, 40:48, 90:98] = FALLEN
    images = np.repeat(labels[..., None] * 20, 3, axis=-1).astype(np.uint8)
    return images, labels


def frequencies(labels: np.ndarray) -> np.ndarray:
    f = np.bincount(labels.reshape(-1), minlength=len(ts.SEMANTIC_CLASSES)).astype(np.float64)
    return f / f.sum()


def share_of_crops_with(cls: int, labels: np.ndarray, images: np.ndarray, p: float, seed: int,
                        batches: int = 50, batch: int = 8) -> float:
    rare = ts.rare_positions(labels, ts.rare_classes(frequencies(labels), 0.01), 1000, np.random.default_rng([seed, 1]))
    rng = np.random.default_rng(seed)
    hits = total = 0
    for _ in range(batches):
        _, y = ts.sample_batch(images, labels, batch, CROP, rng, rare, p)
        hits += int((y == cls).flatten(1).any(1).sum())
        total += y.shape[0]
    return hits / total


def test_rare_classes_are_those_below_the_share() -> None:
    _, labels = synthetic_set()
    freq = frequencies(labels)
    assert freq[STONE] == pytest.approx(0.00104, abs=1e-4)
    assert ts.rare_classes(freq, 0.01) == [STONE, FALLEN]
    assert ts.rare_classes(freq, 0.03) == [STONE, 8, FALLEN]
    assert ts.rare_classes(freq, 1e-4) == []


def test_positions_are_the_class_pixels_and_the_cap_subsamples_them() -> None:
    _, labels = synthetic_set()
    pos = ts.rare_positions(labels, [STONE, FALLEN, 10], 10**6, np.random.default_rng(0))
    assert pos[STONE].size == 256 and pos[FALLEN].size == 256 and pos[10].size == 0
    assert np.all(labels.reshape(-1)[pos[STONE]] == STONE)
    capped = ts.rare_positions(labels, [STONE], 64, np.random.default_rng(0))[STONE]
    assert 20 <= capped.size <= 120  # ~64 kept of 256
    assert np.all(labels.reshape(-1)[capped] == STONE)


def test_rare_crops_oversample_a_class_at_a_tenth_of_a_percent() -> None:
    images, labels = synthetic_set()
    uniform = share_of_crops_with(STONE, labels, images, 0.0, seed=3)
    rare = share_of_crops_with(STONE, labels, images, 0.5, seed=3)
    # Half of the crops are rare-centred, half of those (two rare classes) on stone: >= 25 % + chance.
    assert rare >= 0.2
    assert rare >= 2.5 * uniform, (rare, uniform)
    assert share_of_crops_with(FALLEN, labels, images, 0.5, seed=3) >= 0.2


def test_every_rare_centred_crop_contains_its_class_also_at_the_borders() -> None:
    images, labels = synthetic_set()
    pos = ts.rare_positions(labels, [STONE], 1000, np.random.default_rng(0))
    rng = np.random.default_rng(5)
    corners = 0
    for _ in range(400):
        k, y0, x0 = ts.rare_crop_origin(pos, labels.shape, CROP, rng)
        assert 0 <= y0 <= labels.shape[1] - CROP[1] and 0 <= x0 <= labels.shape[2] - CROP[0]
        assert np.any(labels[k, y0:y0 + CROP[1], x0:x0 + CROP[0]] == STONE)
        corners += k < 4
    assert corners > 50  # the corner blobs (clamped crops) were drawn
    _, y = ts.sample_batch(images, labels, 64, CROP, np.random.default_rng(1), pos, 1.0)
    assert bool((y == STONE).flatten(1).any(1).all())


def test_sampling_is_deterministic_per_seed_and_off_at_zero() -> None:
    images, labels = synthetic_set()
    rare = ts.rare_positions(labels, [STONE, FALLEN], 1000, np.random.default_rng(0))

    def batches(seed: int, p: float, rare_pos=rare) -> list:
        rng = np.random.default_rng(seed)
        return [ts.sample_batch(images, labels, 8, CROP, rng, rare_pos, p) for _ in range(5)]

    def same(a: list, b: list) -> bool:
        return all(torch.equal(x1, x2) and torch.equal(y1, y2) for (x1, y1), (x2, y2) in zip(a, b))

    assert same(batches(4, 0.5), batches(4, 0.5))
    assert not same(batches(4, 0.5), batches(5, 0.5))
    # rare_p = 0 draws exactly the crops of a run without the option (the shipped run's stream).
    assert same(batches(4, 0.0), batches(4, 0.0, rare_pos=None))
    assert not same(batches(4, 0.5), batches(4, 0.0))


def test_training_with_rare_crops_records_the_rare_classes(tmp_path: Path) -> None:
    from PIL import Image
    images, labels = synthetic_set()
    for split, ks in (("train", range(0, 20, 2)), ("eval", range(1, 4))):
        (tmp_path / split).mkdir()
        for k in ks:
            Image.fromarray(images[k]).save(tmp_path / split / f"d_s{k}_r_{k:06d}_rgb.png")
            Image.fromarray(labels[k]).save(tmp_path / split / f"d_s{k}_r_{k:06d}_label.png")
    args = ["--train", str(tmp_path / "train"), "--eval", str(tmp_path / "eval"), "--iterations", "2", "--batch", "2",
            "--crop", "32x32", "--threads", "1", "--out-dir", str(tmp_path / "run"), "--rare-crops", "0.5"]
    assert ts.main(args) == 0
    r = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert r["rare_crops"] == 0.5 and r["rare_classes"] == ["stone", "fallen_trunk"] and r["iterations"] == 2
    with pytest.raises(SystemExit, match="no class"):
        ts.main(args + ["--rare-share", "1e-5"])
    with pytest.raises(SystemExit, match="fraction"):
        ts.main(args + ["--rare-crops", "1.5"])

"""Fast-SCNN on the training side: shapes, config checks, export round trip, the metrics and the
augmentation of train_segmentation.py, and a tiny end-to-end training run on synthetic images."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: the training tests need it")

from trav_costmap.fastscnn import FastSCNN, FastScnnConfig, export, load  # noqa: E402
from trav_costmap.semantic_classes import SEMANTIC_CLASSES  # noqa: E402

TRAINING = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(TRAINING))
import train_segmentation  # noqa: E402

SMALL = FastScnnConfig(downsample_channels=[4, 6, 8], block_channels=[8, 8, 12], block_repeats=[1, 1, 1],
                       expansion=2, fusion_channels=8)


@pytest.mark.parametrize("size", [(64, 48), (70, 45), (33, 40)])
def test_logits_have_the_input_size_and_one_channel_per_class(size: tuple) -> None:
    w, h = size
    m = FastSCNN(SMALL).eval()
    with torch.no_grad():
        y = m(torch.rand(2, 3, h, w))
    assert y.shape == (2, len(SEMANTIC_CLASSES), h, w)
    f = m.features(torch.rand(1, 3, h, w))
    assert f["ds2"].shape[2:] == f["fusion"].shape[2:]  # the fusion runs at 1/8


def test_the_default_config_is_the_published_network() -> None:
    m = FastSCNN()
    params = sum(p.numel() for p in m.parameters())
    assert 1.0e6 < params < 1.3e6  # the paper: 1.11 million
    assert m.config.num_classes == len(SEMANTIC_CLASSES)


def test_config_round_trip_and_validation() -> None:
    c = FastScnnConfig.from_dict(json.loads(SMALL.to_json()))
    assert c == SMALL
    with pytest.raises(ValueError, match="unknown config keys"):
        FastScnnConfig.from_dict({**SMALL.to_dict(), "surprise": 1})
    with pytest.raises(ValueError, match="block_strides"):
        FastScnnConfig.from_dict({**SMALL.to_dict(), "block_strides": [2, 3, 1]})
    with pytest.raises(ValueError, match="pyramid"):
        FastScnnConfig.from_dict({**SMALL.to_dict(), "block_channels": [8, 8, 10]})


def test_export_round_trip(tmp_path: Path) -> None:
    torch.manual_seed(0)
    m = FastSCNN(SMALL).eval()
    x = torch.rand(1, 3, 48, 64)
    export(m, str(tmp_path / "f32.safetensors"), "F32")
    export(m, str(tmp_path / "f16.safetensors"), "F16")
    with torch.no_grad():
        want = m(x)
        assert torch.equal(load(str(tmp_path / "f32.safetensors"))(x), want)
        assert torch.allclose(load(str(tmp_path / "f16.safetensors"))(x), want, atol=5e-2)
    from trav_costmap import safetensors_io
    tensors, meta = safetensors_io.load(str(tmp_path / "f32.safetensors"))
    assert meta["architecture"] == "trav_costmap.FastSCNN"
    assert json.loads(meta["config"]) == SMALL.to_dict()
    assert not any(k.endswith("num_batches_tracked") for k in tensors)


def test_metrics_per_class_iou_and_mean() -> None:
    n = len(SEMANTIC_CLASSES)
    cm = np.zeros((n, n), np.int64)
    cm[1, 1], cm[1, 2] = 6, 2   # ground: 6 right, 2 read as trail
    cm[2, 2] = 4                # trail: 4 right (+2 false positives)
    m = train_segmentation.metrics(cm)
    assert m["iou"]["ground"] == pytest.approx(6 / 8, abs=1e-4)  # rounded to 4 digits
    assert m["iou"]["trail"] == pytest.approx(4 / 6, abs=1e-4)
    assert m["iou"]["rock"] is None  # absent from the truth
    assert m["miou"] == pytest.approx((6 / 8 + 4 / 6) / 2, abs=1e-4)
    assert m["pixel_accuracy"] == pytest.approx(10 / 12, abs=1e-4)


def test_augmentation_keeps_range_and_changes_colours() -> None:
    g = torch.Generator().manual_seed(3)
    x = torch.rand(4, 3, 32, 40, generator=g)
    y = train_segmentation.augment(x.clone(), g)
    assert y.shape == x.shape
    assert float(y.min()) >= 0.0 and float(y.max()) <= 1.0
    assert float((y - x).abs().mean()) > 0.01


def test_tiny_training_run_writes_weights_and_metrics(tmp_path: Path) -> None:
    from PIL import Image
    rng = np.random.default_rng(0)
    for split, n in (("train", 3), ("eval", 2), ("test", 2)):
        (tmp_path / split).mkdir()
        for k in range(n):
            lab = np.zeros((48, 64), np.uint8)
            lab[24:] = 1
            lab[30:40, 10:30] = 8
            img = np.stack([lab * 20 + 50, lab * 10 + 90, 200 - lab * 15], -1).astype(np.uint8)
            img = np.clip(img + rng.integers(-5, 5, img.shape), 0, 255).astype(np.uint8)
            Image.fromarray(img).save(tmp_path / split / f"d_s{k}_r_{k:06d}_rgb.png")
            Image.fromarray(lab).save(tmp_path / split / f"d_s{k}_r_{k:06d}_label.png")
    out = tmp_path / "run"
    rc = train_segmentation.main(["--train", str(tmp_path / "train"), "--eval", str(tmp_path / "eval"),
                                  "--iterations", "3", "--batch", "2", "--crop", "32x32", "--threads", "1",
                                  "--out-dir", str(out), "--export", str(tmp_path / "w.safetensors"),
                                  "--test", str(tmp_path / "test"), "--class-weight-power", "0.25"])
    assert rc == 0
    r = json.loads((out / "metrics.json").read_text())
    assert r["iterations"] == 3 and r["eval_images"] == 2
    assert r["test_images"] == 2 and 0.0 <= r["test_miou"] <= 1.0 and set(r["test_iou"]) == set(r["iou"])
    assert r["class_weight_power"] == 0.25 and len(r["class_weights"]) == len(SEMANTIC_CLASSES)
    assert "Test seeds" in (out / "metrics.md").read_text()
    assert set(r["iou"]) == {c.name for c in SEMANTIC_CLASSES}
    assert load(str(tmp_path / "w.safetensors")).config == FastScnnConfig()
    assert "mean IoU" in (out / "metrics.md").read_text()


def test_class_weights_follow_the_power_and_leave_absent_classes_out() -> None:
    freq = np.array([0.0, 0.64, 0.32, 0.04, 0.0])
    flat = train_segmentation.class_weights(freq, 0.0)
    assert flat.tolist() == [0.0, 1.0, 1.0, 1.0, 0.0]
    w = train_segmentation.class_weights(freq, 0.5)
    assert w[0] == 0.0 and w[4] == 0.0
    assert w[[1, 2, 3]].mean() == pytest.approx(1.0)
    assert w[3] / w[1] == pytest.approx(4.0)  # sqrt(0.64 / 0.04)
    assert w[2] / w[1] == pytest.approx(np.sqrt(2.0))
    with pytest.raises(SystemExit):
        train_segmentation.main(["--train", "x", "--eval", "y", "--class-weight-power", "2"])


def test_training_folders_of_two_sizes_give_batches_of_each_size_in_proportion() -> None:
    big = (np.zeros((6, 48, 64, 3), np.uint8), np.ones((6, 48, 64), np.uint8))
    small = (np.zeros((2, 24, 32, 3), np.uint8), np.full((2, 24, 32), 2, np.uint8))
    ts = train_segmentation.TrainingSet([big, small], (64, 48))
    assert ts.sizes() == [(64, 48), (32, 24)] and len(ts) == 8
    # The crop is cut to each folder's size: --crop 64x48 is the whole image of both.
    assert ts.crops == [(64, 48), (32, 24)]
    rng = np.random.default_rng(3)
    shapes = [tuple(ts.batch(2, rng)[1].shape) for _ in range(400)]
    assert set(shapes) == {(2, 48, 64), (2, 24, 32)}
    assert shapes.count((2, 24, 32)) / len(shapes) == pytest.approx(0.25, abs=0.06)  # 2 of the 8 images
    # Each batch's labels are those of its own folder.
    x, y = ts.batch(2, np.random.default_rng(5))
    assert x.shape[2:] == y.shape[1:] and int(y.max()) == int(y.min()) == (1 if y.shape[1] == 48 else 2)
    freq = ts.frequencies(4)
    assert freq[1] == pytest.approx(6 * 48 * 64 / (6 * 48 * 64 + 2 * 24 * 32)) and freq[0] == 0.0


def test_one_training_folder_draws_the_batches_of_sample_batch_alone() -> None:
    rng_images = np.random.default_rng(0)
    images = rng_images.integers(0, 255, (4, 40, 50, 3), dtype=np.uint8)
    labels = rng_images.integers(0, 5, (4, 40, 50), dtype=np.uint8)
    ts = train_segmentation.TrainingSet([(images, labels)], (32, 32))
    a, b = np.random.default_rng(9), np.random.default_rng(9)
    for _ in range(5):
        xa, ya = ts.batch(3, a)
        xb, yb = train_segmentation.sample_batch(images, labels, 3, (32, 32), b)
        assert torch.equal(xa, xb) and torch.equal(ya, yb)


def test_the_crop_may_exceed_a_smaller_folder_but_not_the_largest(tmp_path: Path) -> None:
    from PIL import Image
    for split, size in (("big", (96, 64)), ("small", (48, 32)), ("eval", (96, 64))):
        (tmp_path / split).mkdir()
        for k in range(2):
            lab = np.zeros((size[1], size[0]), np.uint8)
            lab[size[1] // 2:] = 1
            img = np.stack([lab * 40 + 50, lab * 10 + 90, 200 - lab * 15], -1).astype(np.uint8)
            Image.fromarray(img).save(tmp_path / split / f"d_s{k}_r_{k:06d}_rgb.png")
            Image.fromarray(lab).save(tmp_path / split / f"d_s{k}_r_{k:06d}_label.png")
    args = ["--train", str(tmp_path / "big"), "--train", str(tmp_path / "small"), "--eval", str(tmp_path / "eval"),
            "--iterations", "2", "--batch", "2", "--threads", "1", "--out-dir", str(tmp_path / "run")]
    assert train_segmentation.main(args + ["--crop", "96x64"]) == 0
    r = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert r["train_image_sizes"] == [[96, 64], [48, 32]] and r["train_images"] == 4
    with pytest.raises(SystemExit, match="larger than the largest"):
        train_segmentation.main(args + ["--crop", "96x96"])
    with pytest.raises(SystemExit, match="larger than the largest"):  # one folder, as before
        train_segmentation.main(args[:2] + args[4:] + ["--crop", "128x64"])

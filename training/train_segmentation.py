#!/usr/bin/env python3
"""Trains Fast-SCNN on RGB + label images recorded by `trav_sim --image-dir` and exports it.

  train_segmentation.py --train data_seg/train --eval data_seg/eval --iterations 3000 \
      --out-dir training/runs/fastscnn --export weights/fastscnn.safetensors

Training: random crops (--crop, full-resolution scale, so the network sees objects at the size the
640 x 480 camera shows them) with horizontal flips and photometric augmentation that keeps the
network from learning the simulator's exact colours (per-channel gain and offset = colour jitter and
brightness, contrast, saturation, Gaussian blur, Gaussian noise); cross-entropy weighted by
1/(class frequency)^P (--class-weight-power P, default 0.5: 1/sqrt; 0: unweighted); Adam with a polynomial learning-rate decay. Class-aware crops (--rare-crops P,
default 0 = off): a fraction P of the crops is centred (within +-1/4 of the crop, clamped inside the
image) on a pixel of a rare class (pixel share below --rare-share), the class drawn uniformly among
the rare classes of the training set, then the pixel uniformly among that class's pixels (a uniform
subsample of at most --rare-positions per class is kept). --train may name several folders, one
image size each (the 640 x 480 and the 320 x 240 camera's images of the same drives): each batch
comes from one of them, chosen in proportion to their image counts, with --crop cut to that
folder's size; the class weights count the pixels of all of them. Evaluation: every image of the
--eval folder at full resolution; per-class IoU, mean IoU over the classes present (with and
without "unknown", which in these images is the sky) and pixel accuracy, the same for the --test
folder when given (seeds kept out of every choice), written to
<out-dir>/metrics.json and as a Markdown table to <out-dir>/metrics.md. Deterministic per seed
(up to PyTorch's multithreaded reductions).

A fine-tuning phase from exported weights with class-aware crops (see scripts/train_segmentation.sh
--phase3):

  train_segmentation.py --train data/segmentation/train --eval data/segmentation/eval \
      --init weights/fastscnn.safetensors --rare-crops 0.5 --lr 1e-3 --iterations 3000 \
      --out-dir training/runs/fastscnn_phase3 --export training/runs/fastscnn_phase3/fastscnn.safetensors
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np
import torch
import torch.nn.functional as F
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap.device import DEVICES, pick_device  # noqa: E402
from trav_costmap.fastscnn import FastSCNN, FastScnnConfig, export  # noqa: E402
from trav_costmap.semantic_classes import SEMANTIC_CLASSES  # noqa: E402

try:
    from tqdm import tqdm
except ImportError:  # progress display is optional
    def tqdm(it, **_kw):  # type: ignore
        return it


def load_folder(folder: str) -> Tuple[np.ndarray, np.ndarray, List[str]]:
    """All <stem>_rgb.png / <stem>_label.png pairs of `folder`: (N,H,W,3) uint8, (N,H,W) uint8, stems."""
    rgb_files = sorted(Path(folder).glob("*_rgb.png"))
    if not rgb_files:
        raise SystemExit(f"{folder}: no *_rgb.png images (record them with trav_sim --image-dir)")
    images, labels, stems = [], [], []
    for f in tqdm(rgb_files, desc=f"loading {folder}", leave=False):
        stem = str(f)[: -len("_rgb.png")]
        img = np.asarray(Image.open(f).convert("RGB"))
        lab = np.asarray(Image.open(stem + "_label.png"))
        if lab.shape != img.shape[:2]:
            raise SystemExit(f"{stem}: label {lab.shape} and image {img.shape[:2]} differ in size")
        if lab.max() >= len(SEMANTIC_CLASSES):
            raise SystemExit(f"{stem}: label {lab.max()} outside the semantic table")
        images.append(img)
        labels.append(lab)
        stems.append(Path(stem).name)
    return np.stack(images), np.stack(labels), stems


def gaussian_blur(x: torch.Tensor, sigma: float) -> torch.Tensor:
    r = max(1, int(math.ceil(2 * sigma)))
    k = torch.exp(-0.5 * (torch.arange(-r, r + 1, dtype=torch.float32) / sigma) ** 2)
    k = (k / k.sum()).to(x)
    c = x.shape[1]
    x = F.conv2d(F.pad(x, (r, r, 0, 0), mode="reflect"), k.view(1, 1, 1, -1).repeat(c, 1, 1, 1), groups=c)
    return F.conv2d(F.pad(x, (0, 0, r, r), mode="reflect"), k.view(1, 1, -1, 1).repeat(c, 1, 1, 1), groups=c)


def augment(x: torch.Tensor, g: torch.Generator) -> torch.Tensor:
    """Photometric augmentation of a batch N x 3 x H x W in [0, 1], per image."""
    n = x.shape[0]
    out = []
    for i in range(n):
        im = x[i:i + 1]
        u = torch.rand(8, generator=g)
        # brightness and per-channel gain/offset (colour jitter)
        gain = (0.7 + 0.6 * u[0]) * (0.85 + 0.3 * torch.rand(3, generator=g)).view(1, 3, 1, 1)
        offset = (0.08 * (torch.rand(3, generator=g) - 0.5)).view(1, 3, 1, 1)
        im = im * gain + offset
        # contrast
        mean = im.mean()
        im = (im - mean) * (0.7 + 0.6 * u[1]) + mean
        # saturation
        grey = im.mean(dim=1, keepdim=True)
        im = grey + (im - grey) * (0.6 + 0.8 * u[2])
        # blur (half of the images)
        if u[3] < 0.5:
            im = gaussian_blur(im, 0.3 + 1.2 * float(u[4]))
        # noise
        im = im + (0.04 * float(u[5])) * torch.randn(im.shape, generator=g)
        out.append(im)
    return torch.cat(out).clamp_(0.0, 1.0)


def class_weights(freq: np.ndarray, power: float) -> np.ndarray:
    """Cross-entropy weight per class: 1/freq^power for the classes present (normalised to mean 1
    over them), 0 for the absent ones. power 0 gives 1 for every class present."""
    present = freq > 0
    weight = np.where(present, np.power(np.maximum(freq, 1e-12), -power), 0.0)
    return weight / weight[present].mean()


def rare_classes(freq: np.ndarray, share: float) -> List[int]:
    """Ids of the classes present in the training set whose pixel share is below `share`."""
    return [int(c) for c in np.flatnonzero((freq > 0) & (freq < share))]


def rare_positions(labels: np.ndarray, classes: List[int], cap: int,
                   rng: np.random.Generator) -> Dict[int, np.ndarray]:
    """Per class of `classes`, the flat indices (image * H * W + y * W + x, int64) of a uniform
    subsample of at most about `cap` of its pixels in `labels` (N x H x W): every pixel is kept with
    probability min(1, cap / class pixels), one image at a time, so memory stays at the kept indices
    plus one image. Classes without pixels get an empty array."""
    n, h, w = labels.shape
    per_image = np.stack([np.bincount(labels[k].reshape(-1), minlength=len(SEMANTIC_CLASSES)) for k in range(n)])
    counts = per_image.sum(0)
    keep = {c: min(1.0, cap / counts[c]) if counts[c] else 0.0 for c in classes}
    parts: Dict[int, List[np.ndarray]] = {c: [] for c in classes}
    for k in range(n):
        flat = labels[k].reshape(-1)
        for c in classes:
            if per_image[k, c] == 0:
                continue
            idx = np.flatnonzero(flat == c)
            if keep[c] < 1.0:
                idx = idx[rng.random(idx.size) < keep[c]]
            parts[c].append(idx.astype(np.int64) + k * h * w)
    return {c: np.concatenate(parts[c]) if parts[c] else np.zeros(0, np.int64) for c in classes}


def rare_crop_origin(pos: Dict[int, np.ndarray], shape: Tuple[int, int, int], crop: Tuple[int, int],
                     rng: np.random.Generator) -> Tuple[int, int, int]:
    """(image, y0, x0) of a crop around a rare pixel: a class drawn uniformly among those of `pos`
    with pixels, then one of its pixels; the pixel lies within +-1/4 of the crop size of the crop's
    centre and, after clamping the crop inside the image, always inside the crop."""
    _, h, w = shape
    cw, ch = crop
    classes = [c for c in sorted(pos) if pos[c].size]
    c = classes[int(rng.integers(len(classes)))]
    flat = int(pos[c][int(rng.integers(pos[c].size))])
    k, rem = divmod(flat, h * w)
    y, x = divmod(rem, w)
    # Offset of the pixel in the crop: uniform in [size/4, 3 size/4] (the crop's central half).
    uy = ch // 4 + int(rng.integers(ch - 2 * (ch // 4)))
    ux = cw // 4 + int(rng.integers(cw - 2 * (cw // 4)))
    y0 = min(max(y - uy, 0), h - ch)
    x0 = min(max(x - ux, 0), w - cw)
    return k, y0, x0


def sample_batch(images: np.ndarray, labels: np.ndarray, batch: int, crop: Tuple[int, int],
                 rng: np.random.Generator, rare: Dict[int, np.ndarray] | None = None,
                 rare_p: float = 0.0) -> Tuple[torch.Tensor, torch.Tensor]:
    """`batch` random crops (horizontally flipped with probability 1/2) as N x 3 x H x W floats in
    [0, 1] and N x H x W class ids. With `rare` (rare_positions()) and rare_p > 0, each crop is
    centred on a rare pixel with probability rare_p (rare_crop_origin()); with rare_p = 0 the
    random stream, and so the crops, are those of a run without class-aware crops."""
    n, h, w = labels.shape
    cw, ch = crop
    use_rare = rare_p > 0 and rare is not None and any(v.size for v in rare.values())
    xs, ys = [], []
    for _ in range(batch):
        if use_rare and rng.random() < rare_p:
            k, y0, x0 = rare_crop_origin(rare, labels.shape, crop, rng)
        else:
            k = int(rng.integers(n))
            y0, x0 = int(rng.integers(h - ch + 1)), int(rng.integers(w - cw + 1))
        im = images[k, y0:y0 + ch, x0:x0 + cw]
        lab = labels[k, y0:y0 + ch, x0:x0 + cw]
        if rng.random() < 0.5:
            im, lab = im[:, ::-1], lab[:, ::-1]
        xs.append(np.ascontiguousarray(im))
        ys.append(np.ascontiguousarray(lab))
    x = torch.from_numpy(np.stack(xs)).permute(0, 3, 1, 2).float().div_(255.0)
    return x, torch.from_numpy(np.stack(ys)).long()


def confusion(model: FastSCNN, images: np.ndarray, labels: np.ndarray, classes: int, desc: str) -> np.ndarray:
    model.eval()
    device = next(model.parameters()).device
    cm = np.zeros((classes, classes), np.int64)
    with torch.no_grad():
        # Traced and frozen for the evaluation: several times faster on the CPU than eager mode.
        first = torch.from_numpy(images[0:1]).permute(0, 3, 1, 2).float().div_(255.0).to(device)
        net = torch.jit.freeze(torch.jit.trace(model, first))
        for k in tqdm(range(len(images)), desc=desc, leave=False):
            x = torch.from_numpy(images[k:k + 1]).permute(0, 3, 1, 2).float().div_(255.0).to(device)
            pred = net(x).argmax(1)[0].cpu().numpy()
            cm += np.bincount(labels[k].reshape(-1).astype(np.int64) * classes + pred.reshape(-1),
                              minlength=classes * classes).reshape(classes, classes)
    return cm


def metrics(cm: np.ndarray) -> Dict[str, object]:
    """Per-class IoU (None for classes absent from both truth and prediction), mIoU, pixel accuracy."""
    tp = np.diag(cm).astype(np.float64)
    truth, pred = cm.sum(1), cm.sum(0)
    per_class: Dict[str, object] = {}
    for c in SEMANTIC_CLASSES:
        denom = truth[c.id] + pred[c.id] - tp[c.id]
        per_class[c.name] = None if truth[c.id] == 0 else round(float(tp[c.id] / denom), 4)
    present = [v for v in per_class.values() if v is not None]
    present_objects = [v for k, v in per_class.items() if v is not None and k != "unknown"]
    return {"iou": per_class, "pixels": {c.name: int(truth[c.id]) for c in SEMANTIC_CLASSES},
            "miou": round(float(np.mean(present)), 4), "miou_without_unknown": round(float(np.mean(present_objects)), 4),
            "pixel_accuracy": round(float(tp.sum() / max(1, cm.sum())), 4)}


def markdown(m: Dict[str, object], images: int) -> str:
    lines = ["| class | IoU | pixels |", "|---|---|---|"]
    for c in SEMANTIC_CLASSES:
        v = m["iou"][c.name]
        lines.append(f"| {c.id} {c.name}{' (sky)' if c.id == 0 else ''} | {'—' if v is None else f'{v:.3f}'} | "
                     f"{m['pixels'][c.name]:,} |")
    lines.append(f"| **mean IoU** (classes present) | **{m['miou']:.3f}** | {images} images |")
    lines.append(f"| mean IoU without unknown/sky | {m['miou_without_unknown']:.3f} | |")
    lines.append(f"| pixel accuracy | {m['pixel_accuracy']:.3f} | |")
    return "\n".join(lines) + "\n"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--train", required=True, action="append",
                   help="folder of training image pairs; may be given more than once, for images of several sizes "
                        "(each folder's images one size; each batch is drawn from one folder, chosen with a "
                        "probability proportional to its image count, with the crop cut to that folder's size)")
    p.add_argument("--eval", required=True, help="folder of held-out image pairs (validation seeds: reported after "
                   "every phase, the basis for choosing between phases)")
    p.add_argument("--test", default=None, help="folder of image pairs of further held-out seeds, evaluated once on "
                   "the exported weights (test_* keys of metrics.json, a second table in metrics.md); never used to "
                   "choose anything")
    p.add_argument("--iterations", type=int, default=3000, help="iterations at most")
    p.add_argument("--time-budget", type=float, default=0.0,
                   help="minutes of training at most (0: none); the learning-rate decay then follows the larger of "
                        "the iteration and the time fraction, so a run on a shared machine still ends on schedule "
                        "(not bit-reproducible; leave it 0 for a deterministic run)")
    p.add_argument("--batch", type=int, default=8)
    p.add_argument("--crop", default="256x192", help="training crop WxH [px] (default 256x192)")
    p.add_argument("--lr", type=float, default=3e-3)
    p.add_argument("--weight-decay", type=float, default=1e-5)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--device", choices=DEVICES, default="cpu",
                   help="cpu (default: deterministic per seed), cuda, auto (cuda when available); the crops and "
                        "their augmentation are drawn on the CPU either way")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--eval-every", type=int, default=0, help="evaluate on a subset every N iterations (0: end only)")
    p.add_argument("--init", default=None, help="start from these weights (a file written by --export) instead of "
                   "a fresh network: a second training phase")
    p.add_argument("--rare-crops", type=float, default=0.0,
                   help="fraction of the crops centred on a pixel of a rare class (0 to 1; default 0: uniform "
                        "random crops, as the shipped run; 0.5 for a fine-tuning phase on the rare classes)")
    p.add_argument("--rare-share", type=float, default=0.015,
                   help="a class is rare when its share of the training pixels is below this (default 0.015: on "
                        "the simulator's images stone, rock, fallen_trunk, canopy (0.1 %% or less) and bush (0.9 %%), "
                        "not trunk (2.6 %%))")
    p.add_argument("--rare-positions", type=int, default=200000,
                   help="pixel positions kept per rare class for --rare-crops (a uniform subsample; default 200000, "
                        "1.6 MB per class)")
    p.add_argument("--class-weight-power", type=float, default=0.5,
                   help="cross-entropy class weights 1/frequency^P, normalised to mean 1 over the classes present "
                        "(default 0.5: 1/sqrt(frequency); 0: unweighted, every pixel counts the same)")
    p.add_argument("--out-dir", default="training/runs/fastscnn")
    p.add_argument("--export", default=None, help="write the trained weights here")
    p.add_argument("--dtype", choices=("F32", "F16"), default="F16")
    return p


def parse_crop(a: argparse.Namespace) -> Tuple[int, int]:
    """Checks the options that argparse cannot; returns the crop (W, H)."""
    crop = tuple(int(v) for v in a.crop.lower().split("x"))
    if len(crop) != 2 or min(crop) < 32:
        raise SystemExit("--crop needs WxH, both >= 32")
    if not 0.0 <= a.rare_crops <= 1.0:
        raise SystemExit("--rare-crops needs a fraction in [0, 1]")
    if not 0.0 <= a.class_weight_power <= 1.0:
        raise SystemExit("--class-weight-power needs a power in [0, 1]")
    if a.rare_positions < 1:
        raise SystemExit("--rare-positions needs at least 1")
    return crop  # type: ignore[return-value]


def rare_crop_table(a: argparse.Namespace, tr_y: np.ndarray,
                    freq: np.ndarray) -> Tuple[Dict[int, np.ndarray] | None, List[int]]:
    """The rare classes and their pixel positions for --rare-crops (None, [] when it is off)."""
    if a.rare_crops <= 0:
        return None, []
    rare_ids = rare_classes(freq, a.rare_share)
    if not rare_ids:
        raise SystemExit(f"--rare-crops: no class of the training set has a pixel share below --rare-share {a.rare_share}")
    # Its own generator, so the crops' stream depends on the seed alone, not on the subsample.
    rare = rare_positions(tr_y, rare_ids, a.rare_positions, np.random.default_rng([a.seed, 1]))
    print(f"rare-class crops: {a.rare_crops:.2f} of the crops on "
          + ", ".join(f"{SEMANTIC_CLASSES[c].name} ({rare[c].size} positions)" for c in rare_ids), file=sys.stderr)
    return rare, rare_ids


def initial_model(a: argparse.Namespace, device: torch.device) -> FastSCNN:
    """The network to train: --init's weights or a fresh one, on `device`."""
    if a.init:
        from trav_costmap.fastscnn import load
        model = load(a.init)
        print(f"starting from {a.init}", file=sys.stderr)
    else:
        model = FastSCNN(FastScnnConfig())
    model.to(device)
    return model


def train(model: FastSCNN, a: argparse.Namespace, data: Dict[str, object],
          device: torch.device) -> Tuple[List[float], int, float]:
    """Adam with a polynomial learning-rate decay over the iterations (or the time budget); returns
    the loss of every iteration, the iterations done and the training time [s]."""
    rng = np.random.default_rng(a.seed)
    gen = torch.Generator().manual_seed(a.seed)
    opt = torch.optim.Adam(model.parameters(), lr=a.lr, weight_decay=a.weight_decay)
    budget_s = 60.0 * a.time_budget

    def progress(it: int) -> float:
        frac = it / a.iterations
        if budget_s > 0:
            frac = max(frac, (time.time() - t_train) / budget_s)
        return min(1.0, frac)
    loss_fn = torch.nn.CrossEntropyLoss(weight=torch.tensor(data["weight"], dtype=torch.float32, device=device))
    log: List[float] = []
    bar = tqdm(range(a.iterations), desc="train")
    t_train = time.time()
    done = 0
    for it in bar:
        if progress(it) >= 1.0:
            break
        for group in opt.param_groups:
            group["lr"] = a.lr * (1.0 - progress(it)) ** 0.9
        model.train()
        x, y = data["train_set"].batch(a.batch, rng, a.rare_crops)
        x = augment(x, gen)
        loss = loss_fn(model(x.to(device)), y.to(device))
        opt.zero_grad()
        loss.backward()
        opt.step()
        done = it + 1
        log.append(float(loss))
        if hasattr(bar, "set_postfix"):
            bar.set_postfix(loss=f"{np.mean(log[-50:]):.3f}")
        if a.eval_every and (it + 1) % a.eval_every == 0:
            evaluate_subset(model, data, it, log)
    return log, done, time.time() - t_train


def evaluate_subset(model: FastSCNN, data: Dict[str, object], it: int, log: List[float]) -> None:
    """--eval-every: mIoU on about 12 evaluation images, printed."""
    ev_x, ev_y = data["ev_x"], data["ev_y"]
    sub = slice(0, len(ev_x), max(1, len(ev_x) // 12))
    m = metrics(confusion(model, ev_x[sub], ev_y[sub], len(SEMANTIC_CLASSES), "eval subset"))
    print(f"\niteration {it + 1}: loss {np.mean(log[-50:]):.4f}, eval-subset mIoU {m['miou']:.3f}", file=sys.stderr)


def shipped_model(model: FastSCNN, a: argparse.Namespace) -> FastSCNN:
    """Exports the model (--export) and returns what is shipped: the exported (possibly F16-rounded)
    weights, or the model itself without --export."""
    model.eval()
    if a.export:
        export(model, a.export, a.dtype)
    if a.export and a.dtype == "F16":
        from trav_costmap.fastscnn import load
        model = load(a.export)
    return model


def evaluate_test(model: FastSCNN, folder: str) -> Tuple[Dict[str, object], str]:
    """The test_* entries of metrics.json and the test table of metrics.md for the --test folder."""
    te_x, te_y, te_stems = load_folder(folder)
    test_cm = confusion(model, te_x, te_y, len(SEMANTIC_CLASSES), "test")
    tm = metrics(test_cm)
    test = {"test_images": len(te_x), "test_drives": sorted({s.rsplit('_', 1)[0] for s in te_stems}),
            **{f"test_{k}": v for k, v in tm.items()}, "test_confusion": test_cm.tolist()}
    return test, "\nTest seeds (" + folder + "):\n\n" + markdown(tm, len(te_x))


def main(argv: List[str] | None = None) -> int:
    a = build_parser().parse_args(argv)
    device = pick_device(a.device)
    torch.set_num_threads(a.threads)
    torch.manual_seed(a.seed)
    crop = parse_crop(a)
    out = Path(a.out_dir)
    out.mkdir(parents=True, exist_ok=True)

    t_start = time.time()
    data = load_training_data(a, crop)
    model = initial_model(a, device)
    log, done, train_s = train(model, a, data, device)
    model = shipped_model(model, a)
    ev_x, ev_y = data["ev_x"], data["ev_y"]
    cm = confusion(model, ev_x, ev_y, len(SEMANTIC_CLASSES), "eval")
    m = metrics(cm)
    test: Dict[str, object] = {}
    test_md = ""
    n_train = len(data["train_set"])
    train_sizes = data["train_set"].sizes()
    if a.test:
        del data["train_set"]  # the training images are no longer needed; the test set takes their place
        test, test_md = evaluate_test(model, a.test)
    result = {"train_images": n_train, "train_image_sizes": [list(s) for s in train_sizes], "eval_images": len(ev_x),
              "image_size": [int(ev_x.shape[2]), int(ev_x.shape[1])],
              "iterations": done, "time_budget_min": a.time_budget, "init": a.init, "rare_crops": a.rare_crops,
              "rare_classes": [SEMANTIC_CLASSES[c].name for c in data["rare_ids"]], "rare_share": a.rare_share,
              "class_weight_power": a.class_weight_power, "class_weights": [round(float(v), 4) for v in data["weight"]],
              "batch": a.batch, "crop": list(crop), "lr": a.lr, "seed": a.seed,
              "threads": a.threads, "device": device.type, "train_seconds": round(train_s, 1), "total_seconds": round(time.time() - t_start, 1),
              "final_loss": round(float(np.mean(log[-50:])), 4), "dtype": a.dtype, **m,
              "confusion": cm.tolist(), "train_drives": sorted({s.rsplit('_', 1)[0] for s in data["tr_stems"]}),
              "eval_drives": sorted({s.rsplit('_', 1)[0] for s in data["ev_stems"]}), **test}
    write_results(out, result, markdown(m, len(ev_x)) + test_md, log)
    return 0


class TrainingSet:
    """The training images of one or more folders (one image size each), and the batches drawn
    from them: each batch comes from one folder, chosen with a probability proportional to its image
    count, as crops of --crop cut to that folder's size (--crop 640x480 is the whole image of a
    640 x 480 folder and of a 320 x 240 one). With one folder the random stream, and so the batches,
    are those of sample_batch() alone."""

    def __init__(self, folders: List[Tuple[np.ndarray, np.ndarray]], crop: Tuple[int, int]):
        if not folders:
            raise ValueError("no training folder")
        self.images = [x for x, _ in folders]
        self.labels = [y for _, y in folders]
        self.crops = [(min(crop[0], x.shape[2]), min(crop[1], x.shape[1])) for x in self.images]
        counts = np.array([len(x) for x in self.images], np.float64)
        self.share = counts / counts.sum()
        self.rare: List[Dict[int, np.ndarray] | None] = [None] * len(folders)

    def __len__(self) -> int:
        return sum(len(x) for x in self.images)

    def sizes(self) -> List[Tuple[int, int]]:
        """(W, H) of each folder's images."""
        return [(int(x.shape[2]), int(x.shape[1])) for x in self.images]

    def frequencies(self, classes: int) -> np.ndarray:
        """Pixel share of each class over all folders."""
        freq = sum(np.bincount(y.reshape(-1), minlength=classes).astype(np.float64) for y in self.labels)
        return freq / freq.sum()

    def batch(self, batch: int, rng: np.random.Generator, rare_p: float = 0.0) -> Tuple[torch.Tensor, torch.Tensor]:
        k = int(rng.choice(len(self.images), p=self.share)) if len(self.images) > 1 else 0
        return sample_batch(self.images[k], self.labels[k], batch, self.crops[k], rng, self.rare[k], rare_p)


def load_training_data(a: argparse.Namespace, crop: Tuple[int, int]) -> Dict[str, object]:
    """The training set, the evaluation images, class frequencies and weights, and the rare-crop tables."""
    folders, tr_stems = [], []
    for folder in a.train:
        x, y, stems = load_folder(folder)
        if x.shape[1] < 32 or x.shape[2] < 32:
            raise SystemExit(f"{folder}: {x.shape[2]}x{x.shape[1]} images are smaller than the network's 32 px")
        folders.append((x, y))
        tr_stems += stems
    train_set = TrainingSet(folders, crop)
    # The crop is cut to a smaller folder's images; larger than the largest it is a mistake.
    sizes = train_set.sizes()
    widest, tallest = max(w for w, _ in sizes), max(h for _, h in sizes)
    if crop[0] > widest or crop[1] > tallest:
        raise SystemExit(f"--crop {a.crop} is larger than the largest training images ({widest}x{tallest})")
    ev_x, ev_y, ev_stems = load_folder(a.eval)
    classes = len(SEMANTIC_CLASSES)
    freq = train_set.frequencies(classes)
    weight = class_weights(freq, a.class_weight_power)
    print(f"train: {len(train_set)} images (" + ", ".join(f"{len(x)} at {w}x{h}" for x, (w, h) in
                                                           zip(train_set.images, sizes))
          + f"), eval: {len(ev_x)} images; class frequencies "
          + ", ".join(f"{c.name} {freq[c.id]:.3f}" for c in SEMANTIC_CLASSES), file=sys.stderr)
    rare_ids: List[int] = []
    for k, y in enumerate(train_set.labels):
        train_set.rare[k], rare_ids = rare_crop_table(a, y, freq)
    return {"train_set": train_set, "tr_stems": tr_stems, "ev_x": ev_x, "ev_y": ev_y, "ev_stems": ev_stems,
            "weight": weight, "rare_ids": rare_ids}


def write_results(out: Path, result: Dict[str, object], md: str, log: List[float]) -> None:
    """metrics.json, metrics.md and loss.json in `out`; the table and the headline numbers on stdout."""
    (out / "metrics.json").write_text(json.dumps(result, indent=1))
    (out / "metrics.md").write_text(md)
    (out / "loss.json").write_text(json.dumps(log))
    print(md)
    keys = ("miou", "miou_without_unknown", "pixel_accuracy", "train_seconds",
            *(("test_miou", "test_pixel_accuracy") if "test_miou" in result else ()))
    print(json.dumps({k: result[k] for k in keys}))


if __name__ == "__main__":
    sys.exit(main())

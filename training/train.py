#!/usr/bin/env python3
"""Trains CostNet on data set files from trav_dataset and exports the best model.

  train.py --train data/train.safetensors --val data/val.safetensors --test data/test.safetensors \
           --variant ours --epochs 50 --out-dir training/runs/ours --export weights/costnet.safetensors

Variants (the paper's ablations and baseline): ours, no_omega (velocity features of v only),
no_lstm (the head reads the last step), hdif (HDIF's band-power labels, no LSTM).
MSE loss, Adam (lr 3e-4, weight decay 1e-7), ExponentialLR 0.99 per epoch; half of the training
windows mirrored left-right (--mirror); sequences drawn with
class balance by label bin, in runs of --window consecutive sequences of a drive, which share all
but one of their patches: the CNN runs once per distinct patch of a batch (about batch/window·(window
+ T − 1) patches instead of batch·T); the model with the lowest validation loss is kept.
Deterministic per seed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Dict, List

import torch
from torch import nn

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.export import export  # noqa: E402
from trav_costmap.model import CostNet  # noqa: E402

try:
    from tqdm import tqdm
except ImportError:  # progress display is optional
    def tqdm(it, **_kw):  # type: ignore
        return it

VARIANTS = ("ours", "no_omega", "no_lstm", "hdif")


def variant_config(variant: str, overrides: Dict[str, object]) -> CostNetConfig:
    cfg = CostNetConfig.from_dict({**CostNetConfig().to_dict(), **overrides})
    if variant == "no_omega":
        cfg.use_omega = False
    if variant in ("no_lstm", "hdif"):
        cfg.use_lstm = False
    cfg.validate()
    return cfg


def batch_forward(model: CostNet, d: dataset.TrajectoryData, seq: torch.Tensor,
                  mirror: torch.Tensor | None = None) -> torch.Tensor:
    """Traversability of each sequence's last sample; the CNN runs once per distinct patch.

    mirror (bool per sequence, optional): that sequence is seen mirrored left-right: every patch
    flipped across the robot's heading (the patch rows are the robot's y axis) and ω negated. The
    channels (colour, slope, flatness, height difference, valid) are the same in the mirror world,
    and so is the ride: the label stays.
    """
    if mirror is None:
        mirror = torch.zeros(seq.shape[0], dtype=torch.bool)
    key = seq * 2 + mirror.long()[:, None]
    unique, inverse = torch.unique(key, return_inverse=True)
    patches = d.patches[unique // 2]
    flip = (unique % 2).bool()
    patches[flip] = patches[flip].flip(-2)
    velocity = d.velocity[seq[:, -1]].clone()
    velocity[mirror, 1] = -velocity[mirror, 1]
    return model.sequence_head(model.patch_features(patches)[inverse], velocity)


def evaluate(model: CostNet, d: dataset.TrajectoryData, variant: str, batch: int) -> float:
    """MSE over every sequence (no balancing)."""
    model.eval()
    target = d.target(variant)
    total, n = 0.0, 0
    with torch.no_grad():
        for i in range(0, len(d), batch):
            seq = d.sequences[i:i + batch]
            out = batch_forward(model, d, seq)
            total += float(((out - target[seq[:, -1]]) ** 2).sum())
            n += seq.shape[0]
    return total / max(1, n)


def constant_mse(train: dataset.TrajectoryData, test: dataset.TrajectoryData, variant: str) -> float:
    """Test MSE of always predicting the training set's mean label (the bar a model must clear)."""
    mean = float(train.target(variant)[train.sequences[:, -1]].mean())
    return float(((test.target(variant)[test.sequences[:, -1]] - mean) ** 2).mean())


def per_scene(model: CostNet, train: dataset.TrajectoryData, test: dataset.TrajectoryData, variant: str,
              scenes: tuple = ("forest", "hill")) -> Dict[str, Dict[str, float]]:
    """Test MSE of the model and of the training mean, per scene (drives are named after their scene)."""
    out: Dict[str, Dict[str, float]] = {}
    mean = float(train.target(variant)[train.sequences[:, -1]].mean())
    target = test.target(variant)
    traj_of_seq = test.trajectory[test.sequences[:, -1]]
    model.eval()
    for scene in scenes:
        ids = [i for i, n in enumerate(test.names) if scene in n]
        mask = torch.isin(traj_of_seq, torch.tensor(ids, dtype=torch.long)) if ids else torch.zeros(len(test), dtype=torch.bool)
        if not bool(mask.any()):
            continue
        seq = test.sequences[mask]
        with torch.no_grad():
            pred = torch.cat([batch_forward(model, test, seq[i:i + 256]) for i in range(0, seq.shape[0], 256)])
        t = target[seq[:, -1]]
        out[scene] = {"sequences": int(seq.shape[0]), "test_loss": float(((pred - t) ** 2).mean()),
                      "test_loss_constant": float(((t - mean) ** 2).mean())}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--train", nargs="+", required=True, help="training data set file(s)")
    ap.add_argument("--val", nargs="+", required=True, help="validation data set file(s)")
    ap.add_argument("--test", nargs="+", required=True, help="test data set file(s)")
    ap.add_argument("--variant", choices=VARIANTS, default="ours")
    ap.add_argument("--epochs", type=int, default=50)
    ap.add_argument("--batch", type=int, default=64, help="sequences per batch")
    ap.add_argument("--window", type=int, default=8, help="consecutive sequences drawn together (shared patches)")
    ap.add_argument("--lr", type=float, default=3e-4)
    ap.add_argument("--weight-decay", type=float, default=1e-7)
    ap.add_argument("--gamma", type=float, default=0.99, help="ExponentialLR factor per epoch")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--balance-bins", type=int, default=0,
                    help="draw sequences so that each of N label bins is equally likely (0: uniform; the data "
                         "set tool already balances low:high cost per scene)")
    ap.add_argument("--mirror", type=float, default=0.5,
                    help="share of the training windows seen mirrored left-right (patches flipped across the "
                         "heading, omega negated): data augmentation (default 0.5; 0: off)")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=JSON", help="config overrides, e.g. trunk_width=32")
    ap.add_argument("--out-dir", type=Path, required=True, help="log.csv, metrics.json, best.pt")
    ap.add_argument("--export", type=Path, help="write the best model as a safetensors weights file")
    ap.add_argument("--dtype", choices=("F32", "F16"), default="F16", help="storage of the exported weights")
    args = ap.parse_args()
    if not 0.0 <= args.mirror <= 1.0:
        raise SystemExit(f"train.py: --mirror must be in [0, 1], got {args.mirror}")

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    overrides = {k: json.loads(v) for k, _, v in (s.partition("=") for s in args.set)}
    cfg = variant_config(args.variant, overrides)
    train, val, test = dataset.load(args.train), dataset.load(args.val), dataset.load(args.test)
    shared = set(train.names) & (set(val.names) | set(test.names))
    if shared:
        raise SystemExit(f"train.py: drives in two splits: {sorted(shared)[:5]}")
    if cfg.patch_size != train.patches.shape[-1]:
        raise SystemExit(f"train.py: patch_size {cfg.patch_size} but the data has {train.patches.shape[-1]}-cell patches")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    model = CostNet(cfg)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    sched = torch.optim.lr_scheduler.ExponentialLR(opt, gamma=args.gamma)
    loss_fn = nn.MSELoss()
    target = train.target(args.variant)
    last = target[train.sequences[:, -1]]
    weights = dataset.balance_weights(last, args.balance_bins) if args.balance_bins > 0 else torch.full_like(last, 1.0 / len(last))
    gen = torch.Generator().manual_seed(args.seed)
    print(f"train.py: {args.variant}: {len(train)} / {len(val)} / {len(test)} sequences (train / val / test), "
          f"{sum(p.numel() for p in model.parameters())} parameters, {args.epochs} epochs of batch {args.batch}")

    best, best_epoch, log = math.inf, -1, []
    t0 = time.time()
    window = max(1, min(args.window, args.batch))
    for epoch in range(args.epochs):
        model.train()
        anchors = torch.multinomial(weights, max(1, len(train) // window), replacement=True, generator=gen)
        order = torch.clamp(anchors[:, None] + torch.arange(window)[None, :], max=len(train) - 1).reshape(-1)
        # One mirror decision per window, so its sequences still share their patches.
        mirrored = (torch.rand(len(anchors), generator=gen) < args.mirror).repeat_interleave(window)
        running = 0.0
        steps = range(0, len(order), args.batch)
        for i in tqdm(steps, desc=f"epoch {epoch + 1}/{args.epochs}", leave=False, file=sys.stderr):
            seq = train.sequences[order[i:i + args.batch]]
            if seq.shape[0] < 2:
                continue  # batch norm needs more than one sample
            out = batch_forward(model, train, seq, mirrored[i:i + args.batch] if args.mirror > 0 else None)
            loss = loss_fn(out, target[seq[:, -1]])
            opt.zero_grad()
            loss.backward()
            opt.step()
            running += float(loss) * seq.shape[0]
        sched.step()
        val_loss = evaluate(model, val, args.variant, 256)
        row = {"epoch": epoch + 1, "train_loss": running / len(order), "val_loss": val_loss,
               "lr": sched.get_last_lr()[0], "seconds": time.time() - t0}
        log.append(row)
        print(f"epoch {epoch + 1:3d}  train {row['train_loss']:.5f}  val {val_loss:.5f}  "
              f"({row['seconds']:.0f} s){'  *' if val_loss < best else ''}", flush=True)
        if val_loss < best:
            best, best_epoch = val_loss, epoch + 1
            torch.save(model.state_dict(), args.out_dir / "best.pt")
    model.load_state_dict(torch.load(args.out_dir / "best.pt"))
    test_loss = evaluate(model, test, args.variant, 256)
    metrics = {"variant": args.variant, "best_epoch": best_epoch, "val_loss": best, "test_loss": test_loss,
               "test_loss_constant": constant_mse(train, test, args.variant),
               "per_scene": per_scene(model, train, test, args.variant), "train_sequences": len(train),
               "val_sequences": len(val), "test_sequences": len(test), "epochs": args.epochs, "batch": args.batch,
               "seconds": time.time() - t0, "seed": args.seed, "balance_bins": args.balance_bins, "mirror": args.mirror, "config": cfg.to_dict()}
    (args.out_dir / "metrics.json").write_text(json.dumps(metrics, indent=2))
    with open(args.out_dir / "log.csv", "w") as f:
        f.write(",".join(log[0].keys()) + "\n")
        for r in log:
            f.write(",".join(str(v) for v in r.values()) + "\n")
    if args.export:
        args.export.parent.mkdir(parents=True, exist_ok=True)
        # The training split's IMU calibration travels with the weights: the evaluation's stability
        # metric labels its IMU samples the same way.
        extra = {k: train.meta[0][k] for k in ("calibration_mu", "calibration_sigma") if k in train.meta[0]}
        export(model.eval(), str(args.export), args.dtype, extra)
    print(f"train.py: best val {best:.5f} (epoch {best_epoch}), test {test_loss:.5f} "
          f"(constant {metrics['test_loss_constant']:.5f}) in {metrics['seconds']:.0f} s"
          + (f"; exported {args.export}" if args.export else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())

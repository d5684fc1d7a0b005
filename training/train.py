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

Devices and processes (launch_docs/real_robot.md, "Training"): --device cpu (the default, so a run
is reproducible bit for bit), cuda, or auto (cuda when available). Under torchrun (RANK and
WORLD_SIZE set) every process trains a data-parallel replica (DistributedDataParallel; gloo on the
CPU, nccl on CUDA): all draw the same seeded order, each takes its contiguous share of every batch
(--batch is the global batch, so the gradient is that of the whole batch), and only rank 0 writes
files and prints. Batch norm normalises with each process's share of the batch (the statistics of
rank 0 are kept), which differs from one process with the whole batch; choose --batch so that each
share is a multiple of --window.

  torchrun --standalone --nproc_per_node 2 training/train.py --device cpu ... (as above)
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import torch
import torch.distributed as dist
from torch import nn
from torch.nn.parallel import DistributedDataParallel

sys.path.insert(0, str(Path(__file__).resolve().parent))
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.device import DEVICES, pick_device  # noqa: E402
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


@dataclass
class Processes:
    """Where this process stands among the data-parallel ones (one process: rank 0 of 1)."""

    rank: int = 0
    world: int = 1
    device: torch.device = torch.device("cpu")

    @property
    def distributed(self) -> bool:
        return self.world > 1

    @property
    def writes(self) -> bool:
        """Only rank 0 writes files, logs and progress."""
        return self.rank == 0


LOOPBACK = ("127.0.0.1", "localhost", "::1")


def start_processes(device_name: str) -> Processes:
    """One process, or (WORLD_SIZE > 1 in the environment, as torchrun sets it) joins the process
    group: gloo on the CPU, nccl on CUDA; the rendezvous is torchrun's (MASTER_ADDR, MASTER_PORT)."""
    env = os.environ
    world = int(env.get("WORLD_SIZE", "1"))
    if world <= 1:
        return Processes(device=pick_device(device_name))
    rank, local_rank = int(env["RANK"]), int(env.get("LOCAL_RANK", env["RANK"]))
    device = pick_device(device_name, local_rank)
    if not dist.is_available():
        raise SystemExit("train.py: WORLD_SIZE > 1, but this PyTorch has no torch.distributed")
    if device.type != "cuda" and env.get("MASTER_ADDR", "") in LOOPBACK and "GLOO_SOCKET_IFNAME" not in env:
        # All processes on this machine: gloo would otherwise look the host's name up to choose its
        # network interface, which waits for DNS timeouts where the name is not in /etc/hosts.
        env["GLOO_SOCKET_IFNAME"] = "lo"
    dist.init_process_group("nccl" if device.type == "cuda" else "gloo", rank=rank, world_size=world)
    return Processes(rank, world, device)


class SharedPatchForward(nn.Module):
    """CostNet over a batch's distinct patches: the CNN once per patch, its features gathered into
    the sequences (inverse), then the head. A module of its own, because DistributedDataParallel
    synchronises the gradients of what runs through the forward() of the module it wraps."""

    def __init__(self, net: CostNet) -> None:
        super().__init__()
        self.net = net

    def forward(self, patches: torch.Tensor, inverse: torch.Tensor, velocity: torch.Tensor) -> torch.Tensor:
        return self.net.sequence_head(self.net.patch_features(patches)[inverse], velocity)


def batch_forward(model: nn.Module, d: dataset.TrajectoryData, seq: torch.Tensor,
                  mirror: torch.Tensor | None = None) -> torch.Tensor:
    """Traversability of each sequence's last sample; the CNN runs once per distinct patch.

    model: a CostNet, or a SharedPatchForward (possibly inside DistributedDataParallel).
    mirror (bool per sequence, optional): that sequence is seen mirrored left-right: every patch
    flipped across the robot's heading (the patch rows are the robot's y axis) and ω negated. The
    channels (colour, slope, flatness, height difference, valid) are the same in the mirror world,
    and so is the ride: the label stays.
    """
    if mirror is None:
        mirror = torch.zeros(seq.shape[0], dtype=torch.bool, device=seq.device)
    mirror = mirror.to(seq.device)
    key = seq * 2 + mirror.long()[:, None]
    unique, inverse = torch.unique(key, return_inverse=True)
    patches = d.patches[unique // 2]
    flip = (unique % 2).bool()
    patches[flip] = patches[flip].flip(-2)
    velocity = d.velocity[seq[:, -1]].clone()
    velocity[mirror, 1] = -velocity[mirror, 1]
    net = SharedPatchForward(model) if isinstance(model, CostNet) else model
    return net(patches, inverse, velocity)


def epoch_order(weights: torch.Tensor, n: int, window: int, mirror: float,
                gen: torch.Generator) -> Tuple[torch.Tensor, torch.Tensor]:
    """One epoch's sequence order (windows of consecutive sequences from weighted anchors) and each
    sequence's mirror flag (one per window, so its sequences still share their patches). Every
    process draws the same from the same seed."""
    anchors = torch.multinomial(weights, max(1, n // window), replacement=True, generator=gen)
    order = torch.clamp(anchors[:, None] + torch.arange(window)[None, :], max=n - 1).reshape(-1)
    mirrored = (torch.rand(len(anchors), generator=gen) < mirror).repeat_interleave(window)
    return order, mirrored


def train_epoch(net: nn.Module, opt: torch.optim.Optimizer, d: dataset.TrajectoryData, target: torch.Tensor,
                order: torch.Tensor, mirrored: Optional[torch.Tensor], batch: int, procs: Processes,
                desc: str = "") -> float:
    """One pass over `order` in global batches of `batch` sequences; each process takes its
    contiguous share of every batch. The loss is this share's squared error over the global batch
    size (times the process count, which DistributedDataParallel's gradient averaging divides out),
    so every step's gradient is that of the global batch's mean squared error. Returns the mean
    training loss over all processes. (Not torch's DistributedSampler: it deals out every
    world-th index, which would split the windows whose consecutive sequences share patches.)"""
    net.train()
    total = torch.zeros((), dtype=torch.float64, device=procs.device)
    steps = range(0, len(order), batch)
    for i in tqdm(steps, desc=desc, leave=False, file=sys.stderr, disable=not procs.writes):
        part = order[i:i + batch]
        if part.shape[0] < 2 * procs.world:
            continue  # batch norm needs more than one sample in every process
        mine = torch.tensor_split(torch.arange(part.shape[0]), procs.world)[procs.rank]
        seq = d.sequences[part[mine].to(d.sequences.device)]
        flags = mirrored[i:i + batch][mine] if mirrored is not None else None
        sse = ((batch_forward(net, d, seq, flags) - target[seq[:, -1]]) ** 2).sum()
        loss = sse * procs.world / part.shape[0]
        opt.zero_grad()
        loss.backward()
        opt.step()
        total += sse.detach().to(total)
    if procs.distributed:
        dist.all_reduce(total)
    return float(total) / max(1, len(order))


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
        mask = (torch.isin(traj_of_seq, torch.tensor(ids, dtype=torch.long, device=traj_of_seq.device)) if ids
                else torch.zeros(len(test), dtype=torch.bool, device=traj_of_seq.device))
        if not bool(mask.any()):
            continue
        seq = test.sequences[mask]
        with torch.no_grad():
            pred = torch.cat([batch_forward(model, test, seq[i:i + 256]) for i in range(0, seq.shape[0], 256)])
        t = target[seq[:, -1]]
        out[scene] = {"sequences": int(seq.shape[0]), "test_loss": float(((pred - t) ** 2).mean()),
                      "test_loss_constant": float(((t - mean) ** 2).mean())}
    return out


def per_semantics(model: CostNet, test: dataset.TrajectoryData, variant: str) -> Dict[str, Dict[str, float]]:
    """Test MSE per semantics of the sequences' drives (truth / segmenter, trav_dataset --semantics),
    only when the test set has more than one kind (a mixed data set: the same drives both ways)."""
    kinds = test.sample_semantics()[test.sequences[:, -1]]
    present = sorted(set(int(k) for k in torch.unique(kinds)))
    if len(present) < 2:
        return {}
    target = test.target(variant)
    model.eval()
    out: Dict[str, Dict[str, float]] = {}
    for k in present:
        seq = test.sequences[kinds == k]
        with torch.no_grad():
            pred = torch.cat([batch_forward(model, test, seq[i:i + 256]) for i in range(0, seq.shape[0], 256)])
        out[dataset.SEMANTICS[k]] = {"sequences": int(seq.shape[0]),
                                     "test_loss": float(((pred - target[seq[:, -1]]) ** 2).mean())}
    return out


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--train", nargs="+", required=True, help="training data set file(s)")
    ap.add_argument("--val", nargs="+", required=True, help="validation data set file(s)")
    ap.add_argument("--test", nargs="+", required=True, help="test data set file(s)")
    ap.add_argument("--variant", choices=VARIANTS, default="ours")
    ap.add_argument("--epochs", type=int, default=50)
    ap.add_argument("--batch", type=int, default=64,
                    help="sequences per optimiser step, over all processes under torchrun (each takes its share)")
    ap.add_argument("--window", type=int, default=8, help="consecutive sequences drawn together (shared patches)")
    ap.add_argument("--lr", type=float, default=3e-4)
    ap.add_argument("--weight-decay", type=float, default=1e-7)
    ap.add_argument("--gamma", type=float, default=0.99, help="ExponentialLR factor per epoch")
    ap.add_argument("--threads", type=int, default=2, help="CPU threads per process")
    ap.add_argument("--device", choices=DEVICES, default="cpu",
                    help="cpu (default: reproducible bit for bit), cuda (under torchrun: each process its own "
                         "GPU, LOCAL_RANK), auto (cuda when available)")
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
    args = ap.parse_args(argv)
    if not 0.0 <= args.mirror <= 1.0:
        raise SystemExit(f"train.py: --mirror must be in [0, 1], got {args.mirror}")
    if args.epochs < 1 or args.batch < 1 or args.window < 1:
        raise SystemExit("train.py: --epochs, --batch and --window must be at least 1")
    return args


def load_splits(args: argparse.Namespace, cfg: CostNetConfig, device: torch.device):
    """The three splits on `device`; SystemExit when a drive is in two splits or the patch size differs."""
    try:
        train, val, test = dataset.load(args.train), dataset.load(args.val), dataset.load(args.test)
    except (OSError, ValueError) as e:
        raise SystemExit(f"train.py: {e}")
    shared = set(train.names) & (set(val.names) | set(test.names))
    if shared:
        raise SystemExit(f"train.py: drives in two splits: {sorted(shared)[:5]}")
    if cfg.patch_size != train.patches.shape[-1]:
        raise SystemExit(f"train.py: patch_size {cfg.patch_size} but the data has {train.patches.shape[-1]}-cell patches")
    return train.to(device), val.to(device), test.to(device)


def sampling_weights(train: dataset.TrajectoryData, variant: str, bins: int) -> torch.Tensor:
    """Per-sequence draw weights (on the CPU, where the seeded generator draws): label bins or uniform."""
    last = train.target(variant)[train.sequences[:, -1]].cpu()
    return dataset.balance_weights(last, bins) if bins > 0 else torch.full_like(last, 1.0 / len(last))


def wrap_for_training(model: CostNet, procs: Processes) -> nn.Module:
    """The module the training steps run: DistributedDataParallel over all processes, or the plain one."""
    net = SharedPatchForward(model)
    if not procs.distributed:
        return net
    ids = [procs.device.index] if procs.device.type == "cuda" else None
    return DistributedDataParallel(net, device_ids=ids)


def train_loop(args: argparse.Namespace, model: CostNet, train, val, procs: Processes):
    """The epochs; rank 0 keeps the model with the lowest validation loss in best.pt. Returns
    (best val loss, its epoch, the log rows, seconds)."""
    net = wrap_for_training(model, procs)
    opt = torch.optim.Adam(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    sched = torch.optim.lr_scheduler.ExponentialLR(opt, gamma=args.gamma)
    target = train.target(args.variant)
    weights = sampling_weights(train, args.variant, args.balance_bins)
    gen = torch.Generator().manual_seed(args.seed)
    best, best_epoch, log = math.inf, -1, []
    t0 = time.time()
    window = max(1, min(args.window, args.batch))
    for epoch in range(args.epochs):
        order, mirrored = epoch_order(weights, len(train), window, args.mirror, gen)
        train_loss = train_epoch(net, opt, train, target, order, mirrored if args.mirror > 0 else None,
                                 args.batch, procs, f"epoch {epoch + 1}/{args.epochs}")
        sched.step()
        if not procs.writes:
            continue
        val_loss = evaluate(model, val, args.variant, 256)
        row = {"epoch": epoch + 1, "train_loss": train_loss, "val_loss": val_loss,
               "lr": sched.get_last_lr()[0], "seconds": time.time() - t0}
        log.append(row)
        print(f"epoch {epoch + 1:3d}  train {row['train_loss']:.5f}  val {val_loss:.5f}  "
              f"({row['seconds']:.0f} s){'  *' if val_loss < best else ''}", flush=True)
        if val_loss < best:
            best, best_epoch = val_loss, epoch + 1
            torch.save(model.state_dict(), args.out_dir / "best.pt")
    return best, best_epoch, log, time.time() - t0


def write_results(args: argparse.Namespace, cfg: CostNetConfig, model: CostNet, splits, result, procs: Processes) -> None:
    """Rank 0: the best model's test metrics, metrics.json, log.csv and the exported weights."""
    train, val, test = splits
    best, best_epoch, log, seconds = result
    model.load_state_dict(torch.load(args.out_dir / "best.pt", map_location=procs.device))
    test_loss = evaluate(model, test, args.variant, 256)
    metrics = {"variant": args.variant, "best_epoch": best_epoch, "val_loss": best, "test_loss": test_loss,
               "test_loss_constant": constant_mse(train, test, args.variant),
               "per_scene": per_scene(model, train, test, args.variant),
               "per_semantics": per_semantics(model, test, args.variant), "train_sequences": len(train),
               "val_sequences": len(val), "test_sequences": len(test), "epochs": args.epochs, "batch": args.batch,
               "seconds": seconds, "seed": args.seed, "balance_bins": args.balance_bins, "mirror": args.mirror,
               "device": procs.device.type, "processes": procs.world, "config": cfg.to_dict()}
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
        export(model.cpu().eval(), str(args.export), args.dtype, extra)
    print(f"train.py: best val {best:.5f} (epoch {best_epoch}), test {test_loss:.5f} "
          f"(constant {metrics['test_loss_constant']:.5f}) in {seconds:.0f} s"
          + (f"; exported {args.export}" if args.export else ""))


def config_from_args(args: argparse.Namespace) -> CostNetConfig:
    """The variant's config with the --set overrides; SystemExit naming a bad one."""
    try:
        overrides = {k: json.loads(v) for k, _, v in (s.partition("=") for s in args.set)}
        return variant_config(args.variant, overrides)
    except (ValueError, TypeError, KeyError) as e:
        raise SystemExit(f"train.py: --set {' '.join(args.set)}: {e}")


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_args(argv)
    procs = start_processes(args.device)
    torch.manual_seed(args.seed)  # the same on every process: the same initial weights and draws
    torch.set_num_threads(args.threads)
    cfg = config_from_args(args)
    if args.batch < 2 * procs.world:
        raise SystemExit(f"train.py: --batch {args.batch} leaves fewer than 2 sequences to each of {procs.world} processes")
    splits = load_splits(args, cfg, procs.device)
    model = CostNet(cfg).to(procs.device)
    if procs.writes:
        args.out_dir.mkdir(parents=True, exist_ok=True)
        print(f"train.py: {args.variant}: {len(splits[0])} / {len(splits[1])} / {len(splits[2])} sequences "
              f"(train / val / test), {sum(p.numel() for p in model.parameters())} parameters, {args.epochs} epochs "
              f"of batch {args.batch} on {procs.world} {procs.device.type} process(es)")
    result = train_loop(args, model, splits[0], splits[1], procs)
    if procs.writes:
        write_results(args, cfg, model, splits, result, procs)
    if procs.distributed:
        dist.destroy_process_group()
    return 0


if __name__ == "__main__":
    sys.exit(main())

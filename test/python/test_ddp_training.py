"""Data-parallel training (training/train.py under torchrun) against one process.

Two CPU processes (gloo on 127.0.0.1) train CostNet for a few steps with train.py's own functions
(start_processes, wrap_for_training, epoch_order, train_epoch); one process then runs the same
global batches by hand. What is compared: the parameters after every step of both. Under
DistributedDataParallel each process normalises its batch norm with its own share of the batch, so
the one-process reference runs each global batch as the same two shares (forward and backward per
share, gradients summed over the shares, one optimiser step): equal parameters then mean that the
processes drew the same batches, took their shares, started from the same weights and averaged
their gradients into the global batch's. (One process with the whole batch in one forward would
differ by the batch norm statistics alone; train.py's help says so.) Batch norm running statistics
(buffers) are not compared: DistributedDataParallel keeps rank 0's.

A second test runs train.py's main() in two processes: it trains, metrics.json names two
processes, and only one process prints the epochs. A third checks that with every process on this
machine gloo is pinned to the loopback interface (it would otherwise look the host's name up, which
waits for DNS timeouts where that name is not in /etc/hosts).

Run: /usr/bin/python3 -m pytest test/python/test_ddp_training.py (ctest: python_training_ddp).
"""
from __future__ import annotations

import json
import os
import socket
import sys
import time
from pathlib import Path

import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: the DDP test needs it")
dist = pytest.importorskip("torch.distributed", reason="this PyTorch has no torch.distributed")
if not dist.is_available() or not dist.is_gloo_available():
    pytest.skip("this PyTorch has no gloo backend", allow_module_level=True)
import torch.multiprocessing as mp  # noqa: E402

TRAINING = Path(__file__).resolve().parents[2] / "training"
sys.path.insert(0, str(TRAINING))
import train  # noqa: E402
from trav_costmap import data as dataset  # noqa: E402
from trav_costmap.config import CostNetConfig  # noqa: E402
from trav_costmap.model import CostNet  # noqa: E402

WORLD, BATCH, WINDOW, EPOCHS, SEED = 2, 16, 4, 2, 5
CONFIG = {"trunk_width": 4, "lstm_hidden": 8}


def tiny_data(n: int = 48, t: int = 5) -> dataset.TrajectoryData:
    """Random patches and labels of one drive; sequences of t consecutive samples."""
    g = torch.Generator().manual_seed(11)
    patches = torch.rand(n, 7, 10, 10, generator=g)
    velocity = torch.rand(n, 2, generator=g) - torch.tensor([0.0, 0.5])
    label = torch.rand(n, generator=g)
    sequences = torch.stack([torch.arange(i - t + 1, i + 1) for i in range(t - 1, n)])
    return dataset.TrajectoryData(patches, velocity, label, 1 - label, torch.zeros(n, dtype=torch.long),
                                  sequences, ["tiny:d0"], [{}])


def fresh_model() -> CostNet:
    torch.manual_seed(SEED)  # what train.py's main does on every process
    return CostNet(CostNetConfig.from_dict({**CostNetConfig().to_dict(), **CONFIG}))


def optimiser(model: CostNet) -> torch.optim.Optimizer:
    # SGD: its step is linear in the gradient, so float rounding in the all-reduce stays at rounding
    # size (Adam divides by the gradient's own scale and would magnify it where gradients are ~0).
    return torch.optim.SGD(model.parameters(), lr=0.05, momentum=0.9)


def epochs(n: int):
    """The seeded draws of every epoch, as train_loop makes them."""
    weights = torch.full((n,), 1.0 / n)
    gen = torch.Generator().manual_seed(SEED)
    return [train.epoch_order(weights, n, WINDOW, 0.5, gen) for _ in range(EPOCHS)]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def spawn(worker, args, seconds: float = 120.0) -> None:
    """mp.spawn of WORLD processes that fails after `seconds` instead of waiting for ctest's timeout
    (a rendezvous that never completes would otherwise hang without saying where)."""
    ctx = mp.start_processes(worker, args=args, nprocs=WORLD, join=False, start_method="spawn")
    deadline = time.monotonic() + seconds
    while not ctx.join(timeout=1.0):
        if time.monotonic() > deadline:
            for p in ctx.processes:
                p.kill()
            pytest.fail(f"the {WORLD} processes did not finish within {seconds:.0f} s "
                        "(process group rendezvous over 127.0.0.1 stuck?)")


def join(rank: int, port: int) -> None:
    os.environ.update({"MASTER_ADDR": "127.0.0.1", "MASTER_PORT": str(port), "RANK": str(rank),
                       "LOCAL_RANK": str(rank), "WORLD_SIZE": str(WORLD)})
    torch.set_num_threads(1)


def ddp_worker(rank: int, port: int, out: str) -> None:
    join(rank, port)
    procs = train.start_processes("cpu")
    d = tiny_data()
    model = fresh_model()
    net = train.wrap_for_training(model, procs)
    opt = optimiser(model)
    losses = [train.train_epoch(net, opt, d, d.label, order, mirrored, BATCH, procs)
              for order, mirrored in epochs(len(d))]
    torch.save({"params": dict(model.named_parameters()), "losses": losses}, Path(out) / f"rank{rank}.pt")
    dist.destroy_process_group()


def one_process_reference():
    """The same global batches in one process, each as the processes' shares (see the file comment)."""
    d = tiny_data()
    model = fresh_model()
    opt = optimiser(model)
    losses = []
    for order, mirrored in epochs(len(d)):
        model.train()
        total = 0.0
        for i in range(0, len(order), BATCH):
            part, flags = order[i:i + BATCH], mirrored[i:i + BATCH]
            opt.zero_grad()
            for share in torch.tensor_split(torch.arange(len(part)), WORLD):
                seq = d.sequences[part[share]]
                sse = ((train.batch_forward(model, d, seq, flags[share]) - d.label[seq[:, -1]]) ** 2).sum()
                (sse / len(part)).backward()
                total += float(sse)
            opt.step()
        losses.append(total / len(order))
    return dict(model.named_parameters()), losses


def max_difference(a, b) -> float:
    assert a.keys() == b.keys()
    return max(float((a[k] - b[k]).abs().max()) for k in a)


def test_two_processes_end_with_the_weights_of_one(tmp_path: Path) -> None:
    spawn(ddp_worker, (free_port(), str(tmp_path)))
    ranks = [torch.load(tmp_path / f"rank{r}.pt") for r in range(WORLD)]
    params, losses = one_process_reference()
    start = dict(fresh_model().named_parameters())
    moved = max_difference(params, start)
    diff = max_difference(ranks[0]["params"], params)
    print(f"test_ddp_training: max |w_ddp - w_one| = {diff:.3g}, weights moved by up to {moved:.3g}")
    assert moved > 1e-3  # the steps really changed the weights
    assert diff < 1e-5  # gradients all-reduced, not accumulated: 0 here; the steps move weights by > 1e-3
    assert max_difference(ranks[0]["params"], ranks[1]["params"]) == 0.0  # the replicas stay identical
    assert ranks[0]["losses"] == pytest.approx(losses, rel=1e-5)


def main_worker(rank: int, port: int, argv) -> None:
    join(rank, port)
    assert train.main(argv) == 0


@pytest.mark.parametrize("master, preset, expected", [
    ("127.0.0.1", None, "lo"), ("localhost", None, "lo"),  # one machine: gloo looks nothing up
    ("10.1.2.3", None, None),                              # several machines: gloo's own choice
    ("127.0.0.1", "eth1", "eth1"),                         # the user's setting wins
])
def test_gloo_on_one_machine_uses_the_loopback_interface(monkeypatch, master, preset, expected) -> None:
    seen = {}
    monkeypatch.setattr(dist, "init_process_group",
                        lambda backend, **kw: seen.update(backend=backend, ifname=os.environ.get("GLOO_SOCKET_IFNAME")))
    for k, v in {"MASTER_ADDR": master, "MASTER_PORT": "29500", "RANK": "0", "WORLD_SIZE": "2"}.items():
        monkeypatch.setenv(k, v)
    monkeypatch.setenv("GLOO_SOCKET_IFNAME", preset or "")  # recorded, so whatever the code sets is undone
    if preset is None:
        monkeypatch.delenv("GLOO_SOCKET_IFNAME")
    procs = train.start_processes("cpu")
    assert (procs.rank, procs.world) == (0, 2)
    assert seen == {"backend": "gloo", "ifname": expected}


def test_main_trains_in_two_processes_and_rank_zero_reports(tmp_path: Path, capfd) -> None:
    d = tiny_data()
    from trav_costmap import safetensors_io
    for split in ("train", "val", "test"):
        tensors = {"patches": d.patches.half().numpy(), "velocity": d.velocity.numpy(), "label": d.label.numpy(),
                   "hdif_cost": d.hdif_cost.numpy(), "trajectory": d.trajectory.int().numpy(),
                   "sequences": d.sequences.int().numpy()}
        meta = {"format": dataset.FORMAT, "trajectories": json.dumps([f"{split}_drive"])}
        safetensors_io.save(str(tmp_path / f"{split}.safetensors"), tensors, meta)
    argv = [f"--{s}={tmp_path / s}.safetensors" for s in ("train", "val", "test")]
    argv += ["--epochs", "2", "--batch", "16", "--threads", "1", "--set", "trunk_width=4", "lstm_hidden=8",
             "--out-dir", str(tmp_path / "run")]
    spawn(main_worker, (free_port(), argv))
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["processes"] == WORLD and metrics["device"] == "cpu"
    assert len((tmp_path / "run" / "log.csv").read_text().splitlines()) == 1 + 2  # header, 2 epochs
    printed = capfd.readouterr().out
    assert printed.count("epoch   1  train") == 1, printed  # one process prints

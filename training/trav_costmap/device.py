"""The --device choice of the training programs: cpu, cuda or auto (cuda when available)."""
from __future__ import annotations

import torch

DEVICES = ("auto", "cpu", "cuda")


def pick_device(name: str, local_rank: int = 0) -> torch.device:
    """cpu, cuda (the GPU of this process's LOCAL_RANK under torchrun) or auto (cuda when PyTorch
    sees a GPU, else cpu). SystemExit naming the problem for cuda without a GPU."""
    if name == "auto":
        name = "cuda" if torch.cuda.is_available() else "cpu"
    if name == "cpu":
        return torch.device("cpu")
    if name != "cuda":
        raise SystemExit(f"--device must be one of {', '.join(DEVICES)}, got {name!r}")
    if not torch.cuda.is_available():
        raise SystemExit("--device cuda, but PyTorch sees no CUDA device (use --device cpu or auto)")
    if local_rank >= torch.cuda.device_count():
        raise SystemExit(f"--device cuda: process {local_rank} on this machine, but only "
                         f"{torch.cuda.device_count()} CUDA devices")
    torch.cuda.set_device(local_rank)
    return torch.device("cuda", local_rank)

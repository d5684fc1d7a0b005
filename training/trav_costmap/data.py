"""Reader of the data set files written by trav_dataset (format: include/trav_costmap/dataset/dataset_io.hpp).

No ROS needed: the file is safetensors, read with safetensors_io.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
import torch

from . import safetensors_io

FORMAT = "trav_costmap.dataset.v1"
# Where a drive's patches' classes come from (include/trav_costmap/dataset/semantics.hpp): index =
# the value of TrajectoryData.semantics.
SEMANTICS = ("truth", "segmenter")


@dataclass
class TrajectoryData:
    """One or more data set files concatenated; sequence indices point into the concatenated samples."""

    patches: torch.Tensor      # [N, 7, P, P] float32
    velocity: torch.Tensor     # [N, 2] float32: v [m/s], omega [rad/s]
    label: torch.Tensor        # [N] ours: mean alpha, 1 = smooth
    hdif_cost: torch.Tensor    # [N] HDIF cost in [0, 1] (traversability = 1 - cost)
    trajectory: torch.Tensor   # [N] int64, unique over the files
    sequences: torch.Tensor    # [M, T] int64
    names: List[str]           # per trajectory id: "<file>:<drive>"
    meta: List[Dict[str, str]]
    # [N] int64, per sample: index into SEMANTICS, the semantics of its drive (the file's
    # trajectory_semantics; files without it: 0, truth). None: every sample truth.
    semantics: Optional[torch.Tensor] = None

    def sample_semantics(self) -> torch.Tensor:
        """Per sample, the index into SEMANTICS of its patches' classes (0 = truth)."""
        if self.semantics is None:
            return torch.zeros(self.label.shape[0], dtype=torch.long, device=self.label.device)
        return self.semantics

    def __len__(self) -> int:
        return int(self.sequences.shape[0])

    def target(self, variant: str) -> torch.Tensor:
        """Per-sample training target of a variant: HDIF's traversability or our risk label."""
        return 1.0 - self.hdif_cost if variant == "hdif" else self.label

    def to(self, device: torch.device) -> "TrajectoryData":
        """The same data with every tensor on `device` (itself when they are there already)."""
        moved = {f: getattr(self, f).to(device) for f in ("patches", "velocity", "label", "hdif_cost",
                                                          "trajectory", "sequences")}
        if self.semantics is not None:
            moved["semantics"] = self.semantics.to(device)
        return dataclasses.replace(self, **moved)


def load(paths: Sequence[str]) -> TrajectoryData:
    """Loads and concatenates data set files. Raises ValueError naming a file of another format."""
    parts = []
    for p in paths:
        tensors, meta = safetensors_io.load(str(p))
        if meta.get("format") != FORMAT:
            raise ValueError(f"{p}: not a trav_costmap data set (format {meta.get('format')!r}, expected {FORMAT!r})")
        parts.append((Path(p).stem, tensors, meta))
    if not parts:
        raise ValueError("no data set files given")
    patches, velocity, label, hdif, traj, seqs, names, metas, sem = [], [], [], [], [], [], [], [], []
    offset, traj_offset = 0, 0
    for stem, t, meta in parts:
        n = t["label"].shape[0]
        drives = json.loads(meta["trajectories"])
        patches.append(torch.from_numpy(t["patches"].astype(np.float32)))
        velocity.append(torch.from_numpy(t["velocity"].astype(np.float32)))
        label.append(torch.from_numpy(t["label"].astype(np.float32)))
        hdif.append(torch.from_numpy(t["hdif_cost"].astype(np.float32)))
        traj.append(torch.from_numpy(t["trajectory"].astype(np.int64)) + traj_offset)
        seqs.append(torch.from_numpy(t["sequences"].astype(np.int64)) + offset)
        names += [f"{stem}:{d}" for d in drives]
        sem.append(torch.tensor(drive_semantics(meta, len(drives), stem), dtype=torch.long)[traj[-1] - traj_offset]
                   if drives else torch.zeros(n, dtype=torch.long))
        metas.append(meta)
        offset += n
        traj_offset += len(drives)
    return TrajectoryData(torch.cat(patches), torch.cat(velocity), torch.cat(label), torch.cat(hdif),
                          torch.cat(traj), torch.cat(seqs), names, metas, torch.cat(sem))


def drive_semantics(meta: Dict[str, str], drives: int, path: object = "") -> List[int]:
    """Per drive of one file, the index into SEMANTICS (metadata trajectory_semantics; a file
    without it: every drive truth). Raises ValueError for an unknown name or a wrong count."""
    if "trajectory_semantics" not in meta:
        return [0] * drives
    names = json.loads(meta["trajectory_semantics"])
    if len(names) != drives:
        raise ValueError(f"{path}: {len(names)} drive semantics for {drives} drives")
    unknown = sorted(set(names) - set(SEMANTICS))
    if unknown:
        raise ValueError(f"{path}: unknown drive semantics {unknown} (expected one of {list(SEMANTICS)})")
    return [SEMANTICS.index(s) for s in names]


def balance_weights(targets: torch.Tensor, bins: int = 10) -> torch.Tensor:
    """Sampling weights that make every label bin (of `bins` over [0, 1]) equally likely to be drawn
    (class balance by sampling); empty bins get no weight."""
    b = torch.clamp((targets * bins).long(), 0, bins - 1)
    counts = torch.bincount(b, minlength=bins).float()
    w = 1.0 / counts[b]
    return w / w.sum()

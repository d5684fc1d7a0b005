"""The semantic class table, mirrored from include/trav_costmap/core/semantic_classes.hpp.

The C++ header is the single source of truth; test/python/test_semantic_table.py (run by ctest)
fails when this mirror and the header disagree.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


@dataclass(frozen=True)
class SemanticClass:
    id: int
    name: str
    passability: str  # "not_applicable" | "passable" | "impassable"
    rgb: tuple[int, int, int]  # display colour, also the network's semantic colour channels


SEMANTIC_CLASSES: tuple[SemanticClass, ...] = (
    SemanticClass(0, "unknown", "not_applicable", (0, 0, 0)),
    SemanticClass(1, "ground", "passable", (139, 90, 43)),
    SemanticClass(2, "trail", "passable", (230, 200, 140)),
    SemanticClass(3, "low_grass", "passable", (130, 210, 60)),
    SemanticClass(4, "high_grass", "passable", (30, 120, 30)),
    SemanticClass(5, "stone", "passable", (175, 175, 175)),
    SemanticClass(6, "rock", "impassable", (90, 90, 110)),
    SemanticClass(7, "bush", "impassable", (160, 30, 160)),
    SemanticClass(8, "trunk", "impassable", (200, 30, 30)),
    SemanticClass(9, "fallen_trunk", "impassable", (250, 130, 20)),
    SemanticClass(10, "canopy", "not_applicable", (20, 220, 200)),
)

BY_NAME: dict[str, SemanticClass] = {c.name: c for c in SEMANTIC_CLASSES}
IMPASSABLE_IDS: frozenset[int] = frozenset(c.id for c in SEMANTIC_CLASSES if c.passability == "impassable")


def ground_truth_traversability(class_id: int) -> Optional[float]:
    """1 for passable classes, 0 for impassable ones, None where there is no surface (launch_docs/method.md §2)."""
    if not 0 <= class_id < len(SEMANTIC_CLASSES):
        return None
    p = SEMANTIC_CLASSES[class_id].passability
    return {"passable": 1.0, "impassable": 0.0}.get(p)

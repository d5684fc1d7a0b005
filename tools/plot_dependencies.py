#!/usr/bin/env python3
"""Draws the dependency diagram of trav_costmap's parts as a PNG, from the CMake files themselves.

The edges are read from the `target_link_libraries` calls in src/*/CMakeLists.txt and
tools/CMakeLists.txt (every trav_costmap_<part> target a target links, PUBLIC or PRIVATE), so the
picture cannot drift from the build. The ROS targets of src/ros are drawn as one part, `ros`, the
programs of tools/ as one, `tools`; `training` (PyTorch) links nothing and is joined by the files it
exchanges with the C++ side (dashed). Each part is labelled with the external libraries it links.

  /usr/bin/python3 tools/plot_dependencies.py                    # writes launch_docs/images/architecture.png
  /usr/bin/python3 tools/plot_dependencies.py --print            # the edges as text, no picture
  /usr/bin/python3 tools/plot_dependencies.py --check            # exit 1 if a part links upwards

--check enforces launch_docs/architecture.md's rule: a part links only parts in lower rows of the
picture (nn and core link no part; only tools links ros).
  /usr/bin/python3 tools/plot_dependencies.py --out /tmp/deps.png --root /path/to/checkout
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Dict, List, Set, Tuple

ROOT = Path(__file__).resolve().parents[1]
# External libraries named in the CMake files, by the name a reader knows them by.
EXTERNAL = {"Eigen3::Eigen": "Eigen", "PCL_LIBRARIES": "PCL", "OpenCV_LIBS": "OpenCV",
            "nlohmann_json::nlohmann_json": "nlohmann_json", "BulletDynamics": "Bullet",
            "urdfdom_LIBRARIES": "urdfdom", "yaml-cpp": "yaml-cpp", "catkin_LIBRARIES": "ROS 1",
            "costmap_2d_LIBRARIES": "costmap_2d", "cv_bridge_LIBRARIES": "cv_bridge",
            "OCTOMAP_LIBRARIES": "OctoMap"}
# Rows of the picture, bottom to top; a part's place in its row is its index.
ROWS = [["nn", "core"], ["seg", "costmap", "sim"], ["eval", "dataset"], ["ros"], ["tools", "training"]]
DATA_EDGES = [("training", "nn", "weights (.safetensors)"), ("dataset", "training", "data set (.safetensors)")]


def part_of(target: str) -> str:
    """trav_costmap_<part> → <part>; the libraries of src/ros (trav_costmap_ros, _sim_bag, _layer,
    _node, _segmentation, _traversability_nodelet, ...) → ros."""
    name = target[len("trav_costmap_"):] if target.startswith("trav_costmap_") else target
    if name in ("nn_testing", "core_testing"):  # test-only code of a part: drawn as part of it
        return name[: -len("_testing")]
    ros_libraries = ("sim_bag", "layer", "layer_impl", "node", "traversability_nodelet")
    return "ros" if name in ros_libraries or name.startswith(("ros", "segmentation")) else name


def link_calls(text: str) -> List[Tuple[str, List[str]]]:
    """(target, its link items) of every target_link_libraries call."""
    text = re.sub(r"#[^\n]*", "", text)
    calls = []
    for m in re.finditer(r"target_link_libraries\(\s*([\w:-]+)([^)]*)\)", text):
        calls.append((m.group(1), m.group(2).split()))
    return calls


def read_graph(root: Path) -> Tuple[Dict[str, Set[str]], Dict[str, Set[str]]]:
    """Part → parts it links, part → external libraries it links."""
    deps: Dict[str, Set[str]] = {}
    ext: Dict[str, Set[str]] = {}
    files = sorted((root / "src").glob("*/CMakeLists.txt")) + [root / "tools" / "CMakeLists.txt"]
    for f in files:
        if not f.exists():
            raise FileNotFoundError(f"plot_dependencies: {f} not found; is --root a trav_costmap checkout?")
        for target, items in link_calls(f.read_text()):
            folder = f.parent.name
            src = folder if folder in ("tools", "ros") else part_of(target)
            deps.setdefault(src, set())
            ext.setdefault(src, set())
            for item in items:
                key = item.strip("${}")
                if item.startswith("trav_costmap_"):
                    dst = part_of(item)
                    if dst != src:
                        deps[src].add(dst)
                elif key in EXTERNAL:
                    ext[src].add(EXTERNAL[key])
    deps.setdefault("training", set())
    ext.setdefault("training", {"PyTorch"})
    return deps, ext


def reduced(deps: Dict[str, Set[str]]) -> Dict[str, Set[str]]:
    """The edges that a longer path does not already imply (a → c is dropped when a → b → … → c exists)."""
    def reach(a: str, seen: Set[str]) -> Set[str]:
        for b in deps.get(a, ()):
            if b not in seen:
                seen.add(b)
                reach(b, seen)
        return seen
    return {a: {c for c in bs if not any(c in reach(b, set()) for b in bs if b != c)} for a, bs in deps.items()}


def violations(deps: Dict[str, Set[str]]) -> List[str]:
    """Links that do not point to a lower row of ROWS."""
    row = {part: y for y, parts in enumerate(ROWS) for part in parts}
    bad = []
    for a, bs in sorted(deps.items()):
        for b in sorted(bs):
            if a not in row or b not in row:
                bad.append(f"{a} -> {b}: a part without a row in ROWS")
            elif row[b] >= row[a]:
                bad.append(f"{a} -> {b}: links a part in its own or a higher row")
    return bad


def draw(deps: Dict[str, Set[str]], ext: Dict[str, Set[str]], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    pos = {}
    for y, row in enumerate(ROWS):
        for i, part in enumerate(row):
            pos[part] = ((i + 0.5) * 3.0 / len(row) * 1.6, y * 1.6)
    missing = set(deps) - set(pos)
    if missing:
        raise ValueError(f"plot_dependencies: parts {sorted(missing)} have no place in ROWS; add them")
    fig, ax = plt.subplots(figsize=(10, 7.5))
    w, h = 1.25, 0.62
    ros_free = "#dbe9f6"
    for part, (x, y) in pos.items():
        colour = "#f6e3c6" if part in ("ros",) else ("#e4e4e4" if part in ("tools", "training") else ros_free)
        ax.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.03", fc=colour, ec="#333"))
        ax.text(x, y + 0.1, part, ha="center", va="center", fontsize=13, weight="bold")
        ax.text(x, y - 0.15, ", ".join(sorted(ext.get(part, ()))), ha="center", va="center", fontsize=7.5,
                color="#444", wrap=True)
    def arrow(a: str, b: str, dashed: bool = False, label: str = "") -> None:
        (x0, y0), (x1, y1) = pos[a], pos[b]
        rad = 0.0 if abs(x0 - x1) < 1e-6 or abs(y0 - y1) > 1e-6 else 0.3
        ax.add_patch(FancyArrowPatch((x0, y0), (x1, y1), arrowstyle="-|>", mutation_scale=14,
                                     shrinkA=24, shrinkB=24, lw=1.3, color="#555" if not dashed else "#a33",
                                     linestyle="--" if dashed else "-", connectionstyle=f"arc3,rad={rad}"))
        if label:
            ax.text((x0 + x1) / 2 + 0.05, (y0 + y1) / 2, label, fontsize=8, color="#a33")
    for a, bs in reduced(deps).items():
        for b in sorted(bs):
            arrow(a, b)
    for a, b, label in DATA_EDGES:
        arrow(a, b, dashed=True, label=label)
    ax.set_xlim(-0.5, 5.3)
    ax.set_ylim(-0.7, (len(ROWS) - 1) * 1.6 + 0.7)
    ax.axis("off")
    ax.set_title("trav_costmap's parts. Solid: links, the arrow pointing to the dependency (links implied by\n"
                 "others omitted); dashed: files, in the direction they flow. Blue: ROS-free, orange: ROS,\n"
                 "grey: programs and Python. Small print: the external libraries each part links.", fontsize=10.5)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                     prog="plot_dependencies.py")
    parser.add_argument("--root", type=Path, default=ROOT, help="the checkout to read [this script's]")
    parser.add_argument("--out", type=Path, default=None,
                        help="PNG to write [ROOT/launch_docs/images/architecture.png]")
    parser.add_argument("--print", action="store_true", help="print the edges instead of drawing")
    parser.add_argument("--check", action="store_true", help="check that every link points downwards; no picture")
    args = parser.parse_args(argv)
    try:
        deps, ext = read_graph(args.root)
    except (OSError, ValueError) as e:
        print(e, file=sys.stderr)
        return 2
    if args.check:
        bad = violations(deps)
        print("\n".join(bad) if bad else f"{sum(map(len, deps.values()))} links, all downwards")
        return 1 if bad else 0
    if args.print:
        for part in sorted(deps):
            print(f"{part} -> {', '.join(sorted(deps[part])) or '-'}   [{', '.join(sorted(ext[part]))}]")
        return 0
    out = args.out or args.root / "launch_docs" / "images" / "architecture.png"
    try:
        draw(deps, ext, out)
    except (OSError, ValueError) as e:
        print(e, file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

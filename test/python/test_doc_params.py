#!/usr/bin/env python3
"""Every parameter the docs name exists in the code. For each table in launch_docs/*.md whose first
column is "parameter", each name in backticks in that column (`a`, `b` or `ns/key`; `<source>/key`
stands for a per-source key) must appear as a string literal in the code that reads parameters
(src/costmap/costmap_config.cpp, the one reader of the pipeline's keys; src/ros,
include/trav_costmap/ros and tools for the rest). Also every key of the example YAML files under
launch_docs/config/ that the project reads (traversability_node.yaml, costmap_common.yaml's
`traversability` block) must appear in the docs' tables, so a parameter cannot be added to a YAML
file without being documented.

usage: test_doc_params.py PROJECT_ROOT"""
from __future__ import annotations

import re
import sys
from pathlib import Path

try:
    import yaml
except ImportError:  # python3-yaml comes with ROS; without it the check cannot read the YAML files
    print("test_doc_params: SKIPPED (python3-yaml is not installed)")
    sys.exit(0)


def doc_parameters(docs: Path) -> dict[str, str]:
    """name → 'file:line' of every parameter named in a parameter table."""
    names: dict[str, str] = {}
    for md in sorted(docs.glob("*.md")):
        in_table = False
        for n, line in enumerate(md.read_text().splitlines(), 1):
            cells = [c.strip() for c in line.strip().strip("|").split("|")] if line.startswith("|") else []
            if not cells:
                in_table = False
                continue
            if cells[0] == "parameter":
                in_table = True
                continue
            if in_table and not set(cells[0]) <= set("-: "):
                for name in re.findall(r"`([^`]+)`", cells[0]):
                    names.setdefault(name, f"{md.name}:{n}")
    return names


def code_literals(root: Path) -> set[str]:
    text = ""
    for pattern in ("src/costmap/costmap_config.cpp", "src/ros/*.cpp", "include/trav_costmap/ros/*.hpp", "tools/*.cpp"):
        for f in sorted(root.glob(pattern)):
            text += f.read_text()
    return set(re.findall(r'"([A-Za-z0-9_/]+)"', text))


def yaml_keys(node, prefix: str = "") -> list[str]:
    keys = []
    if isinstance(node, dict):
        for k, v in node.items():
            name = f"{prefix}{k}"
            keys.append(name)
            if isinstance(v, dict):
                keys += yaml_keys(v, name + "/")
    return keys


def main() -> int:
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
    docs = root / "launch_docs"
    documented = doc_parameters(docs)
    literals = code_literals(root)
    problems = []
    for name, where in sorted(documented.items()):
        key = name.split("/", 1)[1] if name.startswith("<") else name
        if key not in literals:
            problems.append(f"{where}: parameter `{name}` is read nowhere in src/costmap/costmap_config.cpp, src/ros, include/trav_costmap/ros or tools")
    plain = {n.split("/", 1)[1] if n.startswith("<") else n for n in documented}
    node_yaml = yaml.safe_load((docs / "config" / "traversability_node.yaml").read_text())
    layer_yaml = yaml.safe_load((docs / "config" / "costmap_common.yaml").read_text())["traversability"]
    sources = set(str(layer_yaml.get("observation_sources", "")).split())
    for file, keys in (("traversability_node.yaml", yaml_keys(node_yaml)), ("costmap_common.yaml", yaml_keys(layer_yaml))):
        for key in keys:
            head, _, tail = key.partition("/")
            if head in sources:  # a source's own block: <source>/key
                key = tail
                if not key:
                    continue
            if key not in plain and not any(p.startswith(key + "/") for p in plain):
                problems.append(f"launch_docs/config/{file}: `{key}` is in no parameter table of launch_docs/")
    for p in problems:
        print(f"test_doc_params: {p}")
    print(f"test_doc_params: {len(documented)} documented parameters, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

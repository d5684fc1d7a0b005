#!/usr/bin/env python3
"""Fails when a file of the repository, other than CHANGELOG.md at its root, speaks of a numbered
work session: the word "session" or "sessions" followed by a number, with at most spaces, "-" or
"_" between (case-insensitive).

User-facing text states what is true now and why; what changed when belongs in CHANGELOG.md and
the git history. The files checked are those `git ls-files` lists when ROOT is a git checkout, else
every file under ROOT except hidden folders and build trees (folders holding CMakeCache.txt).
Binary files (a NUL byte in their first 8 KiB) are skipped.

usage: check_no_session_history.py [ROOT]     check ROOT (default: the repository of this script)
       check_no_session_history.py --self-test check the checker on a planted tree
Exit status: 0 when nothing is found, 1 when something is (each hit printed as path:line: text),
2 for a bad argument.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Iterable, List, Tuple

# The planted texts of the self-test are assembled from WORD so that this file passes its own check.
WORD = "sess" + "ion"
PATTERN = re.compile(r"\b" + WORD + r"s?[\s_-]*[0-9]", re.IGNORECASE)
ALLOWED = {"CHANGELOG.md"}  # paths relative to the root


def tracked_files(root: Path) -> List[str]:
    """Paths relative to root: git's list when root is a checkout, else a walk of the tree."""
    if (root / ".git").exists():
        try:
            out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], check=True,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE).stdout
            return [p for p in out.decode("utf-8", "replace").split("\0") if p]
        except (OSError, subprocess.CalledProcessError):
            pass  # no git program, or not a usable checkout: walk instead
    found = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(".") and not (Path(folder, d) / "CMakeCache.txt").exists()]
        found += [os.path.relpath(os.path.join(folder, f), root) for f in files]
    return found


def hits_in(path: Path) -> Iterable[Tuple[int, str]]:
    """(line number, line) of every mention in a text file; nothing for a binary or unreadable one."""
    try:
        data = path.read_bytes()
    except OSError:
        return []
    if b"\0" in data[:8192]:
        return []
    text = data.decode("utf-8", "replace")
    return [(n, line.strip()) for n, line in enumerate(text.splitlines(), 1) if PATTERN.search(line)]


def check(root: Path) -> List[str]:
    problems = []
    for rel in sorted(tracked_files(root)):
        if rel.replace(os.sep, "/") in ALLOWED:
            continue
        for n, line in hits_in(root / rel):
            problems.append(f"{rel}:{n}: {line[:160]}")
    return problems


def self_test() -> int:
    """The checker must find the planted mentions and nothing else."""
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        w, cap = WORD, WORD.capitalize()
        (root / "CHANGELOG.md").write_text(f"Made in {w} 3.\n")           # allowed
        (root / "docs").mkdir()
        (root / "docs" / "notes.md").write_text(f"fine\nAs {cap}-2's run showed\n")
        (root / "docs" / "plural.txt").write_text(f"{w}s 1–2 trained on it\n")
        (root / "docs" / "under.cpp").write_text(f"// {w}_4\n")
        (root / "docs" / "clean.md").write_text(f"a {w} of training; ROS {w}s\n")
        (root / "weights.bin").write_bytes(b"\0\0" + f"{w} 4".encode() + b"\0")  # binary: skipped
        (root / "build").mkdir()
        (root / "build" / "CMakeCache.txt").write_text(f"{w} 5\n")        # build tree: skipped
        got = check(root)
    want = [f"docs/notes.md:2: As {cap}-2's run showed", f"docs/plural.txt:1: {w}s 1–2 trained on it",
            f"docs/under.cpp:1: // {w}_4"]
    if got != want:
        print("self-test failed: expected\n  " + "\n  ".join(want) + "\ngot\n  " + "\n  ".join(got))
        return 1
    print("self-test passed")
    return 0


def main(argv: List[str]) -> int:
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__.strip())
        return 0
    if argv == ["--self-test"]:
        return self_test()
    if len(argv) > 1 or (argv and argv[0].startswith("-")):
        print(f"check_no_session_history: unexpected arguments {argv}; see --help", file=sys.stderr)
        return 2
    root = Path(argv[0]) if argv else Path(__file__).resolve().parents[2]
    if not root.is_dir():
        print(f"check_no_session_history: ROOT '{root}' is not a folder", file=sys.stderr)
        return 2
    problems = check(root)
    if problems:
        print(f"{len(problems)} mention(s) of a numbered session outside CHANGELOG.md (state the present; "
              "history goes in CHANGELOG.md):")
        print("\n".join(problems))
        return 1
    print(f"no mention of a numbered session outside CHANGELOG.md in {root}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

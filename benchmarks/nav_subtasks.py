"""Where robot-navigation runs fail: attempt success from the start against from a circle.

Reads the ``transitions.jsonl`` of every run under the given folders (``hilp train`` run folders,
or ``hilp sweep`` folders holding them) and prints, per run and per third of its real episodes,
the share of attempts that succeeded, split by where the robot stood: in no circle yet (the state
holds ``achieve_obj(start)``: the start, or wherever a failed first attempt left it) or in a circle.

    .venv/bin/python benchmarks/nav_subtasks.py runs/nav
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

START = "achieve_obj(start)"


def split(rows: list[dict], parts: int = 3) -> list[tuple[list, list]]:
    """Per ``parts`` equal spans of episodes: (attempts from the start, attempts from a circle)."""
    if not rows:
        return []
    last = max(r.get("episode", 0) for r in rows) + 1
    edges = [round(last * k / parts) for k in range(parts + 1)]
    out = []
    for lo, hi in zip(edges, edges[1:]):
        span = [r for r in rows if lo <= r.get("episode", 0) < hi]
        out.append(([r for r in span if START in r["state"]], [r for r in span if START not in r["state"]]))
    return out


def rate(rows: list[dict]) -> str:
    return f"{sum(r['success'] for r in rows) / len(rows):.2f} ({len(rows)})" if rows else "— (0)"


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dirs", nargs="+", type=Path, help="run folders or sweep folders")
    args = p.parse_args(argv)
    logs = sorted({f for d in args.dirs for f in ([d / "transitions.jsonl"] if (d / "transitions.jsonl").exists() else d.rglob("transitions.jsonl"))})
    if not logs:
        print("no transitions.jsonl under " + ", ".join(map(str, args.dirs)), file=sys.stderr)
        return 2
    print("| run | episodes | from the start: 1st / 2nd / 3rd third (attempts) | from a circle: 1st / 2nd / 3rd third |")
    print("|---|---:|---|---|")
    for log in logs:
        rows = [json.loads(line) for line in log.read_text().splitlines() if line.strip()]
        parts = split(rows)
        episodes = max((r.get("episode", 0) for r in rows), default=-1) + 1
        start = " / ".join(rate(s) for s, _ in parts)
        circle = " / ".join(rate(c) for _, c in parts)
        print(f"| {log.parent} | {episodes} | {start} | {circle} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

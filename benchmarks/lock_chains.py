"""Random room maps with three or four locks in a chain, and the agents from scratch on them.

Each map is a 4×4 lattice of rooms joined by a random spanning tree of corridors (plus a few extra
corridors that join rooms of the same stage, so there are loops but no way round a lock). On the
tree path from the start room to the target room, 3 or 4 corridors become locks, in the order met:
red, green, blue, yellow. The key of lock i lies in a random room of stage i — the rooms reachable
from the start once locks 1..i−1 are open but not lock i — so the locks must be opened in order,
and (one key at a time) the key of lock i is fetched after lock i−1 is passed. Door cells,
keys, start and target sit at random cells of their walls and rooms.

    .venv/bin/python benchmarks/lock_chains.py --maps 10 --seeds 0 1 2 --agents ilp hdqn sdrl --episodes 150 --out runs/chains --jobs 2
    .venv/bin/python benchmarks/lock_chains.py --maps 10 --write-only --out runs/chains   # the maps alone

prints, per map and agent, how many seeds reached 90 % success over the last 20 real episodes
within the episodes, and the env steps to it (mean over the seeds that did). A run stops once it
gets there (``hilp train --stop-at``). Runs already in ``--out`` (a ``done`` file beside their
metrics) are not run again.
"""

from __future__ import annotations

import argparse
import csv
import random
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROWS = COLS = 4
COLORS = "rgby"
THRESHOLD = 0.9


def generate(seed: int, locks: int) -> str:
    """The text of one map (the format of ``rules/room/maps/README.md``)."""
    rng = random.Random(seed)
    rooms = [(i, j) for i in range(ROWS) for j in range(COLS)]
    edges = {frozenset((a, b)) for a in rooms for b in rooms if abs(a[0] - b[0]) + abs(a[1] - b[1]) == 1}
    while True:
        tree, seen, frontier = set(), {rooms[0]}, [e for e in edges if rooms[0] in e]
        while len(seen) < len(rooms):  # random spanning tree (Prim's, random weights)
            e = frontier.pop(rng.randrange(len(frontier)))
            new = [r for r in e if r not in seen]
            if not new:
                continue
            tree.add(e)
            seen.add(new[0])
            frontier += [f for f in edges if new[0] in f and f not in tree]
        start, target = rng.sample(rooms, 2)
        path = _path(tree, start, target)
        if len(path) - 1 >= locks + 2:
            break
    steps = list(zip(path, path[1:]))
    chosen = sorted(rng.sample(range(1, len(steps)), locks))  # never the first step: the start room keeps a way out
    lock_edges = [frozenset(steps[k]) for k in chosen]
    stage = _stages(tree, start, lock_edges)
    extra = [e for e in edges - tree if len({stage[r] for r in e}) == 1]
    corridors = tree | set(rng.sample(extra, min(len(extra), 3)))
    grid = [["#"] * (4 * COLS + 1) for _ in range(4 * ROWS + 1)]
    for i, j in rooms:
        for r in range(4 * i + 1, 4 * i + 4):
            for c in range(4 * j + 1, 4 * j + 4):
                grid[r][c] = "."
    for e in corridors:
        (i, j), (k, m) = sorted(e)
        off = rng.randrange(3) + 1
        cell = (4 * i + off, 4 * j + 4) if k == i else (4 * i + 4, 4 * j + off)
        grid[cell[0]][cell[1]] = COLORS[lock_edges.index(e)].upper() if e in lock_edges else "."
    used: set = set()

    def put(room, ch):
        i, j = room
        cells = [(r, c) for r in range(4 * i + 1, 4 * i + 4) for c in range(4 * j + 1, 4 * j + 4) if (r, c) not in used]
        r, c = rng.choice(cells)
        used.add((r, c))
        grid[r][c] = ch

    put(start, "S")
    put(target, "T")
    for n in range(locks):
        put(rng.choice([r for r in rooms if stage[r] == n]), COLORS[n])
    number = lambda room: room[0] * COLS + room[1] + 1
    head = [f"; lock chain {seed}: {locks} locks in order {', '.join(COLORS[:locks])} between rooms "
            + ", ".join(f"{number(min(e))}-{number(max(e))}" for e in lock_edges)
            + f"; start room {number(start)}, target room {number(target)} (benchmarks/lock_chains.py)"]
    return "\n".join(head + ["".join(row) for row in grid]) + "\n"


def _path(tree: set, a, b) -> list:
    prev, queue = {a: None}, [a]
    while queue:
        x = queue.pop(0)
        for e in tree:
            if x in e:
                (y,) = e - {x}
                if y not in prev:
                    prev[y] = x
                    queue.append(y)
    out = [b]
    while out[-1] != a:
        out.append(prev[out[-1]])
    return out[::-1]


def _stages(tree: set, start, lock_edges: list) -> dict:
    """Each room's stage: how many locks lie on its tree path from the start."""
    stage = {}
    for room in {r for e in tree for r in e}:
        p = _path(tree, start, room)
        stage[room] = sum(frozenset(s) in lock_edges for s in zip(p, p[1:]))
    return stage


def steps_to(metrics: Path) -> tuple:
    rows = [r for r in csv.DictReader(metrics.open()) if r["model_episode"] == "0"]
    for r in rows:
        if int(r["real_episode"]) >= 20 and float(r["success_rate_20"]) >= THRESHOLD:
            return int(r["env_steps"]), int(r["real_episode"])
    return None, len(rows)


def run(job: tuple) -> None:
    agent, map_path, seed, episodes, out, stop_at = job
    if (out / "done").exists():
        return
    cmd = [sys.executable, "-m", "hilp", "train", "--env", "room", "--world", str(map_path), "--agent", agent,
           "--episodes", str(episodes), "--seed", str(seed), "--out", str(out), "--no-progress", "--stop-at", str(stop_at)]
    if out.exists():
        cmd.append("--resume")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    (out / "done").touch()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--maps", type=int, default=10, help="how many maps (map n has 3 locks when n is even, 4 when odd)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--agents", nargs="+", default=["ilp", "hdqn", "sdrl"])
    ap.add_argument("--episodes", type=int, default=150)
    ap.add_argument("--out", default="runs/chains")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--stop-at", type=float, default=THRESHOLD, help="hilp train --stop-at: end a run once it has reached the criterion (0: play every episode)")
    ap.add_argument("--write-only", action="store_true", help="write the maps and stop")
    args = ap.parse_args(argv)
    out = Path(args.out)
    (out / "maps").mkdir(parents=True, exist_ok=True)
    maps = []
    for n in range(args.maps):
        path = out / "maps" / f"chain{n}.txt"
        path.write_text(generate(n, 3 + n % 2))
        maps.append(path)
    if args.write_only:
        print(f"wrote {len(maps)} maps to {out / 'maps'}")
        return 0
    jobs = [(a, m, s, args.episodes, out / a / m.stem / f"seed{s}", args.stop_at) for m in maps for a in args.agents for s in args.seeds]
    with ThreadPoolExecutor(args.jobs) as pool:
        list(pool.map(run, jobs))
    print("| map | locks | " + " | ".join(f"{a}: seeds at 90 % · mean steps" for a in args.agents) + " |")
    print("|---|---|" + "---|" * len(args.agents))
    for n, m in enumerate(maps):
        cells = []
        for a in args.agents:
            got = [steps_to(out / a / m.stem / f"seed{s}" / "metrics.csv")[0] for s in args.seeds]
            hit = [g for g in got if g is not None]
            cells.append(f"{len(hit)}/{len(got)} · " + (f"{sum(hit) / len(hit):,.0f}" if hit else "—"))
        print(f"| {m.stem} | {3 + n % 2} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

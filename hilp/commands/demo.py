"""``hilp demo``: the main job on built-in defaults (what `make demo` runs)."""

from __future__ import annotations

import shlex
from pathlib import Path

NAME = "demo"
HELP = "run the main job on built-in defaults"
DESCRIPTION = """\
The main job on built-in defaults: checks the shipped reference rules of every domain against the
shipped example logs and simulates a transition; records a room log on the train map, checks the
reference rules against it, learns rules from it with `hilp induce`, prints them and checks them,
plans with the learned rules, and trains the paper's agent (`hilp train --agent ilp`) on the train
map, printing the rules it learned from its own experience. Outputs go to --out (default demo_out/).
"""


def add_arguments(p) -> None:
    p.add_argument("--out", default="demo_out", help="folder for the demo's files (default demo_out/)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--train-episodes", type=int, default=60, metavar="N", help="real episodes of `hilp train` (default 60; 0 skips training)")


def _run(argv: list[str]) -> None:
    from hilp.cli import main

    print("$ hilp " + shlex.join(argv))
    rc = main(argv)
    if rc != 0:
        raise SystemExit(rc)
    print()


def run(args) -> int:
    from hilp.logic.resources import domains, shipped

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for domain in domains():
        _run(["check", str(shipped(domain, "reference.lp")), str(shipped(domain, "example.jsonl"))])
    _run([
        "simulate", str(shipped("room", "reference.lp")),
        "--state", "reach_room(1). visited(1). connect(1,2). connect(2,1). has_key_color(green).",
        "--subgoal", "reach_room(2)",
        "--observed", "connect(1,2). connect(2,1). room_has_key_color(2,red).",
    ])
    log = out / "room_train.jsonl"
    learned = out / "room_learned.lp"
    signature = str(shipped("room", "signature.lp"))
    _run(["record", "--env", "room", "--world", "train", "--episodes", "30", "--seed", str(args.seed), "-o", str(log)])
    _run(["check", str(shipped("room", "reference.lp")), str(log)])
    _run(["induce", str(log), "--signature", signature, "-o", str(learned), "--seed", str(args.seed)])
    print(f"$ cat {learned}")
    print(learned.read_text())
    _run(["check", str(learned), str(log), "--signature", signature])
    _run([
        "plan", str(learned), "--signature", signature, "--goal", "reach_room(3)",
        "--state", "reach_room(1). connect(1,2). connect(2,1). lock(1,3,red). lock(3,1,red). room_has_key_color(2,red).",
    ])
    if args.train_episodes > 0:
        run_dir = out / "train_ilp"
        _run(["train", "--env", "room", "--world", "train", "--agent", "ilp", "--episodes", str(args.train_episodes),
              "--seed", str(args.seed), "--out", str(run_dir), "--no-progress"])
        print(f"$ cat {run_dir / 'rules.lp'}")
        print((run_dir / "rules.lp").read_text())
        print(f"learning curve: {run_dir / 'curve.png'}; per-episode metrics: {run_dir / 'metrics.csv'}")
    return 0

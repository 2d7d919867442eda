"""``hilp eval``: greedy evaluation of a trained run on any world of its domain."""

from __future__ import annotations

NAME = "eval"
HELP = "evaluate a trained run greedily (rules, options, high level) on any world of its domain: success rate and steps"
DESCRIPTION = """\
Rebuilds the agent of a hilp train run (its settings from RUN/config.json, or a sweep's
RUN/cell.json; its state from the last checkpoint) and plays N episodes greedily on each --world:
the high level at ε = 0 (ilp: the plans in its rules first), the options greedy, nothing learned
from one episode to the next (each starts from the trained run). On the run's own world the whole
agent is loaded; on another world of the same domain what transfers (options, subtask statistics,
high-level values, the rules), as hilp train --from takes it.

Prints a table (success rate, env steps per episode, high-level steps); --json FILE also writes the
figures and every episode as JSON. The same --seed gives the same episodes.

examples:
  hilp eval runs/ilp --episodes 20
  hilp eval runs/room/room-train/ilp/seed-0 --world train --world test1 --world test2 --json eval.json
  hilp eval runs/nav --world test1 --episodes 10 --seed 3
"""


def add_arguments(p) -> None:
    from hilp.commands._common import at_least, seed

    p.add_argument("run", metavar="RUN", help="a hilp train run folder (a sweep's cell folder too)")
    p.add_argument("--world", "--map", "--layout", dest="worlds", action="append", default=[], metavar="NAME|FILE",
                   help="a world of the run's domain (repeatable; default: the run's own)")
    p.add_argument("--episodes", type=at_least(1), default=20, metavar="N", help="greedy episodes per world (default 20)")
    p.add_argument("--seed", type=seed, default=0, metavar="S", help="seed of the episodes (default 0)")
    p.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    import json
    import sys

    from hilp.agents.evaluate import evaluate, table
    from hilp.logic.fileio import atomic_write_text, check_output

    if args.json:
        check_output(args.json)
    results = []
    for world in args.worlds or [None]:
        bar = None
        if not args.no_progress:
            from tqdm import tqdm

            bar = tqdm(total=args.episodes, unit="ep", file=sys.stderr, dynamic_ncols=True, disable=None, desc=world or "own world")
        try:
            results.append(evaluate(args.run, world, args.episodes, args.seed, (lambda i: bar.update(1)) if bar is not None else None))
        finally:
            if bar is not None:
                bar.close()
    print(table(results), end="")
    if args.json:
        atomic_write_text(args.json, json.dumps([r.to_json() for r in results], indent=1) + "\n")
        print(f"wrote {args.json}")
    return 0

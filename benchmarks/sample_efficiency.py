"""Sample efficiency on the room train map: the shipped ``room`` sweep, reported.

This benchmark is now the shipped experiment configuration ``experiments/room.toml`` run by
``hilp sweep`` and tabulated by ``hilp report`` (docs/experiments.md); it only runs the two::

    .venv/bin/python benchmarks/sample_efficiency.py --out runs/room --jobs 2
    # is
    hilp sweep room --out runs/room --jobs 2 && hilp report runs/room --baseline hdqn

``--episodes N`` and ``--seeds S...`` shorten it (``--set episodes=N``, a config of the given
seeds); other experiments (robot navigation, transfer, K) are the other shipped configurations
(``hilp sweep --list``). Finished runs are reused and killed ones resume, as with ``hilp sweep``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv=None) -> int:
    from hilp.cli import main as hilp

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="runs/room", help="the sweep's folder (default runs/room)")
    p.add_argument("--jobs", type=int, default=1, help="runs at the same time (default 1)")
    p.add_argument("--episodes", type=int, help="real episodes per run (default: the config's 150)")
    p.add_argument("--seeds", nargs="+", type=int, help="seeds (default: the config's 0-4)")
    p.add_argument("--world", nargs="+", default=["train"], help="maps (default train; the config has train test1 test2)")
    args = p.parse_args(argv)
    from hilp.commands.sweep import shipped

    config = shipped()["room"]
    if args.seeds or args.world:
        text = config.read_text(encoding="utf-8")
        seeds = args.seeds if args.seeds else [0, 1, 2, 3, 4]
        text = text.replace("seed = [0, 1, 2, 3, 4]", f"seed = {seeds}").replace('world = ["train", "test1", "test2"]', "world = [" + ", ".join(f'"{w}"' for w in args.world) + "]")
        config = Path(args.out).with_suffix(".toml")
        config.parent.mkdir(parents=True, exist_ok=True)
        config.write_text(text, encoding="utf-8")
    extra = ["--set", f"episodes={args.episodes}"] if args.episodes else []
    code = hilp(["sweep", str(config), "--out", args.out, "--jobs", str(args.jobs), *extra])
    if code != 0:
        return code
    return hilp(["report", args.out, "--baseline", "hdqn"])


if __name__ == "__main__":
    sys.exit(main())

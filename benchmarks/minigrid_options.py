"""What makes MiniGrid's learned option work: its DQN settings and the shaping term, ablated.

    .venv/bin/python benchmarks/minigrid_options.py [--world ID] [--steps N] [--every N] [--evals N]
        [--seed S] [--pretrain-worlds IDS] [--variants default no-shaping no-hand room-dqn]

Each variant pre-trains a fresh shared option (:meth:`MiniGridDomain.pretrain`, as ``hilp train
--pretrain N`` does) and, every ``--every`` steps, measures its greedy success on ``--evals``
subtasks in fresh layouts (seeded the same for every variant and every point): from the start of an
episode, up to four subtasks in a row, each a subgoal the agent can reach from where it stands (a
``connect``-ed one, or a ``lock``-ed door with its key in hand), one greedy trial of the option's
budget each; the chain stops at the first failure. Printed per point: steps, wall seconds,
success rate, and successes per kind of target (key, door, room, goal, ...).

Variants: ``default`` (the domain's settings: :class:`MiniGridOptionConfig`, shaping 0.5),
``no-shaping`` (the same with ``shaping = 0``), ``no-hand`` (shaping, but a full hand not counted
in its distance: ``hand = 0``), ``room-dqn`` (shaping 0.5, but the room domain's
DQN: :class:`OptionConfig`'s 32 units, an update every step, ε over 4,000 steps).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from dataclasses import replace

VARIANTS = ("default", "no-shaping", "no-hand", "room-dqn")


def settings_for(variant: str):
    from dataclasses import fields

    from hilp.agents.domains.minigrid import MiniGridOptionConfig, MiniGridSettings
    from hilp.agents.option_config import OptionConfig

    if variant == "default":
        return MiniGridSettings()
    if variant == "no-shaping":
        return MiniGridSettings(shaping=0.0)
    if variant == "no-hand":
        return MiniGridSettings(hand=0)
    if variant == "room-dqn":
        room = OptionConfig()
        return MiniGridSettings(option=MiniGridOptionConfig(**{f.name: getattr(room, f.name) for f in fields(OptionConfig)}))
    raise SystemExit(f"benchmarks/minigrid_options.py: unknown variant {variant!r} (one of {', '.join(VARIANTS)})")


def evaluate(world: str, option, n: int, seed: int = 12345) -> tuple:
    """Greedy success of ``option`` on ``n`` reachable subtasks (the module docstring): (rate, {kind: (won, tried)})."""
    import numpy as np

    from hilp.agents.domains.minigrid import MiniGridDomain
    from hilp.agents.solver import run_trial
    from hilp.logic.terms import atom

    d = MiniGridDomain(world)
    rng = np.random.default_rng(seed)
    won, tried = Counter(), Counter()
    while sum(tried.values()) < n:
        d.reset(seed=int(rng.integers(2**31)))
        for _ in range(4):
            state, here = d.state(), d.u.place
            keys = [a.args[0] for a in state if a.pred == "carrying"]
            pool = [g for g in d._near(state) if atom("connect", here, g.args[0]) in state  # a locked door only with its key
                    or any(atom("opens", k, g.args[0]) in state for k in keys)]
            if not pool:
                break
            g = pool[int(rng.integers(len(pool)))]
            name = str(g.args[0])
            kind = "room" if d.u.memory.room_number(name) else name.split("_")[0]
            ok = run_trial(d, g, option, d.budget, rng, learn=False).success
            tried[kind] += 1
            won[kind] += ok
            if not ok or d.truncated or d.solved or sum(tried.values()) >= n:
                break
    total = sum(tried.values())
    return sum(won.values()) / max(1, total), {k: (won[k], tried[k]) for k in sorted(tried)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--world", default="MiniGrid-DoorKey-8x8-v0", help="a MiniGrid env id (default MiniGrid-DoorKey-8x8-v0)")
    p.add_argument("--steps", type=int, default=75_000, help="pre-training steps per variant (default 75000)")
    p.add_argument("--every", type=int, default=25_000, help="steps between measurements (default 25000)")
    p.add_argument("--evals", type=int, default=300, help="subtasks per measurement (default 300)")
    p.add_argument("--seed", type=int, default=0, help="the option's and the layouts' seed (default 0)")
    p.add_argument("--pretrain-worlds", default="", metavar="IDS", help="other MiniGrid ids, comma-separated, whose layouts pre-training takes turns with --world's (--minigrid-pretrain-worlds; default none)")
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS, help="which variants (default all)")
    args = p.parse_args(argv)
    try:
        from hilp.agents.domains.minigrid import MiniGridDomain
    except ImportError:
        print("benchmarks/minigrid_options.py: needs the minigrid extra: pip install -e '.[minigrid]'", file=sys.stderr)
        return 2
    rows = []
    for variant in args.variants:
        d = MiniGridDomain(args.world, replace(settings_for(variant), pretrain_worlds=args.pretrain_worlds))
        option = d.make_option(None, args.seed)
        wall, done, point = 0.0, 0, 0
        while done < args.steps:
            point += 1
            t0 = time.perf_counter()
            done += d.pretrain(option, min(args.every, args.steps - done), seed=args.seed * 1000 + point)
            wall += time.perf_counter() - t0
            rate, kinds = evaluate(args.world, option, args.evals)
            per = "  ".join(f"{k} {w}/{n}" for k, (w, n) in kinds.items())
            print(f"{variant:10s} {done:7d} steps {wall:6.0f} s  greedy success {rate:.3f}   {per}", flush=True)
            rows.append((variant, done, wall, rate))
    print("\n| variant | steps | wall s (training) | greedy subtask success |\n|---|---|---|---|")
    for variant, done, wall, rate in rows:
        print(f"| {variant} | {done:,} | {wall:.0f} | {rate:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

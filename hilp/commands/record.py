"""``hilp record``: run a domain's random high-level explorer and write a transition log."""

from __future__ import annotations

from hilp.commands._common import add_env_source, at_least, env_source, seed, world_inputs

NAME = "record"
HELP = "record a transition log from an environment"
DESCRIPTION = """\
Runs a random high-level explorer over the domain's oracle low-level controller and writes the
symbolic transitions (state, subgoal, next state, success) as a JSONL log (docs/transition-logs.md).
Any registered domain can be recorded (docs/domains.md); --world picks its map, layout or env id.

examples:
  hilp record --env room --world train --episodes 50 --seed 0 -o room.jsonl
  hilp record --env room --map train --episodes 50 --noise 0.2 -o noisy.jsonl
  hilp record --env robot_nav --layout train --episodes 20 -o nav.jsonl
"""


def add_arguments(p) -> None:
    add_env_source(p)
    p.add_argument("--episodes", type=at_least(1), default=20, help="episodes to run (default 20)")
    p.add_argument("--seed", type=seed, default=0, help="random seed; the same seed writes the same log (default 0)")
    p.add_argument("--noise", type=float, default=0.0, help="fraction of would-be successful subtasks recorded as failures (default 0)")
    p.add_argument("-o", "--output", required=True, help="the log file to write")


def run(args) -> int:
    from tqdm import tqdm

    from hilp.agents.record import record
    from hilp.logic.errors import HilpError
    from hilp.logic.fileio import check_output
    from hilp.logic.transitions import write_log

    cls, world = env_source(args)
    check_output(args.output, world_inputs(world))
    if not 0.0 <= args.noise < 1.0:
        raise HilpError(f"--noise must lie in [0, 1), got {args.noise}")
    if args.episodes < 1:
        raise HilpError(f"--episodes must be at least 1, got {args.episodes}")
    domain = cls(world, None)  # the world is loaded (and validated) before the first transition
    bar = tqdm(total=args.episodes, unit="episode", desc="record", leave=False, disable=None)
    transitions = record(domain, episodes=args.episodes, seed=args.seed, noise=args.noise, on_episode=lambda: bar.update(1))
    n = write_log(args.output, transitions)
    bar.close()
    print(f"wrote {n} transitions from {args.episodes} episodes to {args.output}")
    return 0

"""Env frames to 90 % success on MiniGrid for ilp and hdqn, and transfer from DoorKey-8x8; resumable.

    .venv/bin/python benchmarks/minigrid_frames.py [--full] [--out DIR] [--jobs N] [--episodes N]
        [--seeds S ...] [--worlds ID ...] [--agents ilp hdqn] [--oracle] [--no-transfer] [--ppo DIR]

Two ``hilp sweep`` configurations written beside ``--out`` and run, then one ``hilp report``:

1. ``OUT``: ``hilp train --env minigrid`` on every task of ``--worlds`` for every agent of
   ``--agents`` and every seed, ``--episodes`` real episodes each (a run that does not reach the
   criterion in them is censored, its env steps a bound). ``--full`` is the issue's benchmark: the
   five tasks, seeds 0 1 2, 300 episodes, in ``runs/minigrid``; without it a short measurement:
   DoorKey-8x8, seed 0, 5 episodes, in ``runs/minigrid-short`` (flags given win either way). ``--oracle`` adds each agent with ``--option oracle`` (the ablation: the oracle low
   level, named ``<agent>-oracle``).
2. ``OUT-transfer`` (unless ``--no-transfer``): ilp on KeyCorridorS3R3 and UnlockPickup started from
   the DoorKey-8x8 ilp run of the same seed — ``ilp+rules`` (its rules only) and ``ilp+from`` (its
   rules, option and subtask statistics; ``hilp train --from``) — beside the from-scratch cells of 1.

``hilp report OUT OUT-transfer --baseline hdqn`` then gives env steps to 90 % (the first real
episode after which the last 20 succeeded at 90 %) per task and agent, from scratch and with
transfer in one table (``OUT/report.md``, ``report.csv``, ``curves.png``). hilp's env steps count
every low-level step of every option trial; the four turns with which each episode starts
(``hilp/MiniGrid-v0`` looks around once) are not in them — at most 4 frames an episode. With
``--ppo DIR`` the flat PPO baseline's cells (``benchmarks/minigrid_ppo.py --out DIR``) are added as
a table of their own.

As with ``hilp sweep``, finished cells are skipped and killed ones resume from their checkpoints:
the same command again completes an interrupted benchmark.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

TASKS = ("MiniGrid-DoorKey-8x8-v0", "MiniGrid-KeyCorridorS3R3-v0", "MiniGrid-UnlockPickup-v0",
         "MiniGrid-BlockedUnlockPickup-v0", "MiniGrid-MultiRoom-N4-S5-v1")
SOURCE = "MiniGrid-DoorKey-8x8-v0"
TRANSFER = ("MiniGrid-KeyCorridorS3R3-v0", "MiniGrid-UnlockPickup-v0")
PRETRAIN = 75_000  # the learned option's pre-training (docs/minigrid.md: about 0.98 greedy subtask success on DoorKey-8x8)


def _list(values) -> str:
    return "[" + ", ".join(json.dumps(v) for v in values) + "]"


def _train(episodes: int, stop_at: float) -> list:
    return ["[train]", 'env = "minigrid"', f"episodes = {episodes}"] + ([f"stop_at = {stop_at}"] if stop_at else [])


def main_config(worlds: list, agents: list, seeds: list, episodes: int, oracle: bool, pretrain: int = 0, stop_at: float = 0.0) -> str:
    lines = ['description = "minigrid: env steps to 90 % per task and agent (benchmarks/minigrid_frames.py)"', "",
             *_train(episodes, stop_at), "", "[grid]", f"world = {_list(worlds)}", f"seed = {_list(seeds)}"]
    for a in agents:
        lines += ["", "[[variant]]", f'name = "{a}"', f'agent = "{a}"'] + ([f"pretrain = {pretrain}"] if pretrain else [])
        if oracle:
            lines += ["", "[[variant]]", f'name = "{a}-oracle"', f'agent = "{a}"', 'option = "oracle"']
    return "\n".join(lines) + "\n"


def transfer_config(source_sweep: str, seeds: list, episodes: int, pretrain: int = 0, stop_at: float = 0.0) -> str:
    ref = f'{{ sweep = "{source_sweep}", world = "{SOURCE}", name = "ilp" }}'
    return "\n".join([
        'description = "minigrid: ilp on KeyCorridorS3R3 and UnlockPickup from the DoorKey-8x8 ilp run (benchmarks/minigrid_frames.py)"', "",
        *_train(episodes, stop_at), "", "[grid]", f"world = {_list(TRANSFER)}", f"seed = {_list(seeds)}", "",
        "[[variant]]", 'name = "ilp+rules"', 'agent = "ilp"', f"rules = {ref}", *([f"pretrain = {pretrain}"] if pretrain else []), "",
        "[[variant]]", 'name = "ilp+from"', 'agent = "ilp"', f"from = {ref}", ""])


def ppo_table(folder: Path) -> list:
    """Markdown rows of the PPO cells' result.json files."""
    rows = ["| task | seed | PPO frames to 90 % | frames run | budget |", "|---|---|---|---|---|"]
    for path in sorted(folder.glob("*/seed*/result.json")):
        r = json.loads(path.read_text(encoding="utf-8"))
        to90 = f"{r['frames_to_90']:,}" if r["reached"] else f"> {r['frames']:,}"
        rows.append(f"| {r['world']} | {r['seed']} | {to90} | {r['frames']:,} | {r['budget']:,} |")
    return rows


def main(argv=None) -> int:
    from hilp.cli import main as hilp

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--full", action="store_true", help="the issue's benchmark: five tasks, seeds 0 1 2, 300 episodes, --out runs/minigrid")
    p.add_argument("--out", help="the sweep's folder (default runs/minigrid-short, with --full runs/minigrid; the transfer sweep goes to OUT-transfer)")
    p.add_argument("--jobs", type=int, default=1, help="runs at the same time (default 1)")
    p.add_argument("--episodes", type=int, help="real episodes per run (default 5, with --full 300)")
    p.add_argument("--seeds", nargs="+", type=int, help="seeds (default 0, with --full 0 1 2)")
    p.add_argument("--worlds", nargs="+", metavar="ID", help=f"MiniGrid tasks (default {SOURCE}, with --full the issue's five)")
    p.add_argument("--agents", nargs="+", default=["ilp", "hdqn"], choices=["ilp", "hdqn", "sdrl"], help="agents (default ilp hdqn)")
    p.add_argument("--oracle", action="store_true", help="also each agent with --option oracle (the ablation)")
    p.add_argument("--no-transfer", action="store_true", help="leave out the transfer sweep")
    p.add_argument("--pretrain", type=int, default=PRETRAIN, metavar="N", help=f"low-level steps of option pre-training for the learned-option cells, counted in their env steps (default {PRETRAIN}; ilp+from carries its option and pre-trains nothing)")
    p.add_argument("--stop-at", type=float, default=0.9, metavar="RATE", help="end a run once its last 20 real episodes succeed at RATE (default 0.9: the criterion; 0 runs every episode)")
    p.add_argument("--ppo", metavar="DIR", help="add the PPO cells of benchmarks/minigrid_ppo.py --out DIR")
    args = p.parse_args(argv)
    full = dict(out="runs/minigrid", episodes=300, seeds=[0, 1, 2], worlds=list(TASKS))
    short = dict(out="runs/minigrid-short", episodes=5, seeds=[0], worlds=[SOURCE])
    for key, value in (full if args.full else short).items():
        if getattr(args, key) is None:
            setattr(args, key, value)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    sweeps = [out]
    config = out.parent / f"{out.name}.toml"
    config.write_text(main_config(args.worlds, args.agents, args.seeds, args.episodes, args.oracle, args.pretrain, args.stop_at), encoding="utf-8")
    code = hilp(["sweep", str(config), "--out", str(out), "--jobs", str(args.jobs)])
    if code != 0:
        return code
    if not args.no_transfer:
        if SOURCE not in args.worlds or "ilp" not in args.agents:
            print(f"benchmarks/minigrid_frames.py: transfer needs the {SOURCE} ilp cells; pass --no-transfer or include them", file=sys.stderr)
            return 2
        tout = out.parent / f"{out.name}-transfer"
        tconfig = out.parent / f"{tout.name}.toml"
        tconfig.write_text(transfer_config(out.name, args.seeds, args.episodes, args.pretrain, args.stop_at), encoding="utf-8")
        code = hilp(["sweep", str(tconfig), "--out", str(tout), "--jobs", str(args.jobs)])
        if code != 0:
            return code
        sweeps.append(tout)
    baseline = ["--baseline", "hdqn"] if "hdqn" in args.agents else []
    code = hilp(["report", *map(str, sweeps), *baseline])
    if args.ppo:
        print("\n".join(["", f"flat PPO ({args.ppo}, benchmarks/minigrid_ppo.py):", *ppo_table(Path(args.ppo))]))
    return code


if __name__ == "__main__":
    sys.exit(main())

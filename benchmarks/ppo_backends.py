"""PPO option pre-training with the numpy and the torch minibatch epochs: speed, and the learning curve.

For each seed, the shared goal-conditioned option of robot navigation is pre-trained
(:func:`hilp.agents.nav_options.train_goal_option`) for ``--steps`` env steps with each backend
(``PPOConfig.backend``); every ``--every`` steps the deterministic policy is evaluated on
``--eval-episodes`` seeded episodes (success over the trials whose pair has ``connect``).
Speed is env steps per CPU second of training (``time.process_time``, evaluation excluded), which
a machine shared with other jobs changes far less than wall-clock; wall-clock is printed beside it.

    .venv/bin/python benchmarks/ppo_backends.py [--seeds 0 1 2] [--steps 60000] [--every 20000]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from hilp.agents.domain import make
from hilp.agents.nav_config import NavOptionConfig, PPOConfig
from hilp.agents.nav_options import evaluate, train_goal_option


def run(backend: str, seed: int, args) -> dict:
    settings = NavOptionConfig(ppo=PPOConfig(backend=backend))
    domain, judge = make("robot_nav", args.layout, settings), make("robot_nav", args.layout, settings)
    option = domain.make_option(None, seed)
    curve, cpu, wall = [], 0.0, 0.0
    clock = [time.process_time(), time.perf_counter()]

    def report(steps: int, stats: dict) -> bool:
        nonlocal cpu, wall
        cpu += time.process_time() - clock[0]
        wall += time.perf_counter() - clock[1]
        curve.append((steps, evaluate(option, judge, args.eval_episodes, seed=10_000)["success_connect"]))
        clock[:] = [time.process_time(), time.perf_counter()]
        return False

    stats = train_goal_option(option, domain, args.steps, callback=report, every=args.every, seed=seed)
    return {"curve": curve, "steps": stats["steps"], "cpu": cpu, "wall": wall}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--layout", default="train")
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--steps", type=int, default=60_000)
    p.add_argument("--every", type=int, default=20_000)
    p.add_argument("--eval-episodes", type=int, default=30)
    args = p.parse_args()
    results = {b: [run(b, s, args) for s in args.seeds] for b in ("torch", "numpy")}
    print(f"robot_nav:{args.layout}, shared option, seeds {args.seeds}, load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    marks = [s for s, _ in results["torch"][0]["curve"]]
    print(f"{'backend':<8}{'steps/CPU s':>12}{'steps/wall s':>13}  success on connect pairs at " + " / ".join(f"{m // 1000}k" for m in marks) + "  (mean ± sd over seeds)")
    rate = {}
    for b, runs in results.items():
        rate[b] = sum(r["steps"] for r in runs) / sum(r["cpu"] for r in runs)
        wall = sum(r["steps"] for r in runs) / sum(r["wall"] for r in runs)
        cols = np.array([[v for _, v in r["curve"]] for r in runs])
        cells = " / ".join(f"{m:.2f}±{s:.2f}" for m, s in zip(cols.mean(0), cols.std(0)))
        print(f"{b:<8}{rate[b]:>12.0f}{wall:>13.0f}  {cells}")
    print(f"speed-up (numpy / torch, per CPU second): {rate['numpy'] / rate['torch']:.2f}")


if __name__ == "__main__":
    main()

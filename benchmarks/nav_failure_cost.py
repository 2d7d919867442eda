"""What a failed robot-navigation attempt costs: low-level steps of K trials that do not reach the circle.

An untrained goal-conditioned PPO option (what every agent starts with) attempts random subgoals
from fresh placements, K trials each, learning as in training; the script reports the mean steps of
a failed attempt and the success rate, once with the stall give-up off (every failed trial runs
T_s steps: K x T_s) and once with the default stall give-up (``NavOptionConfig.stall_steps``).

    .venv/bin/python benchmarks/nav_failure_cost.py [--layout train] [--attempts 40] [--trials 10]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from hilp.agents.domain import make
from hilp.agents.nav_config import NavOptionConfig
from hilp.agents.solver import attempt


def measure(layout: str, settings: NavOptionConfig, attempts: int, trials: int, seed: int) -> dict:
    d = make("robot_nav", layout, settings)
    option = d.make_option(None, seed)
    rng = np.random.default_rng(seed)
    failed, ok, t0 = [], 0, time.perf_counter()
    for i in range(attempts):
        d.reset(seed=seed + i)
        att = attempt(d, d.explore(rng), option, trials, d.budget, rng, learn=True)
        if att.transition.success:
            ok += 1
        else:
            failed.append(att.transition.steps)
    return {"failed_steps": float(np.mean(failed)) if failed else float("nan"), "failures": len(failed), "success": ok / attempts, "seconds": time.perf_counter() - t0}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--layout", default="train")
    p.add_argument("--attempts", type=int, default=40)
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    base = NavOptionConfig()
    off = measure(args.layout, NavOptionConfig(stall_steps=0), args.attempts, args.trials, args.seed)
    on = measure(args.layout, base, args.attempts, args.trials, args.seed)
    print(f"robot_nav:{args.layout}, untrained option, {args.attempts} attempts of K={args.trials} trials, T_s={base.budget}")
    print(f"{'give-up':<28}{'steps per failed attempt':>26}{'failures':>10}{'success':>9}{'seconds':>9}")
    for name, r in (("none (K x T_s)", off), (f"stall {base.stall_steps} steps / {base.stall_gain} m", on)):
        print(f"{name:<28}{r['failed_steps']:>26.0f}{r['failures']:>10}{r['success']:>9.2f}{r['seconds']:>9.1f}")
    print(f"ratio (stall / none): {on['failed_steps'] / off['failed_steps']:.2f}")


if __name__ == "__main__":
    main()

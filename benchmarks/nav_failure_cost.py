"""What a failed robot-navigation attempt costs, and what the cheap failure paths save.

Two parts, each a comparison in the same run:

1. **Doubted attempts** (``--robot-nav-doubted-trials``, ``Hierarchy.trials_for``): each agent
   trains ``--episodes`` real episodes after ``--pretrain`` pre-training steps, once with K trials
   for every attempt (``doubted_trials`` 0) and once with the default (1 trial for an attempt the
   rules say fails, or of a subtask eq. (2) calls unlearnable with no recent success). Printed per
   agent and setting: env steps, real failed attempts, mean env steps of a failed attempt, how many
   ran the whole K × T_s, success over the episodes, CPU seconds.
2. **Stall give-up** (``--robot-nav-stall-steps``, off by default): an untrained option attempts
   random subgoals from fresh placements, K trials each, learning as in training, with the give-up
   off and at ``--stall`` steps.

    .venv/bin/python benchmarks/nav_failure_cost.py [--layout train] [--agents ilp hdqn] [--episodes 10] [--pretrain 20000]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from hilp.agents.domain import make
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.nav_config import NavOptionConfig
from hilp.agents.solver import attempt
from hilp.agents.train import TrainConfig, make_agent


def train(layout: str, agent: str, doubted: int, episodes: int, pretrain: int, seed: int) -> dict:
    cfg = TrainConfig(env="robot_nav", world=layout, agent=agent, episodes=episodes, seed=seed)
    a = make_agent(cfg, AgentConfig(pretrain=pretrain), domain_settings=replace(NavOptionConfig(), doubted_trials=doubted))
    t0 = time.process_time()
    failed, successes = [], 0
    for _ in range(episodes):
        for r in a.episode(episodes):
            if not r.model:
                successes += r.success
                failed += [t.steps for t in r.transitions if not t.success]
    full = a.config.trials * a.domain.budget
    return {"env_steps": a.env_steps, "failures": len(failed), "failed_steps": float(np.mean(failed)) if failed else float("nan"),
            "full": sum(s >= full for s in failed), "success": successes / episodes, "cpu": time.process_time() - t0}


def stall(layout: str, settings: NavOptionConfig, attempts: int, trials: int, seed: int) -> dict:
    d = make("robot_nav", layout, settings)
    option = d.make_option(None, seed)
    rng = np.random.default_rng(seed)
    failed, ok = [], 0
    for i in range(attempts):
        d.reset(seed=seed + i)
        att = attempt(d, d.explore(rng), option, trials, d.budget, rng, learn=True)
        if att.transition.success:
            ok += 1
        else:
            failed.append(att.transition.steps)
    return {"failed_steps": float(np.mean(failed)) if failed else float("nan"), "failures": len(failed), "success": ok / attempts}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--layout", default="train")
    p.add_argument("--agents", nargs="+", default=["ilp", "hdqn"])
    p.add_argument("--episodes", type=int, default=10, help="real episodes per agent and setting")
    p.add_argument("--pretrain", type=int, default=20000, help="option pre-training steps before the first episode")
    p.add_argument("--attempts", type=int, default=20, help="stall part: attempts of the untrained option (0: skip the part)")
    p.add_argument("--stall", type=int, default=60, help="stall part: steps without progress that end a trial")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    base = NavOptionConfig()
    print(f"robot_nav:{args.layout}, K={AgentConfig().trials} trials of T_s={base.budget} steps; {args.episodes} real episodes after {args.pretrain} pre-training steps, seed {args.seed}")
    print(f"{'agent':<6}{'doubted trials':>16}{'env steps':>11}{'failures':>10}{'steps/failure':>15}{'at K x T_s':>12}{'success':>9}{'CPU s':>8}")
    for agent in args.agents:
        rows = {k: train(args.layout, agent, k, args.episodes, args.pretrain, args.seed) for k in (0, base.doubted_trials)}
        for k, r in rows.items():
            print(f"{agent:<6}{(str(k) + (' (K)' if k == 0 else '')):>16}{r['env_steps']:>11,}{r['failures']:>10}{r['failed_steps']:>15.0f}{r['full']:>12}{r['success']:>9.2f}{r['cpu']:>8.0f}")
        print(f"{agent}: steps per failed attempt, doubted / K: {rows[base.doubted_trials]['failed_steps'] / rows[0]['failed_steps']:.2f}; env steps {rows[base.doubted_trials]['env_steps'] / rows[0]['env_steps']:.2f}")
    if args.attempts:
        off = stall(args.layout, replace(base, stall_steps=0), args.attempts, AgentConfig().trials, args.seed)
        on = stall(args.layout, replace(base, stall_steps=args.stall), args.attempts, AgentConfig().trials, args.seed)
        print(f"stall give-up, untrained option, {args.attempts} attempts: steps per failed attempt none {off['failed_steps']:.0f} "
              f"(success {off['success']:.2f}), stall {args.stall} steps {on['failed_steps']:.0f} (success {on['success']:.2f})")


if __name__ == "__main__":
    main()

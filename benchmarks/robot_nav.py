"""Speed of the robot-navigation environment: low-level steps per second with random actions.

    .venv/bin/python benchmarks/robot_nav.py [--layout train] [--steps N] [--envs 8]

1. One env, lidar and all sensors included: the bare ``RobotNavEnv.step``, and
   ``gym.make("hilp/RobotNav-v0")`` with its wrappers (order enforcing, env checker, TimeLimit),
   resetting at episode end. Actions are drawn in advance from a seeded generator.
2. Physics alone (``RobotNavEnv.advance``: pymunk, friction, visits; no observation), as options
   driven by the oracle run.
3. gymnasium's vector API: a SyncVectorEnv of ``--envs`` (steps counted over all envs).
4. Resets per second (placement, planner and ``connect`` estimates).
Target: >= 20,000 steps/s single env, lidar included. Single-env rates are also given per CPU
second of the process, which a busy machine does not distort.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers hilp/RobotNav-v0)
from hilp.envs.robot_nav.env import RobotNavEnv


def actions(steps: int, shape=(2,)) -> np.ndarray:
    return np.random.default_rng(0).uniform(-1, 1, size=(steps,) + shape).astype(np.float32)


def single(env, steps: int) -> tuple:
    """(steps per wall-clock second, steps per CPU second of this process)."""
    env.reset(seed=0)
    acts = actions(steps)
    t0, c0 = time.perf_counter(), time.process_time()
    for a in acts:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0), steps / (time.process_time() - c0)


def physics(layout: str, steps: int) -> float:
    env = RobotNavEnv(layout)
    env.reset(seed=0)
    acts = actions(steps)
    t0 = time.perf_counter()
    for a in acts:
        env.advance(a)
    return steps / (time.perf_counter() - t0)


def vector(layout: str, n_envs: int, steps: int) -> float:
    envs = gym.make_vec("hilp/RobotNav-v0", num_envs=n_envs, vectorization_mode="sync", layout=layout)
    envs.reset(seed=0)
    rounds = steps // n_envs
    acts = actions(rounds, (n_envs, 2))
    t0 = time.perf_counter()
    for a in acts:
        envs.step(a)
    rate = rounds * n_envs / (time.perf_counter() - t0)
    envs.close()
    return rate


def resets(layout: str, n: int) -> float:
    env = RobotNavEnv(layout)
    env.reset(seed=0)
    t0 = time.perf_counter()
    for _ in range(n):
        env.reset()
    return n / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--layout", default="train")
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--envs", type=int, default=8)
    ap.add_argument("--resets", type=int, default=50)
    args = ap.parse_args()
    bare = single(RobotNavEnv(args.layout), args.steps)
    made = single(gym.make("hilp/RobotNav-v0", layout=args.layout), args.steps)
    print(f"layout {args.layout}, {args.steps} random-action steps (CPU-time rates ignore other load on the machine)")
    print(f"  single env, RobotNavEnv.step:          {bare[0]:10,.0f} steps/s  ({bare[1]:,.0f} per CPU second; target >= 20,000)")
    print(f"  single env, gym.make (wrappers):       {made[0]:10,.0f} steps/s  ({made[1]:,.0f} per CPU second)")
    print(f"  physics only, RobotNavEnv.advance:     {physics(args.layout, args.steps):10,.0f} steps/s")
    print(f"  SyncVectorEnv x{args.envs}:                  {vector(args.layout, args.envs, args.steps):10,.0f} steps/s")
    print(f"  resets:                                {resets(args.layout, args.resets):10,.1f} /s")


if __name__ == "__main__":
    main()

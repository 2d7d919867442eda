"""Speed of the room environment: low-level steps per second, and recording a transition log.

    .venv/bin/python benchmarks/room_env.py [--map train] [--steps N] [--transitions N]

1. Random actions on one env: the bare ``RoomEnv`` and ``gym.make("hilp/Room-v0")`` (with its
   wrappers: order enforcing, env checker, TimeLimit, resets on episode end). Actions are drawn in
   advance from a seeded generator, so the figure is the environment's cost, not the sampler's.
2. The same through gymnasium's vector API, a SyncVectorEnv of 8 (steps counted over all envs).
3. ``hilp record``'s work for N transitions: explorer, oracle low level, labelling, and writing the
   JSONL log. Targets: >= 50,000 steps/s single env; 1,000 transitions in < 5 s.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from itertools import islice
from pathlib import Path

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers hilp/Room-v0)
from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.envs.room.env import RoomEnv
from hilp.logic.transitions import write_log


def single(env, steps: int) -> float:
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 4, size=steps).tolist()
    t0 = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0)


def vector(map_name: str, n_envs: int, steps: int) -> float:
    envs = gym.make_vec("hilp/Room-v0", num_envs=n_envs, vectorization_mode="sync", map=map_name)
    envs.reset(seed=0)
    rounds = steps // n_envs
    actions = np.random.default_rng(0).integers(0, 4, size=(rounds, n_envs))
    t0 = time.perf_counter()
    for a in actions:
        envs.step(a)
    rate = rounds * n_envs / (time.perf_counter() - t0)
    envs.close()
    return rate


def recording(map_name: str, n: int) -> tuple:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        written = write_log(Path(tmp) / "room.jsonl", islice(record(make("room", map_name), episodes=10**6, seed=0), n))
        return written, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--map", default="train")
    ap.add_argument("--steps", type=int, default=200_000)
    ap.add_argument("--transitions", type=int, default=1_000)
    args = ap.parse_args()
    bare = single(RoomEnv(map=args.map), args.steps)
    print(f"single env, bare RoomEnv:      {bare:12,.0f} steps/s   (target >= 50,000)")
    made = single(gym.make("hilp/Room-v0", map=args.map), args.steps)
    print(f"single env, gym.make wrappers: {made:12,.0f} steps/s")
    vec = vector(args.map, 8, args.steps)
    print(f"SyncVectorEnv of 8:            {vec:12,.0f} steps/s   (all envs together)")
    n, seconds = recording(args.map, args.transitions)
    print(f"record {n:,} transitions:        {seconds:12.2f} s          (target < 5 s)")


if __name__ == "__main__":
    main()

"""The MiniGrid wrapper's own cost: bare MiniGrid steps/s against steps with hilp's bookkeeping on.

    .venv/bin/python benchmarks/minigrid_wrapper.py [--world MiniGrid-DoorKey-8x8-v0] [--steps N] [--profile]

Random actions (MiniGrid's first six, drawn in advance from a seeded generator), episodes reset
when MiniGrid ends them; only the step calls are timed, resets not. Bare and bookkept runs take
turns, ``--rounds`` of each (the same walk every round), and the medians are compared, so that a
load that drifts on a shared machine weighs on both alike.

1. **bare**: the registered MiniGrid env, unwrapped (``gym.make(world).unwrapped.step``).
2. **bookkept**: what one step of a learned option's trial costs in hilp — the domain's step
   (:meth:`MiniGridDomain.step`: MiniGrid's step, the seen-cells memory, the subgoal test, the
   wrong-pick-up test) and the option's input after it (:meth:`MiniGridDomain.option_input`),
   toward the episode's goal. The bookkeeping is (bookkept − bare) per step; the goal is under half
   of the bare step's cost (ratio < 0.5). Its parts are timed apart too, on the same worlds.
3. **labelling at subtask boundaries**: what an attempt adds once per subtask, not per step — L(s)
   (:meth:`MiniGridDomain.state`) and save/restore of the world — timed per call on the states the
   random walk passes through.

``--profile`` prints cProfile's top functions of the bookkept loop. Run it under ``nice`` on a
shared machine and quote the load (``uptime``) with the figures.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

import gymnasium as gym
import numpy as np

from hilp.agents.domains.minigrid import N_ACTIONS, MiniGridDomain


def actions(steps: int) -> list:
    return np.random.default_rng(0).integers(0, N_ACTIONS, size=steps).tolist()


def bare(world: str, steps: int) -> float:
    """Seconds per bare MiniGrid step."""
    u = gym.make(world).unwrapped
    u.reset(seed=0)
    spent, episode = 0.0, 0
    for a in actions(steps):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = u.step(a)
        spent += time.perf_counter() - t0
        if terminated or truncated:
            episode += 1
            u.reset(seed=episode)
    return spent / steps


def bookkept(world: str, steps: int, parts: bool = False) -> dict:
    """Seconds per step of the domain's trial step + option input; with ``parts``, each part apart."""
    d = MiniGridDomain(world)
    d.reset(seed=0)
    goal = next(iter(d.goal))
    d.begin(goal)
    out = {"step+input": 0.0, "observe": 0.0, "achieved": 0.0, "option_input": 0.0, "state": [], "save": [], "restore": []}
    episode = 0
    for i, a in enumerate(actions(steps)):
        t0 = time.perf_counter()
        step = d.step(a)
        d.option_input(goal)
        out["step+input"] += time.perf_counter() - t0
        if parts:
            u = d.u
            t0 = time.perf_counter()
            u.memory.observe(u.inner, u.image)
            t1 = time.perf_counter()
            d.achieved(d._target)
            t2 = time.perf_counter()
            d.option_input(goal)
            t3 = time.perf_counter()
            out["observe"] += t1 - t0
            out["achieved"] += t2 - t1
            out["option_input"] += t3 - t2
            if i % 20 == 0:  # a subtask boundary now and then: L(s), save, restore
                t0 = time.perf_counter()
                d.state()
                t1 = time.perf_counter()
                saved = d.save()
                t2 = time.perf_counter()
                d.restore(saved)
                t3 = time.perf_counter()
                out["state"].append(t1 - t0)
                out["save"].append(t2 - t1)
                out["restore"].append(t3 - t2)
        if d.u.terminated or d.u.truncated or d.truncated or (step.ended and step.success):
            episode += 1
            d.reset(seed=episode)
            d.begin(goal)
    for k in ("step+input", "observe", "achieved", "option_input"):
        out[k] /= steps
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--world", default="MiniGrid-DoorKey-8x8-v0", help="a registered MiniGrid id (default MiniGrid-DoorKey-8x8-v0)")
    ap.add_argument("--steps", type=int, default=5_000, help="random steps per round (default 5000)")
    ap.add_argument("--rounds", type=int, default=5, help="rounds of bare and bookkept runs, taking turns (default 5)")
    ap.add_argument("--profile", action="store_true", help="also print cProfile's top functions of the bookkept loop")
    args = ap.parse_args()
    bs, ks = [], []
    for _ in range(args.rounds):
        bs.append(bare(args.world, args.steps))
        ks.append(bookkept(args.world, args.steps)["step+input"])
    b, k = float(np.median(bs)), {"step+input": float(np.median(ks))}
    cost = k["step+input"] - b
    print(f"{args.world}, {args.steps:,} random steps a round, {args.rounds} rounds each (medians; per round "
          f"bare {min(bs) * 1e6:.0f}-{max(bs) * 1e6:.0f} us/step, bookkept {min(ks) * 1e6:.0f}-{max(ks) * 1e6:.0f})")
    print(f"bare MiniGrid step:                    {1 / b:10,.0f} steps/s  ({b * 1e6:7.1f} us/step)")
    print(f"with hilp's bookkeeping (step + input): {1 / k['step+input']:10,.0f} steps/s  ({k['step+input'] * 1e6:7.1f} us/step)")
    print(f"bookkeeping / bare step:               {cost / b:10.2f}   (goal < 0.50)")
    p = bookkept(args.world, args.steps, parts=True)
    print("parts, per step (each timed again on its own):")
    for name in ("observe", "achieved", "option_input"):
        print(f"  {name:<13} {p[name] * 1e6:8.1f} us  ({p[name] / b:5.2f} x bare step)")
    print("at subtask boundaries, per call (not per step):")
    for name in ("state", "save", "restore"):
        xs = np.array(p[name]) * 1e6
        print(f"  {name:<13} {xs.mean():8.1f} us mean, {np.median(xs):8.1f} us median, {len(xs)} calls  ({xs.mean() * 1e-6 / b:5.1f} x bare step)")
    if args.profile:
        prof = cProfile.Profile()
        prof.runcall(bookkept, args.world, args.steps)
        pstats.Stats(prof).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()

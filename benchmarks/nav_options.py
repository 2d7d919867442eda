"""How well the PPO options of robot navigation learn to reach a circle within T_s steps.

    .venv/bin/python benchmarks/nav_options.py [--mode shared|per-subgoal|both] [--steps 200000]
        [--minutes 8] [--every 20000] [--eval-episodes 30] [--png /tmp/nav_options.png]

Trains with :func:`hilp.agents.nav_options.train_goal_option` on ``--layout`` (train) and, every
``--every`` env steps, evaluates the deterministic policy on ``--eval-episodes`` seeded episodes
(two targets in turn from each start, :func:`~hilp.agents.nav_options.evaluate`): the success rate
over all trials and over the trials whose pair has ``connect`` (the oracle arrives within T_s).
Training speed is env steps per second of training alone (evaluation excluded). At the end both
forms are evaluated on ``test1`` and ``test2`` too: the goal-conditioned option as it is, the
per-subgoal options by colour (a test circle gets the policy trained on the train circle of its
colour; colours absent from training get an untrained one). A learning-curve PNG goes to ``--png``.

Measured (``--mode both``, defaults, seed 0, one run each, the 2-core development machine shared
with other jobs; evaluation: 30 episodes, deterministic policy):

| | shared, goal-conditioned | per subgoal |
|---|---|---|
| train, success on connect pairs at 60k / 100k / 200k steps | 0.50 / 0.89 / 1.00 (1.00 from 120k) | 0.16 / 0.16 / 0.53 |
| train, success over all pairs at 200k | 0.73 (49 trials) | 0.36 (44 trials) |
| test1 / test2, success on connect pairs, no retraining | 1.00 / 1.00 | 0.39 / 0.24 (by colour) |
| mean steps of a success at 200k | 160 | 206 |
| training env steps/s (torch minibatch epochs, before ``agents/ppo_numpy.py``) | about 1,300 | about 950 |

A second run of the shared option (``--mode shared --seed 1 --steps 140000 --every 35000``):
0.57 on connect pairs at 35k steps, 1.00 from 70k on; test1 / test2 1.00 / 1.00 on connect pairs.
"All pairs" includes targets the oracle cannot reach within T_s either (no ``connect``).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hilp.agents.domain import make  # noqa: E402
from hilp.agents.nav_options import NavOption, NavOptionConfig, evaluate, train_goal_option  # noqa: E402


def by_colour(option: NavOption, trained_on: tuple, domain) -> NavOption:
    """Per-subgoal options for ``domain``'s layout, each circle given the policy trained on the circle
    of its colour in the layout ``trained_on`` (circle colours, in id order) names."""
    trained = {colour: option.agents[i + 1] for i, colour in enumerate(trained_on)}
    out = domain.make_option(None, option.seed)
    for i, colour in enumerate(domain.u.layout.circles):
        if colour in trained:
            out.agents[i + 1] = trained[colour]
    return out


def run(mode: str, args) -> dict:
    config = replace(NavOptionConfig(), per_subgoal=(mode == "per-subgoal"))
    domain = make("robot_nav", args.layout, config)
    eval_domain = make("robot_nav", args.layout, config)
    option = domain.make_option(None, args.seed)
    curve = []
    clock = {"train": 0.0, "mark": time.perf_counter()}
    deadline = time.perf_counter() + 60 * args.minutes

    def report(steps: int, stats: dict) -> bool:
        clock["train"] += time.perf_counter() - clock["mark"]
        ev = evaluate(option, eval_domain, args.eval_episodes, seed=10_000)
        row = (steps, ev["success"], ev["success_connect"], ev["trials"], ev["trials_connect"], ev["mean_steps"], steps / max(clock["train"], 1e-9), stats["reach"])
        curve.append(row)
        print(f"{mode:>11} {steps:>8} {row[1]:>8.2f} {row[2]:>10.2f} {row[3]:>4}/{row[4]:<4} {row[5]:>7.0f} {row[6]:>8.0f} {row[7]:>6.1f}", flush=True)
        clock["mark"] = time.perf_counter()
        return time.perf_counter() > deadline

    print(f"{'mode':>11} {'steps':>8} {'success':>8} {'s|connect':>10} {'trials':>9} {'steps*':>7} {'steps/s':>8} {'reach':>6}")
    report(0, {"reach": config.near_start})
    stats = train_goal_option(option, domain, args.steps, callback=report, every=args.every, seed=args.seed)
    if curve[-1][0] < stats["steps"]:
        report(stats["steps"], stats)
    transfer = {}
    for layout in ("test1", "test2"):
        test_domain = make("robot_nav", layout, config)
        opt = by_colour(option, domain.u.layout.circles, test_domain) if config.per_subgoal else option
        transfer[layout] = evaluate(opt, test_domain, args.eval_episodes, seed=20_000)
        print(f"{mode:>11} {layout}: success {transfer[layout]['success']:.2f}, on connect pairs {transfer[layout]['success_connect']:.2f} "
              f"({transfer[layout]['trials']}/{transfer[layout]['trials_connect']} trials)", flush=True)
    return {"curve": curve, "transfer": transfer}


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mode", choices=("shared", "per-subgoal", "both"), default="shared", help="goal-conditioned shared option, per-subgoal options, or both in turn")
    p.add_argument("--layout", default="train", help="layout trained and evaluated on")
    p.add_argument("--steps", type=int, default=200_000, help="env steps of training per mode")
    p.add_argument("--minutes", type=float, default=8.0, help="wall-clock limit of training per mode")
    p.add_argument("--every", type=int, default=20_000, help="env steps between evaluations")
    p.add_argument("--eval-episodes", type=int, default=30, help="seeded evaluation episodes (two targets each)")
    p.add_argument("--seed", type=int, default=0, help="seed of weights, noise and training episodes")
    p.add_argument("--png", default="/tmp/nav_options.png", help="where the learning curve goes")
    args = p.parse_args(argv)
    modes = ("shared", "per-subgoal") if args.mode == "both" else (args.mode,)
    results = {m: run(m, args) for m in modes}
    fig, ax = plt.subplots(figsize=(6, 4))
    for m, r in results.items():
        steps = [row[0] for row in r["curve"]]
        ax.plot(steps, [row[2] for row in r["curve"]], marker="o", label=f"{m}: connect pairs")
        ax.plot(steps, [row[1] for row in r["curve"]], linestyle="--", label=f"{m}: all pairs")
    ax.set_xlabel("env steps of training")
    ax.set_ylabel(f"success within T_s ({args.layout})")
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.png, dpi=100)
    print(f"learning curve: {args.png}")


if __name__ == "__main__":
    main()

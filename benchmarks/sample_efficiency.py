"""Sample efficiency on any domain and world: environment steps to 90 % success, per agent, over seeds.

For every agent and seed it runs ``hilp train`` (in-process, through :class:`hilp.agents.train.Run`)
into ``OUT/<agent>-<seed>/`` — an existing finished run is reused, an unfinished one resumed — and
reads ``metrics.csv``: the first real episode after which the success rate over the last 20 real
episodes reaches 90 % gives "env steps to 90 %" (a run that never gets there counts as not
reaching it and is reported as such). Printed: mean and spread per agent, and each agent's mean as
a ratio of ``hdqn``'s; the curves of every run are drawn into ``OUT/sample_efficiency.png``.

    .venv/bin/python benchmarks/sample_efficiency.py --seeds 0 1 2 3 4 --episodes 300 --out runs/bench
    .venv/bin/python benchmarks/sample_efficiency.py --agents ilp hdqn --jobs 2
    .venv/bin/python benchmarks/sample_efficiency.py --env robot_nav --world train --pretrain 120000 --episodes 150 --out runs/nav
    .venv/bin/python benchmarks/sample_efficiency.py --env robot_nav --world test1 --agents ilp --from runs/nav --out runs/nav-test1

``--from DIR`` starts each ``<agent>-<seed>`` run from ``DIR/<agent>-<seed>`` (``hilp train --from``:
rules, options, subtask statistics); ``--rules-from DIR`` from its ``rules.lp`` only. The runs
checkpoint after every episode, so a killed benchmark goes on where it stopped.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

THRESHOLD = 0.9


def train_one(agent: str, seed: int, episodes: int, env: str, world: str, out: str, pretrain: int = 0, source=None, rules=None) -> float:
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.train import Run, TrainConfig, make_agent

    cfg = TrainConfig(env=env, world=world, agent=agent, episodes=episodes, seed=seed, from_run=source)
    a = make_agent(cfg, AgentConfig(pretrain=pretrain), rules_path=rules)
    run = Run(a, cfg, out)
    start = time.perf_counter()
    run.start(resume=True)
    run.train()
    return time.perf_counter() - start


def steps_to_threshold(metrics_path) -> tuple:
    """(env steps when the last-20 success rate first reaches 90 %, or None; real episodes; final rate)."""
    from hilp.agents.train import read_metrics

    rows = [r for r in read_metrics(metrics_path) if r["model_episode"] == "0"]
    for r in rows:
        if int(r["real_episode"]) >= 20 and float(r["success_rate_20"]) >= THRESHOLD:
            return int(r["env_steps"]), int(r["real_episode"]), float(rows[-1]["success_rate_20"])
    return None, len(rows), float(rows[-1]["success_rate_20"]) if rows else 0.0


def found_by(agent: str, seeds, paths) -> list:
    return [s for s in seeds if steps_to_threshold(paths[(agent, s)] / "metrics.csv")[0] is not None]


def plot(runs: dict, png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hilp.agents.train import read_metrics

    colors = {"ilp": "tab:blue", "hdqn": "tab:orange", "sdrl": "tab:green"}
    fig, ax = plt.subplots(figsize=(7, 4))
    for (agent, seed), path in sorted(runs.items()):
        rows = [r for r in read_metrics(Path(path) / "metrics.csv") if r["model_episode"] == "0"]
        ax.plot([int(r["env_steps"]) for r in rows], [float(r["success_rate_20"]) for r in rows], color=colors.get(agent), alpha=0.6,
                label=agent if seed == min(s for a, s in runs if a == agent) else None)
    ax.axhline(THRESHOLD, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("environment steps")
    ax.set_ylabel("success, last 20 real episodes")
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--agents", nargs="+", default=["ilp", "hdqn", "sdrl"], help="agents to compare (default ilp hdqn sdrl)")
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4], help="seeds (default 0-4)")
    p.add_argument("--episodes", type=int, default=300, help="real episodes per run (default 300)")
    p.add_argument("--env", default="room", help="domain (default room)")
    p.add_argument("--world", "--map", "--layout", dest="world", default="train", help="world of the domain (default train)")
    p.add_argument("--pretrain", type=int, default=0, help="low-level steps of option pre-training, counted in env steps (default 0)")
    p.add_argument("--from", dest="from_dir", help="start each run from DIR/<agent>-<seed> (rules, options, subtask statistics)")
    p.add_argument("--rules-from", help="start each ilp run from DIR/<agent>-<seed>/rules.lp (rules only)")
    p.add_argument("--out", default="runs/sample_efficiency", help="folder for the runs and the plot")
    p.add_argument("--jobs", type=int, default=1, help="runs in parallel (default 1)")
    args = p.parse_args(argv)
    out = Path(args.out)
    jobs = [(a, s) for a in args.agents for s in args.seeds]
    paths = {(a, s): out / f"{a}-{s}" for a, s in jobs}
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = {job: pool.submit(train_one, job[0], job[1], args.episodes, args.env, args.world, str(paths[job]), args.pretrain,
                                    str(Path(args.from_dir) / f"{job[0]}-{job[1]}") if args.from_dir else None,
                                    str(Path(args.rules_from) / f"{job[0]}-{job[1]}" / "rules.lp") if args.rules_from else None) for job in jobs}
        for f in futures.values():
            f.result()
    from hilp.agents.train import read_metrics

    seconds = {job: float(read_metrics(paths[job] / "metrics.csv")[-1]["seconds"]) for job in jobs}
    print(f"{args.env}:{args.world}, {args.episodes} real episodes, seeds {' '.join(map(str, args.seeds))}; env steps to {THRESHOLD:.0%} success over the last 20 real episodes")
    means = {}
    for agent in args.agents:
        found, per_seed = [], []
        for s in args.seeds:
            steps, eps, final = steps_to_threshold(paths[(agent, s)] / "metrics.csv")
            per_seed.append(f"seed {s}: {steps if steps is not None else 'not reached'} (episode {eps}, final {final:.2f}, {seconds[(agent, s)]:.0f} s)")
            if steps is not None:
                found.append(steps)
        if found:
            means[agent] = statistics.mean(found)
            spread = statistics.stdev(found) if len(found) > 1 else 0.0
            print(f"{agent:5s} reached by {len(found)}/{len(args.seeds)} seeds: mean {means[agent]:.0f} ± {spread:.0f} env steps")
        else:
            print(f"{agent:5s} reached by 0/{len(args.seeds)} seeds")
        for line in per_seed:
            print("      " + line)
    # A run that never reaches 90 % counts with all the steps it took: a lower bound on its steps to 90 %.
    bounds = {}
    for agent in args.agents:
        per = []
        for s in args.seeds:
            steps, _, _ = steps_to_threshold(paths[(agent, s)] / "metrics.csv")
            per.append(steps if steps is not None else int(read_metrics(paths[(agent, s)] / "metrics.csv")[-1]["env_steps"]))
        bounds[agent] = (statistics.mean(per), len(found_by(agent, args.seeds, paths)) < len(args.seeds))
    for base in ("hdqn", "sdrl"):
        if base not in bounds:
            continue
        for agent, (m, _) in bounds.items():
            if agent == base:
                continue
            mb, censored = bounds[base]
            mine = bounds[agent][1]
            if censored and mine:
                print(f"ratio {agent}/{base}: no bound (neither reached 90 % on every seed)")
                continue
            rel = "≤" if censored else "≥" if mine else "="
            note = f"  ({base if censored else agent} did not reach 90 % on every seed: a run's total steps count for it)" if censored or mine else ""
            print(f"ratio {agent}/{base}: {rel} {m / mb:.2f}{note}")
    plot(paths, out / "sample_efficiency.png")
    print(f"curves: {out / 'sample_efficiency.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

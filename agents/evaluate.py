"""``hilp eval``: greedy evaluation of a trained run on any world of its domain.

The run's agent is rebuilt from its settings (``RUN/config.json``, which ``hilp train`` writes; for
older runs a sweep's ``RUN/cell.json``; else the defaults) and its last checkpoint, afresh for every
evaluation episode, so that no episode learns from another:

- on the run's own world, the whole agent as it was saved (options, high level, subtask table,
  rules, map knowledge);
- on another world of the domain, what transfers (as ``hilp train --from``): the options, the
  subtask statistics, the high level's values and (ilp) the rules; the map knowledge is the new
  world's to find.

An episode is the agent's own real-episode protocol made greedy: the high level at ε = 0 (ilp: the
plans in its rules first, then its Q values), the option greedy in each of the K trials, nothing
learned — only the agent's bookkeeping within the episode runs (ilp re-plans around subgoals that
failed, sdrl after a surprise). Reported: success rate, env steps and high-level steps per episode.
"""

from __future__ import annotations

import json
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from hilp.logic.contract import observed_properties
from hilp.logic.errors import InputError
from hilp.logic.transitions import current_subgoal

from .hierarchy import goal_holds
from .solver import attempt


@dataclass
class Evaluation:
    run: str
    world: str
    seed: int
    episodes: list = field(default_factory=list)  # {"success", "env_steps", "high_steps", "return"} per episode

    @property
    def success_rate(self) -> float:
        return sum(e["success"] for e in self.episodes) / len(self.episodes)

    def mean(self, key: str, successes_only: bool = False) -> Optional[float]:
        xs = [e[key] for e in self.episodes if e["success"] or not successes_only]
        return statistics.mean(xs) if xs else None

    def sd(self, key: str) -> float:
        xs = [e[key] for e in self.episodes]
        return statistics.stdev(xs) if len(xs) > 1 else 0.0

    def to_json(self) -> dict:
        return {"run": self.run, "world": self.world, "seed": self.seed, "n": len(self.episodes),
                "success_rate": round(self.success_rate, 4),
                "env_steps_mean": self.mean("env_steps"), "env_steps_sd": self.sd("env_steps"),
                "env_steps_mean_successful": self.mean("env_steps", True),
                "high_steps_mean": self.mean("high_steps"), "episodes": self.episodes}


def run_settings(run: Path) -> list:
    """The ``hilp train`` arguments the run was made with (without --out)."""
    config = run / "config.json"
    if config.is_file():
        from .runlog import read_config

        return read_config(config)
    cell = run / "cell.json"
    if cell.is_file():
        try:
            return list(json.loads(cell.read_text(encoding="utf-8"))["argv"])
        except (ValueError, KeyError, TypeError):
            raise InputError(str(cell), "not a sweep cell file") from None
    return []


def rebuild(run: Path, world: Optional[str]) -> Callable[[], object]:
    """A function making the run's agent anew on ``world`` (None: the run's own), loaded as the
    module docstring says."""
    from hilp.agents.config import config_from_arguments
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.ilp_agent import ILPConfig
    from hilp.agents.sdrl import SDRLConfig

    from . import domain as registry
    from .sweep_config import train_parser
    from .train import TrainConfig, make_agent, read_checkpoint

    state, tensors = read_checkpoint(run)
    saved = state["config"]
    args = train_parser().parse_args(_without(run_settings(run), ("--rules", "--from", "--world", "--env", "--agent", "--seed", "--out")) + ["--out", str(run)])
    env, agent_name = saved["env"], saved["agent"]
    own = saved.get("world", saved.get("map"))
    target = own if world is None else world
    cls = registry.domain_class(env)
    prefix = env.replace("_", "-")
    cfg = TrainConfig(env=env, world=target, agent=agent_name, episodes=int(saved.get("episodes", 1)), seed=int(saved["seed"]),
                      option=str(saved.get("option", TrainConfig.option)))
    parts = (config_from_arguments(args, AgentConfig, ""), config_from_arguments(args, ILPConfig, "ilp"),
             config_from_arguments(args, SDRLConfig, "sdrl"), config_from_arguments(args, cls.Settings, prefix))
    same = str(target) == str(own)

    def make():
        agent = make_agent(cfg, parts[0], parts[1], None, parts[3], parts[2])
        if same:
            agent.load(tensors, state["agent"])
        else:
            agent.option.load_state_dict(tensors["option"])
            agent.q.load_state_dict(tensors["high"])
            agent.q.load_json(state["agent"]["q"])
            agent.table.load_json(state["agent"]["table"])
            if agent_name == "ilp" and "model" in state["agent"]:
                agent.model.load_json(state["agent"]["model"])
        return agent

    return make


def _without(argv: list, flags: tuple) -> list:
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        if a in flags:
            skip = True
            continue
        out.append(a)
    return out


def greedy_episode(agent, seed: int) -> dict:
    """One greedy episode of ``agent`` from a reset seeded with ``seed`` (the module docstring)."""
    d, c = agent.domain, agent.config
    agent.rng = np.random.default_rng(seed)
    state = d.reset(seed=seed)
    if not d.fixed_world:
        agent.known = frozenset()
    agent.initial = state
    goal = d.goal
    out = {"success": False, "env_steps": 0, "high_steps": 0, "return": 0.0}
    for _ in range(c.t_max):
        agent.known |= observed_properties(state, d.signature)
        offered = d.subgoals(state)
        if not offered:  # nothing the world can run from here: the episode ends
            break
        p = agent.choose(state, offered, 0.0)
        here = current_subgoal(state, d.signature)
        t = attempt(d, p, agent.option, c.trials, d.budget, agent.rng, learn=False).transition
        done = goal_holds(goal, t.next_state)
        agent.observe(t, agent.table.extrinsic(here, p) + (c.goal_bonus if done else 0.0), done)
        out["high_steps"] += 1
        out["env_steps"] += t.steps
        out["return"] += t.reward
        state = t.next_state
        if done:
            out["success"] = True
            break
        if d.truncated:
            break
    out["return"] = round(float(out["return"]), 3)
    return out


def evaluate(run, world: Optional[str], episodes: int, seed: int = 0, progress: Optional[Callable[[int], None]] = None) -> Evaluation:
    run = Path(run)
    make = rebuild(run, world)
    first = make()
    ev = Evaluation(str(run), f"{first.domain.name}:{first.domain.world}", seed)
    seeds = np.random.default_rng(seed).integers(2**31, size=episodes)
    for i, s in enumerate(seeds):
        agent = first if i == 0 else make()
        ev.episodes.append(greedy_episode(agent, int(s)))
        if progress:
            progress(i + 1)
    return ev


def table(evals: list) -> str:
    lines = ["| run | world | episodes | success rate | env steps (mean ± sd) | env steps, successful | high-level steps |",
             "|---|---|---|---|---|---|---|"]
    for e in evals:
        ok = e.mean("env_steps", True)
        lines.append(f"| {e.run} | {e.world} | {len(e.episodes)} | {e.success_rate:.2f} | {e.mean('env_steps'):,.0f} ± {e.sd('env_steps'):,.0f} | "
                     f"{'—' if ok is None else f'{ok:,.0f}'} | {e.mean('high_steps'):.1f} |")
    return "\n".join(lines) + "\n"

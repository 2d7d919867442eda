"""PPO options for robot navigation: ``achieve_obj(Y)``, reach circle Y (Section 4.3, Appendix D).

Two forms, one class (:class:`NavOption`):

- **goal-conditioned** (hilp's default, ``per_subgoal=False``): one PPO policy shared by every
  subgoal, reading ``env.goal_observation(Y)``: the 119-float observation and circle Y's bearing
  (cos, sin, body frame) and distance. What it learns driving to one circle serves every circle,
  on any layout (new maps have more circles, several of one colour).
- **per subgoal** (the paper's o_p, ``per_subgoal=True``): one PPO policy per circle id, reading
  the observation alone (lidar per colour, body sensors), as the paper's robot observes. On
  ``train`` each colour has one circle, so the colour lidar names the target; on a layout with two
  circles of a colour it cannot tell them apart, and ids beyond the training layout's have no policy.

Either way the option's initiation set is every state and it terminates when its subgoal holds
(β = 1 iff Y was visited on this step). It learns from the intrinsic reward of eq. (1): η (1 in
robot navigation) on the step that visits Y, the environment's reward otherwise (−0.01 a step;
10 if a side visit completes the whole task, which also ends the trial: the world stops there). A
trial that reaches T_s steps is truncated and bootstraps V(x'); a visit of Y is terminal.

Plugging in: a :class:`NavOption` is a :class:`hilp.agents.domain.Option`, so the subtask solver
runs it on the robot-navigation domain (:class:`hilp.agents.domains.robot_nav.RobotNavDomain`):
``solver.attempt(domain, subgoal, option, K, T_s, rng, learn=True)`` for K trials from the saved
world, every low-level step feeding the option's PPO buffer; :func:`trial` for one; and
:func:`train_goal_option` for pre-training on episodes of random reachable targets (below).
"""

from __future__ import annotations

import logging
import math
from collections import deque
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
import torch

from hilp.envs.robot_nav import labels

from .nav_config import NavOptionConfig, PPOConfig  # noqa: F401  (PPOConfig re-exported)
from .ppo import PPOAgent
from .runlog import LossMeans
from .solver import run_trial

log = logging.getLogger(__name__)
N_ACTIONS = 2


@dataclass(frozen=True)
class TrialResult:
    success: bool
    steps: int
    reward: float  # the environment's reward over the trial (not the intrinsic one)


def input_scale(env) -> np.ndarray:
    """Per-feature factors bringing the goal observation into about [-1, 1] (1 / its bound)."""
    space = env.goal_observation_space
    bound = np.maximum(np.abs(space.low), np.abs(space.high)).astype(np.float32)
    return 1.0 / np.where(bound > 0, bound, 1.0)


class NavOption:
    """PPO options over one robot-navigation layout (``env`` unwrapped or not), a :class:`hilp.agents.domain.Option`.

    ``deterministic`` makes :meth:`act` return the policy's mean when not exploring; by default it
    samples, so the K trials of a subtask from one saved state differ. ``seed`` fixes weights and
    action noise. Its input is the domain's option input (``env.goal_observation(Y)``); the
    per-subgoal form reads only the observation part of it.
    """

    reads_input = True
    epsilon = 0.0  # a PPO option explores by sampling its Gaussian policy, not by ε

    def __init__(self, env, config: NavOptionConfig = NavOptionConfig(), seed: int = 0, deterministic: bool = False):
        u = env.unwrapped
        self.config = config
        self.eta = config.eta
        self.deterministic = deterministic
        self.seed = seed
        scale = input_scale(u)
        self._obs_size = u.observation_space.shape[0]
        if config.per_subgoal:
            self.agents = {y: PPOAgent(self._obs_size, N_ACTIONS, config.ppo, seed + y, scale[: self._obs_size]) for y in range(1, u.n + 1)}
        else:
            self.agents = {0: PPOAgent(len(scale), N_ACTIONS, config.ppo, seed, scale)}
        for agent in self.agents.values():
            with torch.no_grad():
                agent.model.actor[-1].bias[0] = config.init_forward
        self.steps = 0
        self._current = next(iter(self.agents.values()))
        self._losses = LossMeans()

    def agent(self, target: int) -> PPOAgent:
        key = target if self.config.per_subgoal else 0
        if key not in self.agents:
            raise ValueError(f"no per-subgoal option for circle {target}: this option set has circles 1..{len(self.agents)}")
        return self.agents[key]

    def _input(self, x: np.ndarray) -> np.ndarray:
        return x[: self._obs_size] if self.config.per_subgoal else x

    # -- the Option protocol -------------------------------------------------------------------
    def begin(self, subgoal, x) -> bool:
        self._current = self.agent(subgoal.args[0].value)  # the shared policy serves any circle; per subgoal, only its own
        return True

    def act(self, x: np.ndarray, rng=None, explore: bool = False, epsilon=None) -> np.ndarray:
        return self._current.act(self._input(x), self.deterministic and not explore)

    def observe(self, x, a, r: float, x2, terminal: bool, truncated: bool, rng=None) -> None:
        stats = self._current.store(self._input(x), a, r, self._input(x2), terminal, truncated)
        if stats is not None:
            self._losses.add(stats)
        self.steps += 1

    def losses(self) -> dict:
        return self._losses.take()

    def remember(self, x, a, r: float, x2, terminal: bool) -> None:
        """On-policy PPO learns only from its own steps: hindsight copies are not kept."""

    # -- checkpoints -----------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Tensors and plain values only (``torch.load(..., weights_only=True)`` reads it back)."""
        return {"agents": {str(k): a.state_dict() for k, a in self.agents.items()}, "steps": self.steps, "per_subgoal": self.config.per_subgoal}

    def load_state_dict(self, d: dict) -> None:
        if bool(d["per_subgoal"]) != self.config.per_subgoal or set(d["agents"]) != {str(k) for k in self.agents}:
            raise ValueError(f"checkpoint holds options {sorted(d['agents'])} (per_subgoal={d['per_subgoal']}), this set {sorted(self.agents)} (per_subgoal={self.config.per_subgoal})")
        for k, a in self.agents.items():
            a.load_state_dict(d["agents"][str(k)])
        self.steps = int(d["steps"])


def trial(option: NavOption, domain, target: int, rng: np.random.Generator, learn: bool = True) -> TrialResult:
    """One trial of at most T_s steps toward circle ``target`` from wherever the world is
    (:func:`hilp.agents.solver.run_trial`); with ``learn`` every step goes to PPO with eq. (1)'s reward."""
    t = run_trial(domain, labels.subgoal(target), option, option.config.budget, rng, learn=learn)
    return TrialResult(t.success, t.steps, t.reward)


# -- pre-training on random targets -----------------------------------------------------------------


def reachable_targets(env) -> list:
    """Circles a trial could visit now: their ordering constraint holds, the robot is not inside."""
    u = env.unwrapped
    inside = u.sensors.distances(u.body.x, u.body.y) < u.layout.circle_radius
    return [i + 1 for i, colour in enumerate(u.layout.circles) if not inside[i] and u.layout.counts(colour, u.visited_colours)]


class Curriculum:
    """Near starts for training trials: the robot put at rest within ``reach`` metres of the target,
    ``reach`` widening as near trials succeed, until it passes ``near_end`` and the curriculum stops."""

    def __init__(self, config: NavOptionConfig):
        self.config = config
        self.reach = config.near_start
        self.recent: deque = deque(maxlen=config.near_window)

    @property
    def active(self) -> bool:
        return self.config.curriculum and self.reach < self.config.near_end

    def place_near(self, env, target: int, rng: np.random.Generator) -> bool:
        """Teleport the robot near ``target``; False when no spot inside the arena was drawn."""
        u = env.unwrapped
        cx, cy = u.placement.centres[target - 1]
        margin = 2 * u.params.radius
        for _ in range(20):
            d = rng.uniform(u.layout.circle_radius + 0.1, max(self.reach, u.layout.circle_radius + 0.2))
            phi = rng.uniform(-math.pi, math.pi)
            x, y = cx + d * math.cos(phi), cy + d * math.sin(phi)
            if margin < x < u.layout.width - margin and margin < y < u.layout.height - margin:
                u.teleport(x, y, rng.uniform(-math.pi, math.pi))
                return True
        return False

    def record(self, success: bool) -> None:
        self.recent.append(success)
        c = self.config
        if len(self.recent) == c.near_window and np.mean(self.recent) >= c.near_rate:
            self.reach += c.near_step
            self.recent.clear()
            log.info("curriculum: near starts now within %.1f m", self.reach)


def train_goal_option(option: NavOption, domain, steps: int, *, callback: Optional[Callable[[int, dict], bool]] = None, every: int = 10000, seed: int = 0) -> dict:
    """Train ``option`` for about ``steps`` low-level steps on episodes of random targets.

    An episode resets the env (seeded from ``seed``), then drives to up to ``chain`` targets in turn,
    each drawn uniformly among :func:`reachable_targets` (so yellow only once red was visited), each
    a trial of at most T_s steps learning from eq. (1); a failed trial or a solved task resets.
    While the :class:`Curriculum` runs, a trial starts near its target with chance ``near_prob``.
    ``callback(steps_done, stats)`` runs about every ``every`` steps; returning True stops early.
    Returns the running statistics (trials, successes, curriculum reach). ``domain`` is the
    :class:`~hilp.agents.domains.robot_nav.RobotNavDomain` whose env the option drives.
    """
    u = domain.u
    c = option.config
    rng = np.random.default_rng(seed)
    curriculum = Curriculum(c)
    stats = {"steps": 0, "trials": 0, "successes": 0, "episodes": 0, "reach": curriculum.reach}
    next_report = every
    u.reset(seed=int(rng.integers(2**31)))
    chained = 0
    while stats["steps"] < steps:
        targets = reachable_targets(u)
        if not targets or chained >= c.chain:
            u.reset(seed=int(rng.integers(2**31)))
            stats["episodes"] += 1
            chained = 0
            continue
        target = int(rng.choice(targets))
        near = curriculum.active and rng.random() < c.near_prob and curriculum.place_near(u, target, rng)
        res = trial(option, domain, target, rng, learn=True)
        if near:
            curriculum.record(res.success)
        stats["steps"] += res.steps
        stats["trials"] += 1
        stats["successes"] += int(res.success)
        stats["reach"] = curriculum.reach if curriculum.active else float("inf")
        chained += 1
        if not res.success or u.solved:
            chained = c.chain  # reset before the next trial
        if callback is not None and stats["steps"] >= next_report:
            next_report += every
            if callback(stats["steps"], dict(stats)):
                break
    return stats


def evaluate(option: NavOption, domain, episodes: int, *, seed: int = 10_000, chain: int = 2, deterministic: bool = True) -> dict:
    """Success of trials from natural states: per episode, a reset (seed + i), then up to ``chain``
    targets in turn (random among the reachable ones, from a seeded generator), no learning.

    Returns ``success`` over all trials, ``success_connect`` over those whose pair (here, target)
    has ``connect`` (the oracle arrives within T_s), their counts, and the mean steps of successes.
    """
    u = domain.u
    rng = np.random.default_rng(seed)
    keep = option.deterministic
    option.deterministic = deterministic
    ok = ok_c = n = n_c = 0
    steps = []
    try:
        for i in range(episodes):
            u.reset(seed=seed + i)
            for _ in range(chain):
                targets = reachable_targets(u)
                if not targets:
                    break
                target = int(rng.choice(targets))
                connected = (labels.place_name(u.at), target) in u.connected()
                res = trial(option, domain, target, rng, learn=False)
                n += 1
                n_c += connected
                ok += res.success
                ok_c += res.success and connected
                if res.success:
                    steps.append(res.steps)
                if not res.success or u.solved:
                    break
    finally:
        option.deterministic = keep
    return {"success": ok / max(n, 1), "success_connect": ok_c / max(n_c, 1), "trials": n, "trials_connect": n_c,
            "mean_steps": float(np.mean(steps)) if steps else float("nan")}


def save(option: NavOption, path) -> None:
    torch.save(option.state_dict(), path)


def load(option: NavOption, path) -> NavOption:
    option.load_state_dict(torch.load(path, weights_only=True))
    return option

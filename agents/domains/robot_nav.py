"""The robot-navigation domain: ``hilp/RobotNav-v0`` as the rest of hilp sees it (Section 5.2, Appendix D).

A world is a layout (``train``, ``test1``, ``test2`` or a layout JSON file, ``docs/robot_nav.md``).
Subgoals are ``achieve_obj(Y)``, one per circle; the episode's goal is the set of ``visited_*``
event atoms (every one must hold). A trial ends when the robot *visits* circle Y (enters it with Y's
ordering constraint met), or when a side visit completes the whole task (the world stops there),
or when it enters Y while Y's ordering constraint does not hold (no visit: *blocked*, and the
solver runs no further trial from that world — the cheap failure path, the same for every agent
and for the oracle), or when it stalls (``stall_steps`` steps without getting ``stall_gain`` metres
closer to Y than it has been; off by default: it cut the untrained option's lucky early successes
and slowed its learning, ``docs/train.md``), or at T_s steps. The option is the shared goal-conditioned PPO option
(:class:`hilp.agents.nav_options.NavOption`, η = 1 of eq. (1), Appendix D) over
``env.goal_observation(Y)``; its settings (:class:`NavOptionConfig`) are the domain's, T_s among
them, which is also the ``connect`` threshold the env is made with. ``pretrain`` runs
:func:`hilp.agents.nav_options.train_goal_option` before the first episode. The high level ignores
no event (the ``visited_*`` events are the task's ordering constraints).
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Optional

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers the environments)
from hilp.envs.robot_nav import labels
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom

from ..domain import Step, SubgoalOffer, TrialLog
from ..nav_config import NavOptionConfig

BUILTIN_LAYOUTS = ("train", "test1", "test2")


class NavOracle:
    """The route-following oracle (:class:`hilp.envs.robot_nav.oracle.Oracle`) as a :class:`Policy`."""

    reads_input = False

    def __init__(self, env):
        from hilp.envs.robot_nav.oracle import Oracle

        self.env = env.unwrapped
        self.oracle = Oracle()
        self.target = 0

    def begin(self, subgoal: Atom, x) -> bool:
        self.target = labels.target_of(subgoal, self.env.n)
        self.oracle.start(self.env, self.target)
        return True

    def act(self, x, rng, explore: bool, epsilon):
        return self.oracle.act(self.env, self.target)


class RobotNavDomain:
    """The robot-navigation environment as the hierarchy sees it (see the module docstring)."""

    name = "robot_nav"
    env_id = "hilp/RobotNav-v0"
    Settings = NavOptionConfig
    worlds = BUILTIN_LAYOUTS
    default_world = "train"
    world_help = f"robot_nav layout: a built-in name ({', '.join(BUILTIN_LAYOUTS)}) or a layout JSON file (docs/robot_nav.md)"
    ignore = ()
    fixed_world = False  # circles are placed anew every episode

    def __init__(self, world: str = "train", settings: Optional[NavOptionConfig] = None):
        self.settings = settings or NavOptionConfig()
        self.budget = int(self.settings.budget)
        self.doubted_trials = int(self.settings.doubted_trials)
        self.env = gym.make(self.env_id, **self.env_kwargs(world, self.settings))
        self.u = self.env.unwrapped
        self.world = self.u.layout.name
        self.signature = Signature.from_file(self.rules_dir() / "signature.lp")
        self.record_budget = self.budget
        self.record_subgoals = 5 * self.u.n
        self._offer = SubgoalOffer(self.signature, lambda g: isinstance(g.args[0].value, int))
        self._target = 0

    @classmethod
    def rules_dir(cls) -> Path:
        return Path(str(resources.files("hilp.rules").joinpath("robot_nav")))

    @classmethod
    def env_kwargs(cls, world: str, settings: Optional[NavOptionConfig] = None) -> dict:
        """The layout, and T_s as the env's ``connect`` threshold."""
        return {"layout": world, "option_budget": (settings or NavOptionConfig()).budget}

    # -- labelling -------------------------------------------------------------------------------
    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        return frozenset(self.u.symbolic_state())

    def state(self) -> frozenset:
        return frozenset(self.u.symbolic_state())

    @property
    def goal(self) -> frozenset:
        return frozenset(self.u.goal)

    @property
    def truncated(self) -> bool:
        return False  # no episode limit of its own: T_max high-level steps bound an episode

    @property
    def solved(self) -> bool:
        return self.u.solved

    def subgoals(self, state: frozenset, known: frozenset = frozenset()) -> list:
        """``achieve_obj(Y)`` of the circles named in the state, cached: never ``start``, which no
        option reaches, nor the circle the robot stands in — re-entering it changes no atom (its
        visit is counted already), so it is a subtask of no use that costs about 100 steps."""
        return [g for g in self._offer(state, known) if g not in state]

    def save(self):
        return self.u.snapshot()

    def restore(self, saved) -> None:
        self.u.restore(saved)

    # -- one trial -------------------------------------------------------------------------------
    def begin(self, subgoal: Atom) -> None:
        self._target = labels.target_of(subgoal, self.u.n)
        self._best, self._since = (self._distance() if self.settings.stall_steps > 0 else 0.0), 0

    def _constraint_holds(self) -> bool:
        lay = self.u.layout
        return lay.counts(lay.circles[self._target - 1], self.u.visited_colours)

    def _distance(self) -> float:
        cx, cy = self.u.placement.centres[self._target - 1]
        return math.hypot(cx - self.u.body.x, cy - self.u.body.y)

    def option_input(self, subgoal: Atom) -> np.ndarray:
        return self.u.goal_observation(self._target)

    def step(self, action) -> Step:
        r, terminated, visit = self.u.advance(action)
        success = visit == self._target
        stalled = False
        if self.settings.stall_steps > 0:
            d = self._distance()
            if d < self._best - self.settings.stall_gain:
                self._best, self._since = d, 0
            else:
                self._since += 1
            stalled = self._since >= self.settings.stall_steps
        blocked = not success and self.u.inside(self._target) and not self._constraint_holds()
        return Step(r, success or terminated or stalled or blocked, success, blocked)

    def relabel(self, option, trial: TrialLog) -> None:
        """No hindsight: the PPO option learns on-policy."""

    # -- the low level ---------------------------------------------------------------------------
    def oracle(self) -> NavOracle:
        return NavOracle(self.env)

    def make_option(self, config, seed: int):
        """The shared goal-conditioned PPO option (``config``, the DQN settings, is not used)."""
        from hilp.agents.nav_options import NavOption

        return NavOption(self.env, self.settings, seed)

    def pretrain(self, option, steps: int, seed: int, progress=None) -> int:
        """Pre-train the option on random reachable targets; returns the low-level steps taken."""
        if steps <= 0:
            return 0
        from hilp.agents.nav_options import train_goal_option

        def report(done: int, stats: dict) -> bool:
            if progress is not None:
                progress(done)
            return False

        return int(train_goal_option(option, self, steps, seed=seed, callback=report, every=2000)["steps"])

    # -- hilp record and hilp render -------------------------------------------------------------
    def explore(self, rng: np.random.Generator) -> Atom:
        """A circle other than the current place, uniformly."""
        choices = [i for i in range(1, self.u.n + 1) if i != self.u.at]
        return labels.subgoal(int(rng.choice(choices)))

    @classmethod
    def render_png(cls, world: str, path: str, seed: int = 0) -> None:
        from hilp.envs.robot_nav.render import render_png

        render_png(world, path, seed=seed)

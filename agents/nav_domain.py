"""The robot-navigation domain as the hierarchy sees it: symbolic states, subgoals, attempts.

The counterpart of :class:`hilp.agents.room.RoomDomain` for ``hilp/RobotNav-v0`` (Section 5.2,
Appendix D). Subgoals are ``achieve_obj(Y)``, one per circle; the episode's goal is the set of
``visited_*`` event atoms in ``info["goal"]`` (:attr:`goal`, a frozenset: every atom must hold).
Attempts are those of :class:`hilp.agents.nav_options.LearningSubtasks` — K trials from the saved
world, every low-level step feeding the PPO option with eq. (1)'s reward (η = 1, Appendix D; the
option's own :class:`NavOptionConfig`, not the room DQN's η). The option is the shared
goal-conditioned PPO option (:class:`NavOption`); ``pretrain`` low-level steps of
:func:`train_goal_option` may be run before the first episode, and they count in ``env_steps``.
The high level ignores no event (the ``visited_*`` events are the task's ordering constraints).
"""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers the environments)
from hilp.logic.plan import offered_subgoals
from hilp.logic.resources import shipped
from hilp.logic.signature import Signature

from .nav_options import LearningSubtasks, NavOption, NavOptionConfig, train_goal_option
from .room import Attempt


class _Subtasks(LearningSubtasks):
    """LearningSubtasks that keeps the last trial's environment return (R(p, p') of eq. 2)."""

    last_reward = 0.0

    def trial(self, target: int, policy) -> tuple:
        steps, reward, success = super().trial(target, policy)
        self.last_reward = reward
        return steps, reward, success


class RobotNavDomain:
    name = "robot_nav"
    ignore = ()

    def __init__(self, layout: str = "train", option: NavOptionConfig = NavOptionConfig(), pretrain: int = 0):
        self.env = gym.make("hilp/RobotNav-v0", layout=layout)
        self.u = self.env.unwrapped
        self.layout = layout
        self.signature = Signature.from_file(shipped("robot_nav", "signature.lp"))
        self.option_config = option
        self.pretrain = int(pretrain)
        self._offered: dict = {}

    def make_option(self, config, seed: int):
        """The shared goal-conditioned PPO option (``config``, the room DQN's settings, is unused)."""
        return NavOption(self.env, self.option_config, seed)

    def prepare(self, option, seed: int) -> int:
        """Pre-train the option on random reachable targets; returns the low-level steps taken."""
        if self.pretrain <= 0:
            return 0
        stats = train_goal_option(option, self.env, self.pretrain, seed=seed)
        return int(stats["steps"])

    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        return frozenset(self.u.symbolic_state())

    @property
    def goal(self) -> frozenset:
        return frozenset(self.u.goal)

    def offered(self, state: frozenset, known: frozenset = frozenset()) -> list:
        key = (state, known)
        out = self._offered.get(key)
        if out is None:
            if len(self._offered) > 100000:
                self._offered.clear()
            subs = offered_subgoals(state, self.signature, known)  # circles named in the state, and 'start'
            out = self._offered[key] = [g for g in subs if isinstance(g.args[0].value, int)]
        return list(out)

    def attempt(self, subgoal, option, trials: int, rng: np.random.Generator, eta: float, learn: bool = True, epsilon=None) -> Attempt:
        subs = _Subtasks(self.env, trials=trials, learn=learn)
        out = subs.attempt(subgoal, option)
        t = out.transition
        t = replace(t, state=frozenset(t.state), next_state=frozenset(t.next_state), env=f"robot_nav:{self.layout}")
        outcomes = (False,) * (out.trials - 1) + (bool(t.success),)
        return Attempt(t, outcomes, subs.last_reward if t.success else 0.0, bool(out.terminated))

"""Options on the robot-navigation env: ``achieve_obj(Y)`` run as the paper's subtasks (Algorithm 1).

An attempt saves the world, then runs up to K trials of the low-level policy from that saved state,
each for at most T_s steps (the option's budget, the same T_s that ``connect`` is defined by). A
trial ends when the robot *visits* circle Y (enters it with Y's ordering constraint met) or when the
budget runs out. When no trial succeeds the world is restored: S' = S, as the rule-file contract
has it for failures. Steps and reward count every trial.

A policy is any object with ``start(env, target)`` and ``act(env, target) -> action``, e.g.
:class:`hilp.envs.robot_nav.oracle.Oracle`; a learned option reads ``env.goal_observation(target)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Union

from hilp.logic.terms import Atom
from hilp.logic.transitions import Transition

from . import labels


@dataclass(frozen=True)
class Outcome:
    """One attempt: the transition, and whether the episode's goal was reached on it."""

    transition: Transition
    terminated: bool
    trials: int


class Subtasks:
    """The high-level view of a :class:`~hilp.envs.robot_nav.env.RobotNavEnv` (unwrapped)."""

    def __init__(self, env, *, trials: int = 10, budget: Optional[int] = None):
        self.env = env.unwrapped
        if trials < 1:
            raise ValueError(f"trials must be at least 1, got {trials}")
        self.trials = trials
        self.budget = self.env.option_budget if budget is None else int(budget)

    def subgoals(self) -> list:
        """Every ``achieve_obj(Y)``, Y a circle of the layout."""
        return [labels.subgoal(i) for i in range(1, self.env.n + 1)]

    def state(self) -> frozenset:
        return self.env.symbolic_state()

    def attempt(self, subgoal: Union[Atom, int], policy, *, record_as_failure: bool = False) -> Outcome:
        """Run the option for ``subgoal``; ``record_as_failure`` turns a success into a failure (noise)."""
        env = self.env
        target = labels.target_of(subgoal, env.n)
        goal_atom = labels.subgoal(target)
        saved = env.snapshot()
        before = env.symbolic_state()
        steps, reward, success, trial = 0, 0.0, False, 0
        for trial in range(1, self.trials + 1):
            if trial > 1:
                env.restore(saved)
            used, got, success = self.trial(target, policy)
            steps += used
            reward += got
            if success:
                break
        if success and record_as_failure:
            success = False
        if not success:
            env.restore(saved)
            return Outcome(Transition(before, goal_atom, before, False, reward, steps), False, trial)
        after = env.symbolic_state()
        return Outcome(Transition(before, goal_atom, after, True, reward, steps), env.solved, trial)

    def trial(self, target: int, policy) -> tuple:
        """One trial toward circle ``target`` from the current world: (steps, reward, success).

        The override point for options that run their own loop (a learning option, say).
        """
        env = self.env
        policy.start(env, target)
        reward = 0.0
        for used in range(1, self.budget + 1):
            r, terminated, visit = env.advance(policy.act(env, target))
            reward += r
            if visit == target:
                return used, reward, True
            if terminated:  # the goal was completed by a side visit: the option cannot go on
                return used, reward, False
        return self.budget, reward, False

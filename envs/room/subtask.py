"""The subtask interface: run the option for ``reach_room(Y)`` K times and record the transition.

This is line 9 of the paper's Algorithm 1. Every trial starts from the same saved world state
(:meth:`RoomEnv.get_state`); an option ends as soon as the robot leaves its room — successful iff
it entered Y, so a subgoal is one corridor away, as the paper's ``Connect`` rule has it — or when
the policy gives up (returns None), or at the step budget. The first successful trial is kept; when
none succeeds the world is restored, so ``next_state`` equals ``state``.

Trials drive the unwrapped environment, so they do not count against a ``TimeLimit`` wrapper.

A low-level policy is a callable ``policy(obs, goal_room) -> action | None``; if it has a method
``begin(env, goal_room)``, that is called at the start of every trial.
"""

from __future__ import annotations

from typing import Callable, Optional, Union

import numpy as np

from hilp.logic.terms import Atom, atom
from hilp.logic.transitions import Transition

Policy = Callable[[np.ndarray, int], Optional[int]]

DEFAULT_BUDGET = 100
"""Low-level steps one trial may take (crossing a room and a corridor takes at most 6)."""


def goal_room(subgoal: Union[Atom, int]) -> int:
    """The room of a ``reach_room(Y)`` atom (or the room number itself)."""
    if isinstance(subgoal, Atom):
        if subgoal.pred != "reach_room" or subgoal.arity != 1 or not isinstance(subgoal.args[0].value, int):
            raise ValueError(f"a room subgoal is reach_room(Y) with Y a room number, got {subgoal}")
        return subgoal.args[0].value
    return int(subgoal)


def run_trial(env, room: int, policy: Policy, budget: int = DEFAULT_BUDGET) -> tuple:
    """One trial of the option towards ``room`` from the current state: (success, steps, reward)."""
    u = env.unwrapped
    start = u.room
    if hasattr(policy, "begin"):
        policy.begin(u, room)
    obs = u.observation()
    steps, reward = 0, 0.0
    while steps < budget:
        action = policy(obs, room)
        if action is None:
            break
        obs, r, _, _, _ = u.step(action)
        steps += 1
        reward += r
        if u.room != start:
            return u.room == room, steps, reward
    return False, steps, reward


def run_subtask(
    env,
    subgoal: Union[Atom, int],
    policy: Policy,
    *,
    trials: int = 1,
    budget: int = DEFAULT_BUDGET,
    noise: float = 0.0,
    rng: Optional[np.random.Generator] = None,
) -> Transition:
    """Attempt ``subgoal`` up to ``trials`` times from the current state; the transition record.

    ``steps`` and ``reward`` add up every low-level step of every trial. With ``noise`` > 0 a
    would-be success is turned into a failure (world restored) with that probability, drawn from
    ``rng``, as an immature option fails in the paper.
    """
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    if noise and rng is None:
        raise ValueError("noise needs a seeded rng")
    u = env.unwrapped
    room = goal_room(subgoal)
    saved = u.get_state()
    state = u.symbolic_state()
    steps, reward, success = 0, 0.0, False
    for k in range(trials):
        if k:
            u.set_state(saved)
        success, n, r = run_trial(u, room, policy, budget)
        steps += n
        reward += r
        if success:
            break
    if success and noise and rng.random() < noise:
        success = False
    if success:
        next_state = u.symbolic_state()
    else:
        u.set_state(saved)
        next_state = state
    total = int(reward) if float(reward).is_integer() else reward
    return Transition(state, atom("reach_room", room), next_state, success, total, steps)

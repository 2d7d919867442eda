"""The subtask solver: one trial of a policy, and K trials from one saved world (Algorithm 1, line 9).

Every domain, every agent and ``hilp record``'s oracle runs go through these two functions:

- :func:`run_trial` — one trial toward a subgoal from wherever the world is: the policy acts, the
  domain steps, until the domain says the option terminated (:attr:`Step.ended`: its subgoal holds
  or it cannot go on), the policy gives up (an action of None, or ``begin`` refusing the start
  state), ``budget`` steps are spent, or the world's own episode limit is (:attr:`Domain.truncated`:
  MiniGrid's ``max_steps``). With ``learn`` every step goes to the option with the intrinsic
  reward of eq. (1) — η on the step its subgoal holds, the environment's reward otherwise, plus the
  domain's shaping term (:attr:`Step.shaping`, 0 but on MiniGrid) — terminal when the option
  terminated, truncated at the budget or the episode's limit; after a failed learning trial the
  domain's hindsight hook (:meth:`Domain.relabel`) may store it relabelled.
- :func:`attempt` — up to K trials from one saved world (:meth:`Domain.save`), the world restored
  before each retry (none after a trial the domain calls blocked: it reached the subgoal's object
  where the subgoal cannot hold, as a locked door, and a retry from the same world would meet the
  same), and none once the episode's limit is spent (an attempt that fails so is
  :attr:`Attempt.cut`: the limit, not the subgoal, ended it); the first success is kept, and when
  none succeeds the world is restored, so the transition's next state is its state (the rule-file
  contract's failures). ``epsilon(k, K)``
  gives the option's ε in trial k; every trial's outcome is in :attr:`Attempt.trials`. With
  ``noise`` > 0 a would-be success is recorded as a failure (world restored) with that probability,
  drawn from ``rng``, as an immature option fails in the paper (``hilp record --noise``).

Steps and reward of an attempt add up every low-level step of every trial. Trials drive the
unwrapped environment, so they do not count against a ``TimeLimit`` wrapper. No torch here.
"""

from __future__ import annotations

from typing import Callable, NamedTuple, Optional

import numpy as np

from hilp.logic.terms import Atom
from hilp.logic.transitions import Transition

from .domain import Domain, Policy, TrialLog


class Trial(NamedTuple):
    """One trial: whether the subgoal was achieved, the low-level steps and the environment's reward."""

    success: bool
    steps: int
    reward: float
    epsilon: Optional[float] = None  # the option's ε the solver asked for (None: the option's own)
    blocked: bool = False  # it ended where the domain says the subgoal cannot hold (Step.blocked)


class Attempt(NamedTuple):
    """K trials of one subtask: the transition, each trial, the successful trial's return."""

    transition: Transition
    trials: tuple  # Trial per trial run, in order; only the last can be a success
    success_reward: float  # environment return of the successful trial (0.0 when none succeeded)
    goal_reached: bool  # the attempt succeeded and the env's task is done
    cut: bool = False  # it failed as the episode's limit ran out (Domain.truncated): no outcome of the subgoal

    @property
    def outcomes(self) -> tuple:
        """One bool per trial."""
        return tuple(t.success for t in self.trials)


def run_trial(domain: Domain, subgoal: Atom, policy: Policy, budget: int, rng: np.random.Generator, *, learn: bool = False, epsilon: Optional[float] = None) -> Trial:
    """One trial of ``policy`` toward ``subgoal`` from the current world (see the module docstring)."""
    domain.begin(subgoal)
    reads = policy.reads_input
    x = domain.option_input(subgoal) if reads else None
    if not policy.begin(subgoal, x):
        return Trial(False, 0, 0.0, epsilon)
    steps, ret, success, blocked = 0, 0.0, False, False
    actions: list = []
    while steps < budget:
        a = policy.act(x, rng, learn, epsilon)
        if a is None:
            break
        step = domain.step(a)
        steps += step.frames
        ret += step.reward
        x2 = domain.option_input(subgoal) if reads else None
        spent = domain.truncated  # the episode's steps are spent: a flat agent would stop here too
        if learn:
            policy.observe(x, a, policy.eta if step.success else step.reward + step.shaping, x2, step.ended, (steps >= budget or spent) and not step.ended, rng)
            actions.append(a)
        if step.ended:
            success, blocked = step.success, step.blocked
            break
        if spent:
            break
        x = x2
    if learn and not success:
        domain.relabel(policy, TrialLog(subgoal, actions, success))
    return Trial(success, steps, ret, epsilon, blocked)


def attempt(
    domain: Domain,
    subgoal: Atom,
    policy: Policy,
    trials: int,
    budget: int,
    rng: np.random.Generator,
    *,
    learn: bool = False,
    epsilon: Optional[Callable[[int, int], float]] = None,
    noise: float = 0.0,
) -> Attempt:
    """Up to ``trials`` trials of ``policy`` for ``subgoal`` from the current world (the module docstring)."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    saved = domain.save()
    state = domain.state()
    steps, reward, done = 0, 0.0, []
    for k in range(trials):
        if k:
            domain.restore(saved)
        trial = run_trial(domain, subgoal, policy, budget, rng, learn=learn, epsilon=None if epsilon is None else epsilon(k, trials))
        steps += trial.steps
        reward += trial.reward
        done.append(trial)
        if trial.success or trial.blocked or domain.truncated:
            break
    success = done[-1].success
    if success and noise and rng.random() < noise:
        success = False
    if success:
        next_state = domain.state()
    else:
        domain.restore(saved)
        next_state = state
    total = int(reward) if float(reward).is_integer() else reward
    t = Transition(state, subgoal, next_state, success, total, steps, env=f"{domain.name}:{domain.world}")
    return Attempt(t, tuple(done), done[-1].reward if success else 0.0, bool(success and domain.solved), bool(not done[-1].success and domain.truncated))

"""The hierarchy every agent shares: a high-level Q-learner choosing subgoals, a learned option
solving them through the subtask solver, the subtask table giving eq. (2)'s extrinsic reward.

:meth:`Hierarchy.real_episode` is the real-episode branch of Algorithm 1 (lines 4–17, 23–25): reset,
label, choose p ε-greedily among the subgoals on offer, attempt it K times, update t and n,
compute r_e, move to ŝ' (ŝ itself when every trial failed), update Q. An agent with a transition
model (``ilp``) leaves out of t and n the attempts its rules say will fail and that do fail
(:meth:`Hierarchy.expects`), and out of the option's training those whose failure its rules
explain by the events of the state (:meth:`Hierarchy.learns`). The episode ends when the
domain's goal (a set of atoms, e.g. ``{reach_room(16)}``) holds or after ``t_max``
high-level steps. Reaching the goal adds ``goal_bonus`` to that step's r_e (the paper gives 10 for
finishing the robot-navigation task, Appendix D; hilp does the same in every domain).

The agents differ in what they add around it: ``hdqn`` nothing (:mod:`.hdqn`), ``ilp`` a learned
rule model and model episodes (:mod:`.ilp_agent`), ``sdrl`` a planner over remembered transitions
(:mod:`.sdrl`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Optional

import numpy as np

from hilp.logic.contract import observed_properties
from hilp.logic.transitions import Transition, current_subgoal

from .high_level import HighLevelConfig, epsilon_at, make_high_level
from .options import OptionConfig
from .solver import attempt
from .subtasks import RewardConfig, SubtaskTable


@dataclass(frozen=True)
class AgentConfig:
    trials: int = 10  # K: trials of one subtask from the same start state (Algorithm 1, line 9)
    t_max: int = 40  # T_max: high-level steps in one episode
    goal_bonus: float = 10.0  # extra extrinsic reward on the step that reaches the episode's goal
    pretrain: int = 0  # low-level steps of pre-training the option before the first episode, where the domain offers it (robot_nav); counted in env_steps
    option: OptionConfig = field(default_factory=OptionConfig)  # options (DQN; domains with options of their own ignore it)
    high: HighLevelConfig = field(default_factory=HighLevelConfig)  # high level (tabular Q or DQN)
    reward: RewardConfig = field(default_factory=RewardConfig)  # extrinsic reward, eq. (2)


@dataclass
class EpisodeResult:
    """What one episode did, for the metrics row."""

    model: bool
    success: bool
    ret: float
    high_steps: int
    env_steps: int
    epsilon: float
    transitions: list = field(default_factory=list)


def goal_holds(goal: frozenset, state: frozenset) -> bool:
    """The episode's goal, a set of atoms, holds in ``state``: every atom of it does."""
    return goal <= state


class Hierarchy:
    """Options + subtask table + tabular Q, with the real-episode loop."""

    name = "hierarchy"

    def __init__(self, domain, config: AgentConfig = AgentConfig(), seed: int = 0):
        self.domain = domain
        self.config = config
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.option = domain.make_option(config.option, seed)
        self.q = make_high_level(domain.signature, config.high, domain.ignore, seed)
        self.table = SubtaskTable(config.reward)
        self.known: frozenset = frozenset()  # every property observed on this map so far
        self.initial: Optional[frozenset] = None  # the labelled start state of a real episode
        self.reached: set = set()  # subgoal atoms reached in real episodes
        self.real_episodes = 0
        self.env_steps = 0
        self.progress: Optional[Callable[[int], None]] = None  # called with the env steps so far, during episodes and pre-training

    def epsilon(self, episodes: int) -> float:
        return epsilon_at(self.config.high, self.real_episodes, episodes)

    def episode(self, episodes: int) -> list:
        """One real episode (and whatever the agent adds around it): a list of EpisodeResult."""
        return [self.real_episode(episodes)]

    def choose(self, state: frozenset, offered: list, epsilon: float):
        return self.q.act(state, offered, epsilon, self.rng)

    def real_episode(self, episodes: int) -> EpisodeResult:
        d, c = self.domain, self.config
        eps = self.epsilon(episodes)
        if self.real_episodes == 0:
            self.env_steps += d.pretrain(self.option, c.pretrain, self.seed, self._report)  # pre-training steps count too
        state = d.reset(seed=int(self.rng.integers(2**31)))
        if not d.fixed_world:
            self.known = frozenset()  # a world drawn anew: nothing seen before holds
        self.initial = state
        self.reached.add(current_subgoal(state, d.signature))
        goal = d.goal
        out = EpisodeResult(False, False, 0.0, 0, 0, eps)
        for _ in range(c.t_max):
            self.known |= observed_properties(state, d.signature)
            offered = d.subgoals(state)
            if not offered:  # nothing the world can run from here (all it has seen is in hand, say): the episode ends
                break
            p = self.choose(state, offered, eps)
            here = current_subgoal(state, d.signature)
            expect = self.expects(state, p)
            att = attempt(d, p, self.option, self.trials_for(here, p, expect), d.budget, self.rng, learn=self.learns(state, p), epsilon=self.trial_epsilon)
            t = att.transition
            if expect is False and not t.success:  # a failure the rules foresaw: no evidence about the option
                r = min(self.table.extrinsic(here, p), -c.reward.xi0)
            else:
                self.table.record(here, p, att.outcomes, att.success_reward)
                r = self.table.extrinsic(here, p)
            done = goal_holds(goal, t.next_state)
            r += c.goal_bonus if done else 0.0
            self.observe(t, r, done)
            self.q.update(state, p, r, t.next_state, [] if done else d.subgoals(t.next_state), done)
            out.transitions.append(replace(t, episode=self.real_episodes))
            out.high_steps += 1
            out.env_steps += t.steps
            self._report(out.env_steps)
            out.ret += t.reward
            state = t.next_state
            self.reached.add(current_subgoal(state, d.signature))
            if done:
                out.success = True
                break
            if d.truncated:
                break
        self.known |= observed_properties(state, d.signature)
        self.env_steps += out.env_steps
        self.real_episodes += 1
        return out

    def _report(self, steps: int) -> None:
        if self.progress is not None:
            self.progress(self.env_steps + steps)

    def losses(self) -> dict:
        """The option's and the high level's loss statistics since the last call (``losses/`` names)."""
        return {**self.option.losses(), **self.q.losses()}

    def trials_for(self, here, subgoal, expect: Optional[bool]) -> int:
        """K, or the domain's ``doubted_trials`` (when not 0) for an attempt the agent doubts: its
        transition model says it will fail (``expect`` False), or the subtask (here, subgoal) is
        unlearnable by eq. (2) — more than N attempts — and none of its recent trials succeeded.
        The same rule for every agent (those without a model doubt only the second way); a
        doubted subtask that succeeds again gets its K trials back."""
        k, trials = self.domain.doubted_trials, self.config.trials
        if not k:
            return trials
        s = self.table.get(here, subgoal)
        if expect is False or (s.n > self.config.reward.max_tries and s.t == 0.0):
            return min(k, trials)
        return trials

    def trial_epsilon(self, k: int, trials: int) -> float:
        """The option's ε in trial k of K: its own schedule, rising to k/K as trials keep failing,
        so an attempt exploits what the option knows first and explores when that does not work."""
        return max(self.option.epsilon, k / trials)

    def expects(self, state: frozenset, subgoal) -> Optional[bool]:
        """What the agent's transition model says of attempting ``subgoal`` in ``state``: True
        (achievable), False (it will fail), None (no model: every agent but ``ilp``).

        An attempt the model says will fail, and that fails, is kept out of the subtask table and
        earns at most −ξ0, as a predicted failure does in a model episode (the paper's Algorithm 1
        counts every attempt; docs/train.md says why hilp departs from it)."""
        return None

    def learns(self, state: frozenset, subgoal) -> bool:
        """Whether the option trains on the trials of attempting ``subgoal`` from ``state`` (always,
        but where :meth:`ILPAgent.foreseen` says the rules explain the failure by the events)."""
        return True

    def observe(self, t: Transition, reward: float, done: bool) -> None:
        """A hook for agents that learn from each real transition (the base learns nothing more)."""

    def rules_text(self) -> Optional[str]:
        """The current rule file as text, for ``DIR/rules.lp`` (None: this agent has none)."""
        return None

    def current_rules(self):
        """The current rule file (a :class:`hilp.logic.rulefile.RuleFile`; None: this agent has none)."""
        return None

    @property
    def n_rules(self) -> int:
        return 0

    # -- checkpoints -----------------------------------------------------------------------------
    def tensors(self) -> dict:
        return {"option": self.option.state_dict(), "high": self.q.state_dict()}

    def to_json(self) -> dict:
        return {
            "rng": self.rng.bit_generator.state,
            "q": self.q.to_json(),
            "table": self.table.to_json(),
            "known": sorted(str(a) for a in self.known),
            "initial": None if self.initial is None else sorted(str(a) for a in self.initial),
            "reached": sorted(str(a) for a in self.reached),
            "real_episodes": self.real_episodes,
            "env_steps": self.env_steps,
        }

    def load(self, tensors: dict, state: dict) -> None:
        from hilp.logic.asp import parse_atom

        self.option.load_state_dict(tensors["option"])
        self.q.load_state_dict(tensors["high"])
        self.rng.bit_generator.state = state["rng"]
        self.q.load_json(state["q"])
        self.table.load_json(state["table"])
        self.known = frozenset(parse_atom(a) for a in state["known"])
        self.initial = None if state["initial"] is None else frozenset(parse_atom(a) for a in state["initial"])
        self.reached = {parse_atom(a) for a in state["reached"]}
        self.real_episodes = state["real_episodes"]
        self.env_steps = state["env_steps"]

"""Subtask bookkeeping: success rate t(p, p'), tries n(p, p'), reward R(p, p'), and eq. (2).

A subtask is a pair (p, p') of subgoal atoms: p holds in the start state, p' is attempted
(Section 4.2). Each attempt runs up to K trials (Algorithm 1, line 9); the table keeps, per pair:

- ``t``: the success rate over the pair's most recent ``window`` trials (options keep learning, so
  a rate over all time would lag behind what they can do now);
- ``n``: how many attempts the pair has had;
- ``R``: the mean environment return of its successful trials — the accumulated environment
  reward of achieving p' from a state where p holds.

The extrinsic reward of eq. (2) for the high level:

- ``R(p, p')`` when ``t > 0.9`` (the subtask is solved robustly);
- ``−ξ1`` when ``t ≤ 0.9`` after more than ``N`` attempts (unlearnable);
- ``−ξ0`` otherwise (immature: ``t ≤ 0.9`` and ``n ≤ N``, never-tried pairs and ``t = 0`` included).

The paper says only 0 < ξ0 ≪ ξ1. hilp's defaults, ξ0 = 1 and ξ1 = 20 with N = 5, put an immature
subtask near the cost of one room crossing (4–6 steps of −1), so an untried subtask looks about as
good as a known one and gets tried, while an unlearnable one costs as much as a detour of several
rooms, so the high level stops choosing it.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass


@dataclass(frozen=True)
class RewardConfig:
    xi0: float = 1.0  # ξ0: penalty for an immature subtask (t ≤ 0.9, at most N attempts), eq. (2)
    xi1: float = 20.0  # ξ1: penalty for an unlearnable subtask (t ≤ 0.9 after more than N attempts), ξ0 ≪ ξ1
    max_tries: int = 5  # N of eq. (2): attempts after which a subtask with t ≤ 0.9 counts as unlearnable
    mature: float = 0.9  # success rate above which a subtask is solved and earns R(p, p')
    window: int = 20  # recent trials that the success rate t(p, p') is measured over


@dataclass
class Subtask:
    """The statistics of one pair (p, p')."""

    n: int = 0
    trials: int = 0
    successes: int = 0
    reward_sum: float = 0.0
    recent: deque = None

    def __post_init__(self):
        if self.recent is None:
            self.recent = deque()

    @property
    def t(self) -> float:
        return sum(self.recent) / len(self.recent) if self.recent else 0.0

    @property
    def R(self) -> float:
        return self.reward_sum / self.successes if self.successes else 0.0


class SubtaskTable:
    """t, n and R for every subtask tried, and the extrinsic reward of eq. (2)."""

    def __init__(self, config: RewardConfig = RewardConfig()):
        self.config = config
        self.pairs: dict = {}

    def get(self, p, q) -> Subtask:
        return self.pairs.get((str(p), str(q)), Subtask())

    def record(self, p, q, outcomes: list, success_reward: float = 0.0) -> None:
        """One attempt of (p, q): ``outcomes`` holds one bool per trial; ``success_reward`` is the
        environment return of the successful trial (ignored when none succeeded)."""
        key = (str(p), str(q))
        s = self.pairs.get(key)
        if s is None:
            s = self.pairs[key] = Subtask()
        s.n += 1
        for ok in outcomes:
            s.trials += 1
            s.recent.append(1 if ok else 0)
            if len(s.recent) > self.config.window:
                s.recent.popleft()
        if any(outcomes):
            s.successes += 1
            s.reward_sum += float(success_reward)

    def extrinsic(self, p, q) -> float:
        """r_e(p, q) of eq. (2)."""
        c = self.config
        s = self.get(p, q)
        if s.t > c.mature:
            return s.R
        if s.n > c.max_tries:
            return -c.xi1
        return -c.xi0

    def success_rate(self) -> float:
        """The success rate over all recent trials of all subtasks (the paper's Figure 1c)."""
        trials = sum(len(s.recent) for s in self.pairs.values())
        return sum(sum(s.recent) for s in self.pairs.values()) / trials if trials else 0.0

    # -- checkpoints -----------------------------------------------------------------------------
    def to_json(self) -> list:
        return [[p, q, s.n, s.trials, s.successes, s.reward_sum, list(s.recent)] for (p, q), s in self.pairs.items()]

    def load_json(self, rows: list) -> None:
        self.pairs = {(p, q): Subtask(n, trials, successes, reward_sum, deque(recent)) for p, q, n, trials, successes, reward_sum, recent in rows}

"""The high level: Q-learning over symbolic states with subgoals as actions (Sections 4.2, 5).

:class:`TabularQ` is the paper's tabular learner. A symbolic state is keyed by its *dynamic* atoms —
the achieved subgoal and the events (``hilp.logic.contract.dynamic_atoms``) — minus the event
predicates named in ``ignore``. Properties are left out of the key because on a fixed map they are
a function of what has been seen; keying by them would make a state seen with more of the map
known (in a model episode, which starts from every property observed so far) a different state
from the same situation in a real episode. ``ignore`` is per domain: the room domain ignores
``visited``, which no room transition or reward depends on (2^16 visited sets would otherwise
multiply the table for nothing); robot navigation ignores nothing (its ``visited_*`` events are
its ordering constraints).

Updates are SMDP Q-learning steps, Q(s,p) += α (r_e + γ max_p' Q(s',p') − Q(s,p)), the max over
the subgoals on offer in s', no bootstrap at the episode's goal. Acting is ε-greedy over the
subgoals on offer, ε linear from 0.3 to 0.03 over the run (Appendix C), ties broken at random.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from hilp.logic.contract import dynamic_atoms
from hilp.logic.signature import Signature
from hilp.logic.terms import sorted_atoms


@dataclass(frozen=True)
class HighLevelConfig:
    alpha: float = 0.2  # learning rate of the tabular high-level Q-learner
    gamma: float = 0.95  # high-level discount per subgoal step
    eps_start: float = 0.3  # high-level ε at the first episode (Appendix C)
    eps_end: float = 0.03  # high-level ε at the last episode (Appendix C)
    q_init: float = 0.0  # initial Q value of an untried (state, subgoal) (tabular)
    kind: str = "tabular"  # high-level learner: tabular (a Q table) or dqn (a network over hashed atoms, agents/high_dqn.py)


def make_high_level(signature: Signature, config: HighLevelConfig, ignore: Iterable[str] = (), seed: int = 0):
    """The high-level learner ``config.kind`` names."""
    if config.kind == "tabular":
        return TabularQ(signature, config, ignore)
    if config.kind == "dqn":
        from .high_dqn import DeepQ

        return DeepQ(signature, config, ignore, seed)
    from hilp.logic.errors import HilpError

    raise HilpError(f"--high-kind must be tabular or dqn, got {config.kind!r}")


def epsilon_at(config: HighLevelConfig, episode: int, episodes: int) -> float:
    """Linear from ``eps_start`` at episode 0 to ``eps_end`` at the last episode."""
    frac = min(1.0, episode / max(1, episodes - 1))
    return config.eps_start + frac * (config.eps_end - config.eps_start)


class EpsilonGreedy:
    """Acting on ``self.values(state, subgoals)``: ε-greedy, ties broken at random."""

    def act(self, state: frozenset, subgoals: Sequence, epsilon: float, rng: np.random.Generator):
        if rng.random() < epsilon:
            return subgoals[int(rng.integers(len(subgoals)))]
        return self.greedy(state, subgoals, rng)

    def losses(self) -> dict:
        """Loss statistics since the last call (``losses/`` names); a Q table has none."""
        return {}

    def greedy(self, state: frozenset, subgoals: Sequence, rng: np.random.Generator):
        v = self.values(state, subgoals)
        best = np.flatnonzero(v >= v.max() - 1e-9)
        return subgoals[int(best[int(rng.integers(len(best)))]) if len(best) > 1 else int(best[0])]


class TabularQ(EpsilonGreedy):
    """Q(ŝ, p) in a dict keyed by the state's text key and the subgoal's text."""

    def __init__(self, signature: Signature, config: HighLevelConfig = HighLevelConfig(), ignore: Iterable[str] = ()):
        self.signature = signature
        self.config = config
        self.ignore = frozenset(ignore)
        self.q: dict = {}
        self.updates = 0
        self._keys: dict = {}

    def key(self, state: frozenset) -> str:
        k = self._keys.get(state)
        if k is None:
            atoms = [a for a in dynamic_atoms(state, self.signature) if a.pred not in self.ignore]
            k = self._keys[state] = " ".join(str(a) for a in sorted_atoms(atoms))
            if len(self._keys) > 200000:
                self._keys.clear()
        return k

    def values(self, state: frozenset, subgoals: Sequence) -> np.ndarray:
        row = self.q.get(self.key(state), {})
        return np.array([row.get(str(g), self.config.q_init) for g in subgoals], dtype=np.float64)

    def update(self, state: frozenset, subgoal, reward: float, next_state: frozenset, next_subgoals: Sequence, done: bool) -> None:
        c = self.config
        row = self.q.setdefault(self.key(state), {})
        old = row.get(str(subgoal), c.q_init)
        future = 0.0 if done or not next_subgoals else float(self.values(next_state, next_subgoals).max())
        row[str(subgoal)] = old + c.alpha * (reward + c.gamma * future - old)
        self.updates += 1

    # -- checkpoints -----------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """No tensors: the table is plain JSON (:meth:`to_json`)."""
        return {}

    def load_state_dict(self, d: dict) -> None:
        """Nothing to load: see :meth:`load_json`."""

    def to_json(self) -> dict:
        return {"q": self.q, "updates": self.updates}

    def load_json(self, d: dict) -> None:
        self.q = {k: dict(v) for k, v in d["q"].items()}
        self.updates = int(d["updates"])

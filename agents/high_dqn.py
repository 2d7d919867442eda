"""The high level's DQN variant: Q(ŝ, p) by a small network over symbolic states (Section 4.2).

Same interface as :class:`hilp.agents.high_level.TabularQ` (``key``, ``values``, ``act``,
``greedy``, ``update``, checkpoints), chosen with ``--high-kind dqn``. The state is read as in the
tabular learner — its dynamic atoms (subgoal and events) without the domain's ignored events — and
each atom, and the subgoal asked for, is hashed (CRC-32 of its text, so runs reproduce) into a
binary feature vector; the network maps (state features, subgoal features) to one Q value, so the
set of subgoals on offer may change from state to state and map to map. Learning is SMDP
Q-learning from a replay buffer, the target ``r + γ max_p' Q_target(ŝ', p')`` over the subgoals on
offer in ŝ', no bootstrap at the episode's goal, and a target network copied every
``target_every`` updates.
"""

from __future__ import annotations

import zlib
from collections import deque
from typing import Iterable, Sequence

import numpy as np
import torch
from torch import nn

from hilp.logic.contract import dynamic_atoms
from hilp.logic.signature import Signature

from .high_level import EpsilonGreedy, HighLevelConfig, TabularQ
from .runlog import LossMeans

STATE_DIMS, SUBGOAL_DIMS = 256, 64
HIDDEN, LR, BATCH, CAPACITY, TARGET_EVERY = 64, 1e-3, 32, 5000, 200


def hashed(texts: Iterable[str], dims: int) -> list:
    """Feature indices of the given atom texts (stable across processes, unlike ``hash``)."""
    return sorted({zlib.crc32(t.encode()) % dims for t in texts})


class DeepQ(EpsilonGreedy):
    """Q(ŝ, p) = MLP([φ(ŝ), ψ(p)]): a 2-layer network of 64 ReLU units over hashed atom features."""

    def __init__(self, signature: Signature, config: HighLevelConfig = HighLevelConfig(), ignore: Iterable[str] = (), seed: int = 0):
        self.signature = signature
        self.config = config
        self.ignore = frozenset(ignore)
        self._tabular = TabularQ(signature, config, ignore)  # for its state keys (explore, sdrl)
        torch.manual_seed(seed)
        self.net = self._network()
        self.target = self._network()
        self.target.load_state_dict(self.net.state_dict())
        self.optimizer = torch.optim.Adam(self.net.parameters(), lr=LR)
        self.rng = np.random.default_rng(seed)
        self.replay: deque = deque(maxlen=CAPACITY)
        self.updates = 0
        self._losses = LossMeans()

    @staticmethod
    def _network() -> nn.Module:
        return nn.Sequential(nn.Linear(STATE_DIMS + SUBGOAL_DIMS, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, 1))

    def key(self, state: frozenset) -> str:
        return self._tabular.key(state)

    def _state_features(self, state: frozenset) -> list:
        return hashed((str(a) for a in dynamic_atoms(state, self.signature) if a.pred not in self.ignore), STATE_DIMS)

    def _inputs(self, state_idx: list, subgoals: Sequence) -> torch.Tensor:
        x = torch.zeros(len(subgoals), STATE_DIMS + SUBGOAL_DIMS)
        x[:, state_idx] = 1.0
        for row, g in enumerate(subgoals):
            x[row, [STATE_DIMS + i for i in hashed([str(g)], SUBGOAL_DIMS)]] = 1.0
        return x

    def values(self, state: frozenset, subgoals: Sequence) -> np.ndarray:
        with torch.no_grad():
            return self.net(self._inputs(self._state_features(state), subgoals)).squeeze(1).double().numpy()

    def update(self, state: frozenset, subgoal, reward: float, next_state: frozenset, next_subgoals: Sequence, done: bool) -> None:
        self.replay.append((self._state_features(state), str(subgoal), float(reward), self._state_features(next_state), [str(g) for g in next_subgoals], bool(done)))
        batch = [self.replay[int(i)] for i in self.rng.integers(len(self.replay), size=min(BATCH, len(self.replay)))]
        gamma = self.config.gamma
        targets = []
        with torch.no_grad():
            for _, _, r, s2, g2, d in batch:
                future = 0.0 if d or not g2 else float(self.target(self._inputs(s2, g2)).max())
                targets.append(r + gamma * future)
        x = torch.cat([self._inputs(s, [g]) for s, g, *_ in batch])
        loss = nn.functional.smooth_l1_loss(self.net(x).squeeze(1), torch.tensor(targets, dtype=torch.float32))
        self.optimizer.zero_grad()
        loss.backward()
        self.optimizer.step()
        self._losses.add({"losses/high_td_loss": float(loss.detach())})
        self.updates += 1
        if self.updates % TARGET_EVERY == 0:
            self.target.load_state_dict(self.net.state_dict())

    def losses(self) -> dict:
        return self._losses.take()

    # -- checkpoints: weights as tensors, the rest as JSON -------------------------------------
    def state_dict(self) -> dict:
        return {"net": self.net.state_dict(), "target": self.target.state_dict(), "optimizer": self.optimizer.state_dict()}

    def load_state_dict(self, d: dict) -> None:
        self.net.load_state_dict(d["net"])
        self.target.load_state_dict(d["target"])
        self.optimizer.load_state_dict(d["optimizer"])

    def to_json(self) -> dict:
        return {"updates": self.updates, "rng": self.rng.bit_generator.state, "replay": [list(t) for t in self.replay]}

    def load_json(self, d: dict) -> None:
        self.updates = int(d["updates"])
        self.rng.bit_generator.state = d["rng"]
        self.replay = deque((tuple(t) for t in d["replay"]), maxlen=CAPACITY)

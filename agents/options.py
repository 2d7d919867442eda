"""Options as deep Q-networks (the paper's Section 4.3 and Appendix C): networks and update steps.

The room options are DQNs, a 2-layer MLP of 32 units with ReLU (Appendix C). hilp trains **one
goal-conditioned option shared by all subgoals**: the network reads the observation and a few
goal features (for rooms: which neighbouring room the subgoal is, :mod:`hilp.agents.room`), so what
is learned crossing one corridor carries over to every corridor facing the same way, and to new
maps. The issue allows this; per-subgoal networks are the same code with one :class:`DQNOption`
per subgoal.

Its intrinsic reward is eq. (1): η when the subgoal holds after the step, the environment's reward
otherwise, plus whatever shaping term the domain gives the step (``Step.shaping``: MiniGrid's).
A trial ends when the option terminates (its subgoal reached, or the robot leaving its
room for another one: terminal, no bootstrap) or at its step budget (truncated: bootstrapped).

Trials that leave the room into another neighbouring room than their subgoal are also stored
relabelled with that room as the goal (hindsight experience replay, Andrychowicz et al. 2017: the
option did reach *a* subgoal; :meth:`DQNOption.remember`), which a goal-conditioned option can use
and which roughly halves the steps it needs to cross corridors reliably.

Everything here is importable on its own: :class:`QNetwork`, :func:`dqn_loss`, :func:`dqn_update`,
:class:`Replay`. Acting is a numpy forward pass over the network's weights (a batch of one through
torch costs more in call overhead than the arithmetic); learning is torch.
"""

from __future__ import annotations

from typing import Callable, Optional

import numpy as np
import torch
from torch import nn

from .option_config import OptionConfig  # noqa: F401  (re-exported: the settings live where no torch is imported)
from .runlog import LossMeans

torch.set_num_threads(1)  # tiny networks: threads cost more than they give


class QNetwork(nn.Module):
    """Q(o, g, ·): two hidden ReLU layers over the observation concatenated with goal features."""

    def __init__(self, n_inputs: int, n_actions: int, hidden: int = 32):
        super().__init__()
        self.net = nn.Sequential(nn.Linear(n_inputs, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, n_actions))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)


def numpy_forward(weights: list, x: np.ndarray) -> np.ndarray:
    """The network's forward pass in numpy, from ``[(W1, b1), (W2, b2), (W3, b3)]``."""
    h = x
    for i, (w, b) in enumerate(weights):
        h = h @ w + b
        if i < len(weights) - 1:
            np.maximum(h, 0.0, out=h)
    return h


class Replay:
    """A ring buffer of (x, a, r, x', done) with x the network input, float32 arrays."""

    def __init__(self, capacity: int, n_inputs: int):
        self.capacity = capacity
        self.x = np.zeros((capacity, n_inputs), dtype=np.float32)
        self.x2 = np.zeros((capacity, n_inputs), dtype=np.float32)
        self.a = np.zeros(capacity, dtype=np.int64)
        self.r = np.zeros(capacity, dtype=np.float32)
        self.done = np.zeros(capacity, dtype=np.float32)
        self.size = 0
        self.pos = 0

    def add(self, x, a, r, x2, done) -> None:
        i = self.pos
        self.x[i], self.a[i], self.r[i], self.x2[i], self.done[i] = x, a, r, x2, done
        self.pos = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, rng: np.random.Generator, batch: int) -> tuple:
        idx = rng.integers(self.size, size=batch)
        return (torch.from_numpy(self.x[idx]), torch.from_numpy(self.a[idx]), torch.from_numpy(self.r[idx]), torch.from_numpy(self.x2[idx]), torch.from_numpy(self.done[idx]))

    def state_dict(self) -> dict:
        n = self.size
        return {"x": torch.from_numpy(self.x[:n].copy()), "x2": torch.from_numpy(self.x2[:n].copy()), "a": torch.from_numpy(self.a[:n].copy()),
                "r": torch.from_numpy(self.r[:n].copy()), "done": torch.from_numpy(self.done[:n].copy()), "pos": torch.tensor(self.pos)}

    def load_state_dict(self, d: dict) -> None:
        n = len(d["a"])
        for key in ("x", "x2", "a", "r", "done"):
            getattr(self, key)[:n] = d[key].numpy()
        self.size, self.pos = n, int(d["pos"])


def dqn_loss(q: QNetwork, target: QNetwork, batch: tuple, gamma: float) -> torch.Tensor:
    """Huber loss of Q(x, a) against r + γ (1 − done) max_a' Q_target(x', a')."""
    x, a, r, x2, done = batch
    with torch.no_grad():
        y = r + gamma * (1.0 - done) * target(x2).max(dim=1).values
    pred = q(x).gather(1, a[:, None]).squeeze(1)
    return nn.functional.smooth_l1_loss(pred, y)


def dqn_update(q: QNetwork, target: QNetwork, optimizer: torch.optim.Optimizer, batch: tuple, gamma: float) -> float:
    """One gradient step on :func:`dqn_loss`; returns the loss."""
    loss = dqn_loss(q, target, batch, gamma)
    optimizer.zero_grad()
    loss.backward()
    optimizer.step()
    return float(loss.detach())


class DQNOption:
    """A goal-conditioned DQN option (a :class:`hilp.agents.domain.Option`): ε-greedy acting, eq. (1)
    rewards, replay and updates.

    ``act(x, rng, explore, epsilon)`` picks an action for the network input ``x`` (observation and
    goal features); ``observe(x, a, r, x2, terminal, truncated, rng)`` stores a step and trains every
    ``train_every`` steps (a truncated step bootstraps like any non-terminal one). ``initiation(x)``,
    when given, is the option's initiation set I_o: ``begin`` refuses a start whose input is outside it.
    """

    reads_input = True

    def __init__(self, n_inputs: int, n_actions: int, config: OptionConfig = OptionConfig(), seed: int = 0, initiation: Optional[Callable[[np.ndarray], bool]] = None):
        self.config = config
        self.eta = config.eta
        self.initiation = initiation
        self.n_actions = n_actions
        torch.manual_seed(seed)
        self.q = QNetwork(n_inputs, n_actions, config.hidden)
        self.target = QNetwork(n_inputs, n_actions, config.hidden)
        self.target.load_state_dict(self.q.state_dict())
        self.optimizer = torch.optim.Adam(self.q.parameters(), lr=config.lr)
        self.replay = Replay(config.buffer, n_inputs)
        self.steps = 0
        self.updates = 0
        self.last_loss = float("nan")
        self._losses = LossMeans()
        self._weights = None

    @property
    def epsilon(self) -> float:
        c = self.config
        frac = min(1.0, self.steps / max(1, c.eps_steps))
        return c.eps_start + frac * (c.eps_end - c.eps_start)

    def greedy(self, x: np.ndarray) -> int:
        if self._weights is None:
            layers = [m for m in self.q.net if isinstance(m, nn.Linear)]
            self._weights = [(m.weight.detach().numpy().T.copy(), m.bias.detach().numpy().copy()) for m in layers]
        return int(np.argmax(numpy_forward(self._weights, x)))

    def begin(self, subgoal, x: np.ndarray) -> bool:
        return self.initiation is None or self.initiation(x)

    def act(self, x: np.ndarray, rng: np.random.Generator, explore: bool = True, epsilon: Optional[float] = None) -> int:
        """ε-greedy; ``epsilon`` overrides the step-count schedule (the solver passes a per-subtask one)."""
        eps = self.epsilon if epsilon is None else max(epsilon, self.config.eps_end)
        if explore and rng.random() < eps:
            return int(rng.integers(self.n_actions))
        return self.greedy(x)

    def remember(self, x, a, r, x2, done) -> None:
        """Store a step without counting it or training (hindsight copies of real steps)."""
        self.replay.add(x, a, r, x2, done)

    def observe(self, x, a, r, x2, terminal: bool, truncated: bool, rng: np.random.Generator) -> None:
        c = self.config
        self.replay.add(x, a, r, x2, terminal)
        self.steps += 1
        if self.steps >= c.learning_starts and self.steps % c.train_every == 0:
            self.last_loss = dqn_update(self.q, self.target, self.optimizer, self.replay.sample(rng, c.batch), c.gamma)
            self._losses.add({"losses/option_td_loss": self.last_loss})
            self._weights = None
            self.updates += 1
            if self.updates % c.target_every == 0:
                self.target.load_state_dict(self.q.state_dict())

    def losses(self) -> dict:
        return self._losses.take()

    # -- checkpoints -----------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Tensors only (``torch.load(..., weights_only=True)`` reads it back)."""
        return {"q": self.q.state_dict(), "target": self.target.state_dict(), "optimizer": self.optimizer.state_dict(),
                "replay": self.replay.state_dict(), "counters": torch.tensor([self.steps, self.updates])}

    def load_state_dict(self, d: dict) -> None:
        self.q.load_state_dict(d["q"])
        self.target.load_state_dict(d["target"])
        self.optimizer.load_state_dict(d["optimizer"])
        self.replay.load_state_dict(d["replay"])
        self.steps, self.updates = (int(v) for v in d["counters"])
        self._weights = None

"""PPO with a Gaussian policy for continuous actions (Schulman et al. 2017), as the robot-navigation
options use it (the paper's Appendix D, Table 3).

Read top to bottom, as CleanRL's ``ppo_continuous_action.py`` reads, but with its pieces importable:

- :class:`PPOConfig`: Table 3's hyperparameters; the field comments are the ``--help`` of scripts.
- :class:`ActorCritic`: a 2-layer MLP of 64 units for the mean, another for the value, and a
  state-independent log-std; inputs are scaled by fixed per-feature factors held as a buffer.
- :class:`RolloutBuffer`: (x, a, r, x', terminated, end) per step. Storing x' makes truncation
  explicit: a step that ended by truncation bootstraps from V(x'), a terminated one does not.
- :func:`gae`: generalised advantage estimation over such a buffer.
- :func:`ppo_update`: the clipped-surrogate epochs over minibatches.
- :class:`PPOAgent`: acting (a numpy forward pass of the actor: a batch of one through torch costs
  more in call overhead than the arithmetic), storing, and updating when the buffer is full.
- :func:`train_env`: the loop on a single gymnasium env (reset at episode end by the loop itself,
  so gymnasium 1.x's next-step autoreset of vector envs never mixes episodes).

Choices Table 3 does not fix, and what hilp takes: a rollout of ``n_steps`` = 2048 steps per
update, ``update_epochs`` = 4 epochs over it, advantages normalised over the whole rollout (a
minibatch of 16 is too small to normalise within), tanh hidden units, value loss unclipped.
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np
import torch
from torch import nn

from .nav_config import PPOConfig  # noqa: E402  (re-exported: the settings live in a torch-free module)

torch.set_num_threads(1)  # tiny networks: threads cost more than they give

LOG_2PI = math.log(2.0 * math.pi)


def _mlp(n_in: int, n_out: int, hidden: int, out_gain: float) -> nn.Sequential:
    net = nn.Sequential(nn.Linear(n_in, hidden), nn.Tanh(), nn.Linear(hidden, hidden), nn.Tanh(), nn.Linear(hidden, n_out))
    for layer, gain in zip(net[::2], (math.sqrt(2), math.sqrt(2), out_gain)):
        nn.init.orthogonal_(layer.weight, gain)
        nn.init.zeros_(layer.bias)
    return net


class ActorCritic(nn.Module):
    """π(a|x) = N(μ(x), diag σ²) with σ state-independent, and V(x); x is multiplied by ``scale``."""

    def __init__(self, n_inputs: int, n_actions: int, hidden: int = 64, init_log_std: float = 0.0, scale: Optional[np.ndarray] = None):
        super().__init__()
        self.actor = _mlp(n_inputs, n_actions, hidden, 0.01)
        self.critic = _mlp(n_inputs, 1, hidden, 1.0)
        self.log_std = nn.Parameter(torch.full((n_actions,), float(init_log_std)))
        s = torch.ones(n_inputs) if scale is None else torch.as_tensor(np.asarray(scale, dtype=np.float32))
        self.register_buffer("scale", s.clone())

    def value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(x * self.scale).squeeze(-1)

    def evaluate(self, x: torch.Tensor, a: torch.Tensor) -> tuple:
        """(log π(a|x), entropy, V(x)) for a batch."""
        xs = x * self.scale
        mean = self.actor(xs)
        log_std = self.log_std.expand_as(mean)
        logp = (-0.5 * ((a - mean) / log_std.exp()) ** 2 - log_std - 0.5 * LOG_2PI).sum(-1)
        entropy = (log_std + 0.5 * (1.0 + LOG_2PI)).sum(-1)
        return logp, entropy, self.critic(xs).squeeze(-1)

    def numpy_actor(self) -> tuple:
        """(weights [(W, b), ...] with W as in ``x @ W``, scale, std), detached copies for acting."""
        layers = [m for m in self.actor if isinstance(m, nn.Linear)]
        weights = [(m.weight.detach().numpy().T.copy(), m.bias.detach().numpy().copy()) for m in layers]
        return weights, self.scale.numpy().copy(), self.log_std.detach().exp().numpy().copy()


def actor_mean(weights: list, x: np.ndarray) -> np.ndarray:
    """μ(x) in numpy from :meth:`ActorCritic.numpy_actor`'s weights (x already scaled)."""
    h = x
    for i, (w, b) in enumerate(weights):
        h = h @ w + b
        if i < len(weights) - 1:
            h = np.tanh(h)
    return h


class RolloutBuffer:
    """``capacity`` steps of (x, a, r, x', terminated, end) as float32 arrays.

    ``end`` marks the last step of an episode or option segment, whether it terminated or was
    truncated; :func:`gae` does not carry advantages across it. Segments of different episodes may
    follow one another (per-subgoal options share nothing but the env).
    """

    def __init__(self, capacity: int, n_inputs: int, n_actions: int):
        self.capacity = capacity
        self.x = np.zeros((capacity, n_inputs), dtype=np.float32)
        self.x2 = np.zeros((capacity, n_inputs), dtype=np.float32)
        self.a = np.zeros((capacity, n_actions), dtype=np.float32)
        self.r = np.zeros(capacity, dtype=np.float32)
        self.terminated = np.zeros(capacity, dtype=np.float32)
        self.end = np.zeros(capacity, dtype=np.float32)
        self.size = 0

    @property
    def full(self) -> bool:
        return self.size >= self.capacity

    def add(self, x, a, r, x2, terminated: bool, truncated: bool) -> None:
        i = self.size
        self.x[i], self.a[i], self.r[i], self.x2[i] = x, a, r, x2
        self.terminated[i] = float(terminated)
        self.end[i] = float(terminated or truncated)
        self.size = i + 1

    def clear(self) -> None:
        self.size = 0

    def state_dict(self) -> dict:
        n = self.size
        return {k: torch.from_numpy(getattr(self, k)[:n].copy()) for k in ("x", "x2", "a", "r", "terminated", "end")}

    def load_state_dict(self, d: dict) -> None:
        n = len(d["r"])
        for k in ("x", "x2", "a", "r", "terminated", "end"):
            getattr(self, k)[:n] = d[k].numpy()
        self.size = n


def gae(rewards, values, next_values, terminated, ends, gamma: float, lam: float) -> tuple:
    """(advantages, returns) by GAE(λ); numpy arrays of one length, read in time order.

    δ_t = r_t + γ (1 − terminated_t) V(x'_t) − V(x_t): a truncated step bootstraps from its own
    next state, a terminated one does not. A_t = δ_t + γλ (1 − end_t) A_{t+1}; the last step of the
    buffer, cut off mid-episode, keeps A_t = δ_t (its bootstrap is V(x'_t)).
    """
    n = len(rewards)
    adv = np.zeros(n, dtype=np.float32)
    delta = rewards + gamma * (1.0 - terminated) * next_values - values
    carry = 0.0
    for t in range(n - 1, -1, -1):
        carry = delta[t] + gamma * lam * (1.0 - ends[t]) * carry
        adv[t] = carry
    return adv, adv + values


def ppo_loss(model: ActorCritic, x, a, logp_old, adv, returns, config: PPOConfig) -> tuple:
    """(loss, stats) of one minibatch: clipped surrogate, value MSE, entropy bonus; ``stats`` is a
    detached tensor of the :data:`LOSS_NAMES` (one ``.item()`` per minibatch costs more than the step)."""
    logp, entropy, v = model.evaluate(x, a)
    ratio = (logp - logp_old).exp()
    pg = torch.max(-adv * ratio, -adv * ratio.clamp(1 - config.clip_coef, 1 + config.clip_coef)).mean()
    v_loss = 0.5 * ((v - returns) ** 2).mean()
    ent = entropy.mean()
    loss = pg - config.ent_coef * ent + config.vf_coef * v_loss
    with torch.no_grad():
        clipfrac = ((ratio - 1.0).abs() > config.clip_coef).float().mean()
        approx_kl = ((ratio - 1) - (logp - logp_old)).mean()
        stats = torch.stack([pg, v_loss, ent, clipfrac, approx_kl])
    return loss, stats


LOSS_NAMES = ("policy_loss", "value_loss", "entropy", "clipfrac", "approx_kl")  # the rows of ppo_loss's stats


def ppo_update(model: ActorCritic, optimizer: torch.optim.Optimizer, buffer: RolloutBuffer, config: PPOConfig, generator: torch.Generator, backend: str = "numpy") -> dict:
    """GAE over ``buffer`` with the current model, then ``update_epochs`` epochs of clipped PPO.

    ``backend`` "numpy" runs the minibatch epochs in numpy (:mod:`hilp.agents.ppo_numpy`, the same
    update at a fraction of the cost), "torch" through autograd and ``optimizer``. Returns the
    mean of each loss statistic (``losses/`` names) over the last epoch.
    """
    n = buffer.size
    x = torch.from_numpy(buffer.x[:n])
    a = torch.from_numpy(buffer.a[:n])
    with torch.no_grad():
        logp_old, _, values = model.evaluate(x, a)
        next_values = model.value(torch.from_numpy(buffer.x2[:n]))
    adv, returns = gae(buffer.r[:n], values.numpy(), next_values.numpy(), buffer.terminated[:n], buffer.end[:n], config.gamma, config.gae_lambda)
    adv, returns = torch.from_numpy(adv), torch.from_numpy(returns)
    if config.norm_adv and n > 1:
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    if backend == "numpy":
        from .ppo_numpy import minibatch_epochs

        rows = minibatch_epochs(model, optimizer, buffer.x[:n], buffer.a[:n], logp_old.numpy(), adv.numpy(), returns.numpy(), config, generator)
        stats = [torch.from_numpy(r) for r in rows]
    elif backend == "torch":
        stats = _torch_epochs(model, optimizer, x, a, logp_old, adv, returns, config, generator)
    else:
        raise ValueError(f"backend must be numpy or torch, got {backend!r}")
    means = torch.stack(stats).mean(0).tolist()
    out = {f"losses/{k}": v for k, v in zip(LOSS_NAMES, means)}
    var = float(returns.var())
    out["losses/explained_variance"] = float("nan") if var == 0 else 1.0 - float((returns - values).var()) / var
    return out


def _torch_epochs(model, optimizer, x, a, logp_old, adv, returns, config: PPOConfig, generator) -> list:
    n = len(x)
    params = list(model.parameters())
    stats = []
    for _ in range(config.update_epochs):
        stats = []
        perm = torch.randperm(n, generator=generator)
        for start in range(0, n, config.minibatch_size):
            idx = perm[start : start + config.minibatch_size]
            loss, s = ppo_loss(model, x[idx], a[idx], logp_old[idx], adv[idx], returns[idx], config)
            optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(params, config.max_grad_norm, foreach=True)
            optimizer.step()
            stats.append(s)
    return stats


class PPOAgent:
    """One policy with its optimizer and rollout buffer; updates itself when the buffer fills.

    ``act(x)`` samples (or, ``deterministic=True``, returns the mean; actions are not clipped: the
    env clips). ``store(...)`` records a step; when that fills the buffer, :func:`ppo_update` runs
    and the buffer empties. Seeding: ``seed`` fixes the initial weights, the action noise and the
    minibatch order.
    """

    def __init__(self, n_inputs: int, n_actions: int, config: PPOConfig = PPOConfig(), seed: int = 0, scale: Optional[np.ndarray] = None):
        self.config = config
        torch.manual_seed(seed)
        self.model = ActorCritic(n_inputs, n_actions, config.hidden, config.init_log_std, scale)
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=config.lr, eps=1e-5, foreach=True)
        self.buffer = RolloutBuffer(config.n_steps, n_inputs, n_actions)
        self.rng = np.random.default_rng(seed)
        self.generator = torch.Generator().manual_seed(seed)
        self.steps = 0
        self.updates = 0
        self.last_stats: dict = {}
        self._actor = None

    def act(self, x: np.ndarray, deterministic: bool = False, rng: Optional[np.random.Generator] = None) -> np.ndarray:
        if self._actor is None:
            self._actor = self.model.numpy_actor()
        weights, scale, std = self._actor
        mean = actor_mean(weights, np.asarray(x, dtype=np.float32) * scale)
        if deterministic:
            return mean.astype(np.float32)
        noise = (self.rng if rng is None else rng).standard_normal(mean.shape)
        return (mean + std * noise).astype(np.float32)

    def store(self, x, a, r: float, x2, terminated: bool, truncated: bool) -> Optional[dict]:
        """Record one step; returns the update's statistics when it triggered one, else None."""
        self.buffer.add(x, a, r, x2, terminated, truncated)
        self.steps += 1
        if not self.buffer.full:
            return None
        return self.update()

    def update(self) -> dict:
        """PPO on what the buffer holds now, then empty it."""
        self.last_stats = ppo_update(self.model, self.optimizer, self.buffer, self.config, self.generator, self.config.backend)
        self.buffer.clear()
        self.updates += 1
        self._actor = None
        return self.last_stats

    # -- checkpoints -----------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Tensors and plain values only (``torch.load(..., weights_only=True)`` reads it back)."""
        return {"model": self.model.state_dict(), "optimizer": self.optimizer.state_dict(), "buffer": self.buffer.state_dict(),
                "rng": _rng_state(self.rng), "generator": self.generator.get_state(), "counters": torch.tensor([self.steps, self.updates])}

    def load_state_dict(self, d: dict) -> None:
        self.model.load_state_dict(d["model"])
        self.optimizer.load_state_dict(d["optimizer"])
        self.buffer.load_state_dict(d["buffer"])
        self.rng.bit_generator.state = _rng_from(d["rng"])
        self.generator.set_state(d["generator"])
        self.steps, self.updates = (int(v) for v in d["counters"])
        self._actor = None


def _rng_state(rng: np.random.Generator) -> dict:
    """A numpy generator's state with its 128-bit integers as decimal strings (weights_only-safe)."""
    s = rng.bit_generator.state
    return {"bit_generator": s["bit_generator"], "state": str(s["state"]["state"]), "inc": str(s["state"]["inc"]),
            "has_uint32": int(s["has_uint32"]), "uinteger": int(s["uinteger"])}


def _rng_from(d: dict) -> dict:
    return {"bit_generator": d["bit_generator"], "state": {"state": int(d["state"]), "inc": int(d["inc"])},
            "has_uint32": d["has_uint32"], "uinteger": d["uinteger"]}


def train_env(env, agent: PPOAgent, total_steps: int, seed: int = 0, on_episode: Optional[Callable[[float, int], None]] = None) -> list:
    """Train ``agent`` on one gymnasium env for ``total_steps`` steps; returns the episode returns.

    The loop resets the env itself after ``terminated or truncated``, storing the true final
    observation as x' of the last step, so truncation bootstraps from the state it cut off.
    """
    obs, _ = env.reset(seed=seed)
    returns, ret, length = [], 0.0, 0
    for _ in range(total_steps):
        a = agent.act(obs)
        obs2, r, terminated, truncated, _ = env.step(a)
        agent.store(obs, a, float(r), obs2, terminated, truncated)
        ret, length = ret + float(r), length + 1
        if terminated or truncated:
            returns.append(ret)
            if on_episode is not None:
                on_episode(ret, length)
            ret, length = 0.0, 0
            obs, _ = env.reset()
        else:
            obs = obs2
    return returns

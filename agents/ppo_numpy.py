"""PPO's minibatch epochs in numpy: the same update as :func:`hilp.agents.ppo.ppo_update_torch`, faster.

Table 3's minibatch of 16 makes an update of 2,048 steps 512 gradient steps on a 2 × 64 MLP
actor and critic. Through torch each costs about 7 ms, almost all of it per-call overhead
(autograd, the optimizer's and the clipping's foreach kernels); the arithmetic is a few dozen
small matrix products. Here the forward pass, the gradient of the PPO loss (written out below),
the global-norm clipping and Adam run on one flat float32 parameter vector in numpy, and the
results go back into the torch module and its optimizer's state after the epochs, so checkpoints,
acting and :meth:`torch.nn.Module.state_dict` are unchanged. Minibatches are drawn by the same
``torch.randperm`` from the same generator. ``tests/agents/test_ppo.py`` holds the gradients equal
to torch's autograd and one whole update equal to the torch update (to float32 rounding).

The loss, for a minibatch of B steps (π Gaussian with mean μ(x) and state-independent log σ):

- policy: mean_i max(−A_i ρ_i, −A_i clip(ρ_i, 1 ± ε)), ρ_i = exp(log π(a_i|x_i) − log π_old);
  ∂/∂ρ_i is −A_i / B where the unclipped term is the larger, else 0;
- value: ½ mean_i (V(x_i) − R_i)², times ``vf_coef``;
- entropy: Σ_j (log σ_j + ½ (1 + log 2π)), times −``ent_coef``.
"""

from __future__ import annotations

import numpy as np
import torch

from .nav_config import PPOConfig

BETA1, BETA2, ADAM_EPS = 0.9, 0.999, 1e-5  # the torch.optim.Adam settings PPOAgent uses


ACTOR = ("actor.0.weight", "actor.0.bias", "actor.2.weight", "actor.2.bias", "actor.4.weight", "actor.4.bias")
CRITIC = tuple(n.replace("actor", "critic") for n in ACTOR)


class FlatParams:
    """The module's parameters (in ``parameters()`` order) as views into one float32 vector."""

    def __init__(self, model):
        named = dict(model.named_parameters())
        self.names = list(named)
        self.params = list(named.values())
        self.shapes = [tuple(p.shape) for p in self.params]
        sizes = [int(np.prod(s)) for s in self.shapes]
        self.offsets = np.cumsum([0] + sizes)
        self.flat = np.concatenate([p.detach().numpy().ravel() for p in self.params]).astype(np.float32)

    def views(self, vec: np.ndarray) -> list:
        return [vec[a:b].reshape(s) for a, b, s in zip(self.offsets[:-1], self.offsets[1:], self.shapes)]

    def named(self, vec: np.ndarray) -> dict:
        return dict(zip(self.names, self.views(vec)))

    def write_back(self) -> None:
        with torch.no_grad():
            for p, v in zip(self.params, self.views(self.flat)):
                p.copy_(torch.from_numpy(v))


def _forward(w: list, xs: np.ndarray) -> tuple:
    """Activations of a tanh MLP (weights as torch stores them: out × in)."""
    (w1, b1, w2, b2, w3, b3) = w
    h1 = np.tanh(xs @ w1.T + b1)
    h2 = np.tanh(h1 @ w2.T + b2)
    return h1, h2, h2 @ w3.T + b3


def _backward(w: list, xs: np.ndarray, h1: np.ndarray, h2: np.ndarray, d_out: np.ndarray, g: list) -> None:
    """Write the gradients of the MLP's parameters for the output gradient ``d_out`` into ``g``."""
    (w1, _, w2, _, w3, _) = w
    g[4][...] = d_out.T @ h2
    g[5][...] = d_out.sum(0)
    d2 = (d_out @ w3) * (1.0 - h2 * h2)
    g[2][...] = d2.T @ h1
    g[3][...] = d2.sum(0)
    d1 = (d2 @ w2) * (1.0 - h1 * h1)
    g[0][...] = d1.T @ xs
    g[1][...] = d1.sum(0)


def loss_and_grad(flat: FlatParams, vec: np.ndarray, grad: np.ndarray, xs, a, logp_old, adv, returns, config: PPOConfig) -> np.ndarray:
    """Fill ``grad`` with ∂loss/∂parameters at ``vec`` for one minibatch (``xs`` already scaled);
    returns the statistics (policy loss, value loss, entropy, clipfrac, approx_kl) of ppo_loss."""
    w, g = flat.named(vec), flat.named(grad)
    actor, critic, log_std = [w[k] for k in ACTOR], [w[k] for k in CRITIC], w["log_std"]
    B = len(xs)
    h1, h2, mean = _forward(actor, xs)
    inv_var = np.exp(-2.0 * log_std)
    diff = a - mean
    logp = (-0.5 * diff * diff * inv_var - log_std - 0.5 * np.log(2 * np.pi)).sum(-1)
    log_ratio = logp - logp_old
    ratio = np.exp(log_ratio)
    clipped = np.clip(ratio, 1 - config.clip_coef, 1 + config.clip_coef)
    unclipped_wins = -adv * ratio >= -adv * clipped
    pg = float(np.maximum(-adv * ratio, -adv * clipped).sum()) / B
    d_logp = np.where(unclipped_wins, -adv / B, 0.0) * ratio  # ∂pg/∂ρ · ∂ρ/∂logπ
    d_mean = d_logp[:, None] * diff * inv_var
    _backward(actor, xs, h1, h2, d_mean.astype(np.float32), [g[k] for k in ACTOR])
    g["log_std"][...] = (d_logp[:, None] * (diff * diff * inv_var - 1.0)).sum(0) - config.ent_coef
    c1, c2, v = _forward(critic, xs)
    v = v[:, 0]
    d_v = (config.vf_coef / B) * (v - returns)
    _backward(critic, xs, c1, c2, d_v[:, None].astype(np.float32), [g[k] for k in CRITIC])
    entropy = float((log_std + 0.5 * (1.0 + np.log(2 * np.pi))).sum())
    err = v - returns
    stats = (pg, 0.5 * float(np.dot(err, err)) / B, entropy,
             float(np.count_nonzero(np.abs(ratio - 1.0) > config.clip_coef)) / B, float(((ratio - 1) - log_ratio).sum()) / B)
    return np.array(stats, dtype=np.float64)


class Adam:
    """torch.optim.Adam (no weight decay, no amsgrad) over a flat vector, its state read from and
    written to a torch optimizer's per-parameter state."""

    def __init__(self, flat: FlatParams, optimizer: torch.optim.Optimizer):
        self.flat, self.optimizer = flat, optimizer
        self.lr = optimizer.param_groups[0]["lr"]
        states = [optimizer.state.get(p, {}) for p in flat.params]
        self.step = int(float(states[0]["step"])) if states[0] else 0
        self.m = np.zeros_like(flat.flat)
        self.v = np.zeros_like(flat.flat)
        self._tmp = np.zeros_like(flat.flat)
        if self.step:
            for view_m, view_v, s in zip(flat.views(self.m), flat.views(self.v), states):
                view_m[...] = s["exp_avg"].numpy()
                view_v[...] = s["exp_avg_sq"].numpy()

    def apply(self, grad: np.ndarray) -> None:
        """One Adam step, in place (no temporaries beyond one preallocated buffer)."""
        self.step += 1
        tmp = self._tmp
        np.multiply(grad, 1 - BETA1, out=tmp)
        self.m *= BETA1
        self.m += tmp
        np.multiply(grad, grad, out=tmp)
        tmp *= 1 - BETA2
        self.v *= BETA2
        self.v += tmp
        bc1 = 1 - BETA1 ** self.step
        bc2 = 1 - BETA2 ** self.step
        np.sqrt(self.v, out=tmp)
        tmp *= 1.0 / np.sqrt(bc2)
        tmp += ADAM_EPS
        np.divide(self.m, tmp, out=tmp)
        tmp *= self.lr / bc1
        self.flat.flat -= tmp

    def write_back(self) -> None:
        for p, m, v in zip(self.flat.params, self.flat.views(self.m), self.flat.views(self.v)):
            self.optimizer.state[p] = {"step": torch.tensor(float(self.step)), "exp_avg": torch.from_numpy(m.copy()), "exp_avg_sq": torch.from_numpy(v.copy())}


def minibatch_epochs(model, optimizer, x, a, logp_old, adv, returns, config: PPOConfig, generator: torch.Generator) -> list:
    """``update_epochs`` epochs of clipped PPO over the rollout (numpy arrays); the last epoch's
    statistics per minibatch. The module and the optimizer's state hold the result afterwards."""
    flat = FlatParams(model)
    adam = Adam(flat, optimizer)
    grad = np.zeros_like(flat.flat)
    xs = (x * model.scale.numpy()).astype(np.float32)
    n = len(xs)
    stats: list = []
    for _ in range(config.update_epochs):
        stats = []
        perm = torch.randperm(n, generator=generator).numpy()
        for start in range(0, n, config.minibatch_size):
            idx = perm[start : start + config.minibatch_size]
            stats.append(loss_and_grad(flat, flat.flat, grad, xs[idx], a[idx], logp_old[idx], adv[idx], returns[idx], config))
            norm = float(np.sqrt(np.dot(grad, grad)))
            coef = config.max_grad_norm / (norm + 1e-6)
            if coef < 1.0:
                grad *= coef
            adam.apply(grad)
    flat.write_back()
    adam.write_back()
    return stats

"""The weighted deduction of ∂ILP, in torch: slot weights over candidate clauses, trained by BCE.

Each target has ``S`` clause slots; slot ``s`` holds a softmax ``ω_s`` over the candidates plus one
clause that derives nothing (⊥), so a slot can stay empty. The valuation of a labelled example
(a ground head atom in a world) is the probabilistic sum over slots,

    p = 1 − Π_s (1 − Σ_c ω_sc · v_c),

where ``v_c`` is the candidate's valuation of the atom: the max over its substitutions of the
product of its body atoms' valuations. The learner's bodies hold input facts only (valuation 1;
targets are not recursive), so one deduction step suffices and ``v_c`` is 1 exactly when clingo
grounded an instance of ``c`` with that head (:mod:`hilp.learner.coverage`): a 0/1 matrix of
examples × candidates, computed once. Examples with equal rows and labels are merged (weights
added), which makes training cost depend on how varied the data is, not on how long the log is.

:func:`fit` is a pure function from that matrix, labels and costs to slot weights. The trained
weights choose the program (:func:`program`: each slot's argmax, ⊥ meaning no clause), so training is
made to end crisp: the softmax temperature is annealed (1 → 0.05), an entropy term ramped in pushes
each slot to one-hot, a small sparsity term prices each slot that holds a clause (half of the
restarts at a description length's price, ``TrainSettings.price``), and several seeded restarts
train side by side; they are ranked by the weighted errors of the programs they say.
Each step's gradient is derived by hand (:func:`loss_and_grad`, the same values as autograd's on
:func:`loss`): a few matrix products over all restarts' slots at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from .extract import crisp_errors

torch.set_num_threads(1)  # hundreds of tiny ops per step: threads cost more than they give


@dataclass(frozen=True)
class TrainSettings:
    restarts: int = 4
    steps: int = 300
    lr: float = 0.3
    init_scale: float = 1.0
    # The slot softmax is taken at a temperature annealed geometrically from `temperature` to
    # `final_temperature` over `steps`, so that each slot ends near one-hot (a crisp choice).
    temperature: float = 1.0
    final_temperature: float = 0.05
    # Entropy of each slot's softmax (normalised to [0, 1]) added to the loss with this weight,
    # ramped in linearly over the steps: early on slots explore, at the end they commit.
    entropy: float = 0.05
    # Cost of a slot that holds a clause (1 − its ⊥ weight), per slot, relative to the loss: empty
    # slots are preferred where a clause adds nothing.
    sparsity: float = 0.002
    # The second half of the restarts (restarts // 2) price each slot that holds a clause at this
    # many times the log of the number of candidates (the nats to name one: a description length),
    # relative to the examples' summed cost, where that is more than ``sparsity``: they say the
    # program that spends no clause to exclude a noisy failure or two, the others the one that
    # does, and the choice between them (TaskLearner.fit) keeps the simpler where the two are
    # within noise. 0: every restart at ``sparsity``.
    price: float = 4.0
    patience: int = 30  # early stop when the programs the weights say stay the same this many steps
    settled: float = 0.98  # ... and every slot's largest weight is at least this
    batch: int = 65536  # distinct rows per minibatch (whole batch below this)


@dataclass
class Fit:
    weights: np.ndarray  # (slots, candidates + 1): softmax per slot at the final temperature; last column ⊥
    loss: float  # the soft loss at the end
    epochs: int
    errors: float = 0.0  # weighted crisp errors of the program read from the weights (see `program`)
    restart: int = 0


def program(weights: np.ndarray) -> list[int]:
    """The crisp program the weights say: each slot's argmax candidate, unless it is ⊥."""
    n_cand = weights.shape[1] - 1
    return sorted({int(j) for j in np.argmax(weights, axis=1).tolist() if j < n_cand})


def compress(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Merge examples with equal rows and labels, adding their weights."""
    if len(labels) == 0:
        return matrix, labels, weights
    packed = np.packbits(np.concatenate([matrix, labels[:, None].astype(bool)], axis=1), axis=1)
    keys = np.ascontiguousarray(packed).view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    merged = np.bincount(inverse.ravel(), weights=weights, minlength=len(first))
    return matrix[first], labels[first], merged


def valuation(matrix: torch.Tensor, omega: torch.Tensor) -> torch.Tensor:
    """p per example: probabilistic sum over slots of the slot's softmax-weighted clause valuations.

    ``omega``: (..., slots, candidates + 1) — leading dimensions (restarts) give leading
    dimensions of the result, (..., examples).
    """
    q = matrix @ omega[..., :-1].transpose(-1, -2)  # (..., examples, slots); ⊥ (last) derives nothing
    return 1.0 - torch.prod(1.0 - q, dim=-1)


def bce(p: torch.Tensor, y: torch.Tensor, w: torch.Tensor) -> torch.Tensor:
    """Weighted binary cross-entropy over the last dimension (one value per leading index)."""
    p = p.clamp(1e-6, 1 - 1e-6)
    return -(w * (y * torch.log(p) + (1 - y) * torch.log(1 - p))).sum(dim=-1) / w.sum()


def entropy(omega: torch.Tensor) -> torch.Tensor:
    """Mean entropy of the slots' softmaxes (last dimension), divided by its largest value
    (uniform = 1); one value per leading index."""
    h = -(omega * torch.log(omega.clamp_min(1e-12))).sum(dim=-1)
    return h.mean(dim=-1) / max(float(np.log(omega.shape[-1])), 1e-9)


class Adam:
    """Adam on one tensor (torch.optim would import torch's compiler stack: seconds at start-up)."""

    def __init__(self, param: torch.Tensor, lr: float, betas: tuple = (0.9, 0.999), eps: float = 1e-8):
        self.param, self.lr, self.betas, self.eps = param, lr, betas, eps
        self.m = torch.zeros_like(param)
        self.v = torch.zeros_like(param)
        self.t = 0

    @torch.no_grad()
    def step(self, g: torch.Tensor) -> None:
        b1, b2 = self.betas
        self.t += 1
        self.m.mul_(b1).add_(g, alpha=1 - b1)
        self.v.mul_(b2).addcmul_(g, g, value=1 - b2)
        # lr · m̂ / (√v̂ + eps) with m̂, v̂ the bias-corrected moments, in torch.optim.Adam's order of operations
        denom = (self.v.sqrt() / math.sqrt(1 - b2**self.t)).add_(self.eps)
        self.param.addcdiv_(self.m, denom, value=-self.lr / (1 - b1**self.t))


def loss(logits: torch.Tensor, m: torch.Tensor, y: torch.Tensor, w: torch.Tensor, tau: float, entropy_weight: float, sparsity: float | torch.Tensor) -> torch.Tensor:
    """The training loss per restart: BCE of the valuation, the entropy term, the sparsity term.

    ``logits``: (restarts, slots, candidates + 1); ``sparsity``: one, or one per restart. What :func:`loss_and_grad` computes by hand.
    """
    omega = torch.softmax(logits / tau, dim=-1)
    out = bce(valuation(m, omega), y, w)
    return out + entropy_weight * entropy(omega) + sparsity * (1 - omega[..., -1]).sum(dim=-1)


@torch.no_grad()
def loss_and_grad(logits: torch.Tensor, m: torch.Tensor, y: torch.Tensor, w: torch.Tensor, tau: float, entropy_weight: float, sparsity: float | torch.Tensor, *, value: bool = True) -> tuple[torch.Tensor | None, torch.Tensor]:
    """(:func:`loss` per restart, the gradient of its sum with respect to ``logits``), derived by
    hand: the same values as autograd's (tests/learner/test_weights_and_extraction.py), in a few
    large matrix products instead of a graph of small operations (about 2× faster a step).
    ``value`` off: (None, the gradient), what :func:`fit` needs (the loss costs a quarter of the
    operations of a step).

    With ``q_s`` a slot's valuation and ``p = 1 − Π_s (1 − q_s)``, ``∂p/∂q_s = Π_{s'≠s} (1 − q_s')``;
    the slots of every restart are one (restarts · slots) × candidates matrix, so each direction is
    one matrix product.
    """
    return _Step(m, y, w).run(logits, tau, entropy_weight, sparsity, value)


class _Step:
    """:func:`loss_and_grad` with what depends on the examples only (labels, costs) computed once,
    for the steps of one (mini)batch."""

    def __init__(self, m: torch.Tensor, y: torch.Tensor, w: torch.Tensor):
        self.m, self.y = m, y[:, None]
        ww = (w / w.sum())[:, None]
        self.ww = ww
        self.pos, self.neg = -ww * self.y, ww * (1 - self.y)  # ∂BCE/∂p = pos / p + neg / (1 − p)

    def run(self, logits: torch.Tensor, tau: float, entropy_weight: float, sparsity: float | torch.Tensor, value: bool = True) -> tuple[torch.Tensor | None, torch.Tensor]:
        m = self.m
        r, s, c1 = logits.shape
        omega = torch.softmax(logits / tau, dim=-1)
        slots = omega[..., :-1].reshape(r * s, c1 - 1)  # ⊥ (last) derives nothing
        q = (m @ slots.T).view(-1, r, s)  # (examples, restarts, slots)
        rest = 1.0 - q
        none = torch.prod(rest, dim=-1)  # 1 − p: (examples, restarts)
        p = 1.0 - none
        pc = p.clamp(1e-6, 1 - 1e-6)
        dp = (self.pos / pc + self.neg / (1 - pc)) * ((p >= 1e-6) & (p <= 1 - 1e-6))
        # ∂p/∂q_s = Π_{s'≠s} (1 − q_s') = (1 − p) / (1 − q_s) wherever dp is not 0: there 1 − p ≥ 1e-6,
        # so every 1 − q_s ≥ 1e-6 too (a q_s of 1 makes p 1, outside the clamp, where dp is 0)
        dq = ((dp * none)[..., None] / rest.clamp_min(1e-30)).reshape(-1, r * s)  # (examples, restarts · slots)
        domega = torch.zeros_like(omega)
        domega[..., :-1] = (dq.T @ m).view(r, s, c1 - 1)
        log_omega = torch.log(omega.clamp_min(1e-12))
        norm = max(float(np.log(c1)), 1e-9)
        domega -= (entropy_weight / (s * norm)) * (log_omega + (omega > 1e-12))
        sp = torch.as_tensor(sparsity, dtype=omega.dtype).reshape(-1, 1)  # one, or one per restart
        domega[..., -1] -= sp
        grad = omega * (domega - (domega * omega).sum(dim=-1, keepdim=True)) / tau  # through the softmax
        if not value:
            return None, grad
        yy, ww = self.y, self.ww
        total = -(ww * (yy * torch.log(pc) + (1 - yy) * torch.log(1 - pc))).sum(dim=0)
        total += entropy_weight * (-(omega * log_omega).sum(dim=-1)).mean(dim=-1) / norm
        total += sp.view(-1) * (1 - omega[..., -1]).sum(dim=-1)
        return total, grad


def fit(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray, slots: int, seed: int, settings: TrainSettings = TrainSettings()) -> list[Fit]:
    """Slot weights for a 0/1 example × candidate ``matrix`` (rows already compressed), one
    :class:`Fit` per restart, best first: fewest weighted crisp errors of the program the weights
    say (:func:`program`), then fewest clauses, then the lowest soft loss.

    ``weights`` are the examples' costs (a missed positive may cost more than a wrong negative).
    The restarts are trained side by side, as one batch of independent slot sets. Training stops
    when every restart's slots are settled (each slot's largest weight at least ``settled``) and
    the programs they say have not changed for ``patience`` steps, or after ``steps``.
    """
    n, c = matrix.shape
    m = torch.as_tensor(matrix, dtype=torch.float32)
    y = torch.as_tensor(labels, dtype=torch.float32)
    w = torch.as_tensor(weights, dtype=torch.float32)
    crisp = matrix.astype(bool)
    r = settings.restarts
    decay = (settings.final_temperature / settings.temperature) ** (1.0 / max(settings.steps, 1))
    gen = torch.Generator().manual_seed(seed)
    init = [torch.randn(slots, c + 1, generator=torch.Generator().manual_seed(seed * 1000 + k)) for k in range(r)]
    logits = torch.stack(init) * settings.init_scale  # (restarts, slots, c + 1)
    opt = Adam(logits, settings.lr)
    tau, epoch, last, same = settings.temperature, 0, None, 0
    sparsity = float(settings.sparsity)
    if settings.price > 0 and r > 1:
        priced = max(settings.sparsity, settings.price * math.log(c + 1) / max(float(w.sum()), 1e-9))
        sparsity = torch.tensor([settings.sparsity] * (r - r // 2) + [priced] * (r // 2), dtype=torch.float32)
    batches = [_Step(m, y, w)]  # the whole batch; minibatches are drawn each step above ``settings.batch`` rows
    for epoch in range(1, settings.steps + 1):
        tau = settings.temperature * decay**epoch
        ramp = epoch / settings.steps
        if n > settings.batch:
            order = torch.randperm(n, generator=gen)
            batches = [_Step(m[rows], y[rows], w[rows]) for rows in (order[i : i + settings.batch] for i in range(0, n, settings.batch))]
        for batch in batches:
            _, grad = batch.run(logits, tau, settings.entropy * ramp, sparsity, value=False)
            opt.step(grad)
        with torch.no_grad():
            top = torch.softmax(logits / tau, dim=-1).max(dim=-1)
        now = top.indices
        same = same + 1 if last is not None and torch.equal(now, last) else 0
        last = now
        if same >= settings.patience and float(top.values.min()) >= settings.settled:
            break
    with torch.no_grad():
        omega = torch.softmax(logits / tau, dim=-1)
        final = bce(valuation(m, omega), y, w).tolist()
    fits = []
    for k in range(r):
        weights_k = omega[k].numpy()
        fits.append(Fit(weights_k, final[k], epoch, crisp_errors(crisp, labels, weights, program(weights_k)), k))
    fits.sort(key=lambda f: (round(f.errors, 9), len(program(f.weights)), f.loss, f.restart))
    return fits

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

:func:`fit` is a pure function from that matrix, labels and weights to slot weights: a few restarts
from seeded initialisations, Adam, early stop; the restart with the lowest loss wins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

torch.set_num_threads(1)  # hundreds of tiny ops per step: threads cost more than they give


@dataclass(frozen=True)
class TrainSettings:
    restarts: int = 3
    steps: int = 400
    lr: float = 0.3
    init_scale: float = 1.0
    tolerance: float = 1e-5  # early stop when the loss improves less than this over `patience` steps
    patience: int = 40
    target_loss: float = 1e-3  # or when it is this low
    batch: int = 65536  # distinct rows per minibatch (whole batch below this)


@dataclass
class Fit:
    weights: np.ndarray  # (slots, candidates + 1): softmax per slot; the last column is ⊥
    loss: float
    epochs: int


def compress(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Merge examples with equal rows and labels, adding their weights."""
    if len(labels) == 0:
        return matrix, labels, weights
    packed = np.packbits(np.concatenate([matrix, labels[:, None].astype(bool)], axis=1), axis=1)
    keys = np.ascontiguousarray(packed).view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    merged = np.bincount(inverse.ravel(), weights=weights, minlength=len(first))
    return matrix[first], labels[first], merged


def valuation(matrix: torch.Tensor, logits: torch.Tensor) -> torch.Tensor:
    """p per example: probabilistic sum over slots of the slot's softmax-weighted clause valuations."""
    omega = torch.softmax(logits, dim=1)[:, :-1]  # drop ⊥: it derives nothing
    q = matrix @ omega.T  # (examples, slots)
    return 1.0 - torch.prod(1.0 - q, dim=1)


def bce(p: torch.Tensor, y: torch.Tensor, w: torch.Tensor) -> torch.Tensor:
    p = p.clamp(1e-6, 1 - 1e-6)
    return -(w * (y * torch.log(p) + (1 - y) * torch.log(1 - p))).sum() / w.sum()


class Adam:
    """Adam on one tensor (torch.optim would import torch's compiler stack: seconds at start-up)."""

    def __init__(self, param: torch.Tensor, lr: float, betas: tuple = (0.9, 0.999), eps: float = 1e-8):
        self.param, self.lr, self.betas, self.eps = param, lr, betas, eps
        self.m = torch.zeros_like(param)
        self.v = torch.zeros_like(param)
        self.t = 0

    @torch.no_grad()
    def step(self) -> None:
        b1, b2 = self.betas
        g = self.param.grad
        self.t += 1
        self.m.mul_(b1).add_(g, alpha=1 - b1)
        self.v.mul_(b2).addcmul_(g, g, value=1 - b2)
        m_hat = self.m / (1 - b1**self.t)
        v_hat = self.v / (1 - b2**self.t)
        self.param.sub_(self.lr * m_hat / (v_hat.sqrt() + self.eps))


def fit(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray, slots: int, seed: int, settings: TrainSettings = TrainSettings()) -> Fit:
    """Slot weights for a 0/1 example × candidate ``matrix`` (rows already compressed)."""
    n, c = matrix.shape
    m = torch.as_tensor(matrix, dtype=torch.float32)
    y = torch.as_tensor(labels, dtype=torch.float32)
    w = torch.as_tensor(weights, dtype=torch.float32)
    best: Fit | None = None
    for restart in range(settings.restarts):
        gen = torch.Generator().manual_seed(seed * 1000 + restart)
        logits = (torch.randn(slots, c + 1, generator=gen) * settings.init_scale).requires_grad_()
        opt = Adam(logits, settings.lr)
        history: list[float] = []
        epoch = 0
        for epoch in range(1, settings.steps + 1):
            order = torch.randperm(n, generator=gen) if n > settings.batch else None
            for start in range(0, n, settings.batch):
                rows = order[start : start + settings.batch] if order is not None else slice(None)
                loss = bce(valuation(m[rows], logits), y[rows], w[rows])
                logits.grad = None
                loss.backward()
                opt.step()
            history.append(float(loss.detach()))
            if history[-1] < settings.target_loss:
                break
            if len(history) > settings.patience and history[-settings.patience - 1] - history[-1] < settings.tolerance:
                break
        with torch.no_grad():
            final = float(bce(valuation(m, logits), y, w))
        if best is None or final < best.loss - 1e-9:
            best = Fit(torch.softmax(logits.detach(), dim=1).numpy(), final, epoch)
    assert best is not None
    return best

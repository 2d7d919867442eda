"""Settings of the DQN option (:class:`OptionConfig`), apart from :mod:`hilp.agents.options` so
that a domain can declare its own defaults without importing torch (``hilp record`` runs without it)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class OptionConfig:
    eta: float = 10.0  # intrinsic reward η for reaching the subgoal (eq. 1)
    hidden: int = 32  # units in each of the option network's two hidden layers (Appendix C)
    lr: float = 3e-3  # Adam learning rate of the option network
    gamma: float = 0.95  # discount of the option's intrinsic return
    buffer: int = 20000  # replay capacity, low-level transitions
    batch: int = 32  # minibatch of one DQN update
    learning_starts: int = 256  # low-level steps before the first update
    train_every: int = 1  # low-level steps between DQN updates
    target_every: int = 500  # DQN updates between target-network copies
    eps_start: float = 1.0  # option ε at the first step
    eps_end: float = 0.02  # option ε after eps_steps
    eps_steps: int = 4000  # low-level steps over which the option's ε decays linearly

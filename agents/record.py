"""The random high-level explorer behind ``hilp record``, for any registered domain.

Each episode resets the world (seeded from ``seed``), then attempts subgoals drawn by the domain's
explorer (:meth:`Domain.explore`) with the domain's oracle low level through the subtask solver,
until the task is done, the world's episode limit is spent (an attempt that the limit cut short
is not logged: it says nothing of its subgoal), or ``domain.record_subgoals`` attempts were made.
The oracle knows the world, so one trial per attempt tells what K would; ``noise`` P records each
would-be success as a failure with probability P (world restored), as an immature option fails in
the paper.
No torch here.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Iterator, Optional

import numpy as np

from hilp.logic.transitions import Transition

from .domain import Domain
from .solver import attempt


def record(domain: Domain, episodes: int = 20, seed: int = 0, noise: float = 0.0, on_episode: Optional[Callable[[], None]] = None, *, trials: int = 1) -> Iterator[Transition]:
    """Transitions of ``episodes`` explorer episodes; each carries ``episode``, ``reward``, ``steps``, ``env``."""
    rng = np.random.default_rng(seed)
    oracle = domain.oracle()
    for episode in range(episodes):
        domain.reset(seed=int(rng.integers(2**31)))
        for _ in range(domain.record_subgoals):
            att = attempt(domain, domain.explore(rng), oracle, trials, domain.record_budget, rng, noise=noise)
            if not att.cut:  # a trial the episode's limit stopped says nothing of its subgoal: not logged
                yield replace(att.transition, episode=episode)
            if domain.solved or domain.truncated:
                break
        if on_episode is not None:
            on_episode()

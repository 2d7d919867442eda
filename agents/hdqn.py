"""``--agent hdqn``: hierarchical DQN after Kulkarni et al. (2016), the paper's regular-HRL baseline.

h-DQN has a meta-controller choosing goals and a controller learning goal-conditioned policies
from intrinsic reward. Here it is the same hierarchy as the paper's method (:mod:`.hierarchy`):
the same goal-conditioned DQN option and subtask solver, the same eq. (2) extrinsic reward and
the same tabular high-level Q-learner over symbolic states (ε 0.3 → 0.03) — and no transition
model: every high-level update comes from a real subtask attempt. The paper's Appendix C runs its
baselines exactly so ("Q learning is adopted in both high and low levels").
"""

from __future__ import annotations

from .hierarchy import Hierarchy


class HDQNAgent(Hierarchy):
    """Model-free hierarchical Q-learning: real episodes only."""

    name = "hdqn"

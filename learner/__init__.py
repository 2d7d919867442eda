"""Torch ∂ILP: learns rule files from transition logs (issue 4; docs/induce.md).

- :func:`induce` — a whole log to a :class:`hilp.logic.rulefile.RuleFile` (what ``hilp induce`` runs).
- :class:`Model` — the same learner, fed transitions incrementally by an agent.
- :class:`Settings` — seed, rounds, search and training settings.

The pieces, each usable on its own: :mod:`.examples` (tasks per target), :mod:`.candidates`
(refinement search), :mod:`.coverage` (clingo grounding to example ids), :mod:`.model` (the torch
weights and the program they say), :mod:`.extract` (pruning, the crisp program's comments),
:mod:`.target` (one target's learner).
"""

from .incremental import Model
from .induce import Result, Settings, induce

__all__ = ["Model", "Result", "Settings", "induce"]

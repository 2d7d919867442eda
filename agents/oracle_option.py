"""The oracle ablation (``hilp train --option oracle``): a domain's oracle low level in the learned option's place.

Every agent's high level (``ilp``, ``hdqn``, ``sdrl``) normally drives the learned option the domain
makes (:meth:`hilp.agents.domain.Domain.make_option`). The ablation swaps it for the domain's
oracle (:meth:`~hilp.agents.domain.Domain.oracle`, the low level ``hilp record`` runs), so that what
is left to learn is the high level alone: how fast an agent learns *which* subgoals to set, with
options that are already perfect. It is never the default, and a run made with it says so — its
``config.json`` and checkpoint hold ``option: oracle``, and its ``rules.lp`` header, curve title and
closing line name the ablation.

:class:`OracleOption` gives an oracle :class:`~hilp.agents.domain.Policy` the interface of a learned
:class:`~hilp.agents.domain.Option`: ε is 0 (the oracle does not explore; the solver's per-trial ε
is passed on and ignored), η is the learned option's (so eq. (1) rewards read the same), and
``observe`` counts the steps it is shown and learns nothing. Trials keep the learned option's step
budget (the domain's ``budget``, T_s), so the oracle plays under the same limits. A domain whose
oracle cannot start a trial (its ``begin`` refuses) gives a failed trial of no step, as a learned
option outside its initiation set does.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
import torch

from hilp.logic.errors import InputError
from hilp.logic.terms import Atom

from .domain import Policy

KINDS = ("learned", "oracle")  # hilp train --option: the learned option (the default), or the oracle ablation
DEFAULT = "learned"
HELP = ("low level: 'learned' (the domain's learned option, the default) or 'oracle' (an ablation: the "
        "domain's oracle low level in its place, so only the high level learns; the run says so)")


class OracleOption:
    """A domain's oracle low level behind the learned option's interface (the module docstring)."""

    epsilon = 0.0  # the oracle never explores

    def __init__(self, oracle: Policy, eta: float = 10.0):
        self.oracle = oracle
        self.reads_input = oracle.reads_input
        self.eta = eta
        self.steps = 0  # low-level steps shown to it (and not learned from)

    def begin(self, subgoal: Atom, x: Optional[np.ndarray]) -> bool:
        return self.oracle.begin(subgoal, x)

    def act(self, x: Optional[np.ndarray], rng: np.random.Generator, explore: bool, epsilon: Optional[float]) -> Any:
        return self.oracle.act(x, rng, False, None)

    def observe(self, x, a, r: float, x2, terminal: bool, truncated: bool, rng: np.random.Generator) -> None:
        self.steps += 1

    def remember(self, x, a, r: float, x2, terminal: bool) -> None:
        """Hindsight copies teach an oracle nothing."""

    def losses(self) -> dict:
        return {}

    def state_dict(self) -> dict:
        return {"oracle": torch.tensor([self.steps])}

    def load_state_dict(self, d: dict) -> None:
        if "oracle" not in d:
            raise KeyError("the saved low level is a learned option, not the oracle (--option oracle)")
        self.steps = int(d["oracle"][0])


def check_kind(kind: str) -> str:
    if kind not in KINDS:
        raise InputError("--option", f"unknown low level {kind!r}; expected one of {', '.join(KINDS)}")
    return kind


def use_oracle(agent, pretrain: int = 0) -> None:
    """Put ``agent``'s domain's oracle in place of its learned option (``hilp train --option oracle``)."""
    if pretrain:
        raise InputError("--pretrain", "pre-trains the learned option; the oracle low level (--option oracle) has nothing to learn")
    agent.option = OracleOption(agent.domain.oracle(), eta=agent.option.eta)


def label(kind: str, short: bool = False) -> str:
    """How a run names its low level in headers (``short``: in a plot's title); '' for the learned option."""
    if check_kind(kind) != "oracle":
        return ""
    return ", oracle low level (ablation)" if short else " with the oracle low level (--option oracle, an ablation)"

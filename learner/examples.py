"""Learning tasks from transitions: one per target predicate, worlds labelled by the contract.

A :class:`Task` is what ∂ILP learns one predicate from: a list of *worlds* (the facts one part of
the contract sees in one transition, :mod:`hilp.logic.contract`) and, per world, which ground atoms
of the target are true (positives) and which are neither true nor false (don't care). Every other
ground atom of the target that a candidate derives in a world is a negative: the closed world over
all atoms of the target, not just the attempted one (see ``docs/induce.md``).

- **precondition** (target: the subgoal predicate): a successful transition makes its subgoal a
  positive; every other subgoal atom is a negative, the attempted one included on a failure.
- **add** (target: an event predicate ``e``): over successful transitions, the ``e`` atoms added are
  positives; ``e`` atoms already true before are don't care (deriving them changes nothing).
- **delete** (target ``del(e(...))``): over successful transitions, an ``e`` atom true before and gone
  after is a positive; one true before and still true a negative. Atoms not true before are don't
  care (deleting them changes nothing).

Identical worlds (same facts, same labels) are merged; their count is the world's weight, so a long
log that repeats itself costs what its distinct transitions cost.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from hilp.logic import contract
from hilp.logic.refinement import EFFECT, PRECONDITION
from hilp.logic.signature import DEL, Signature
from hilp.logic.terms import Atom, Const
from hilp.logic.transitions import Transition

ADD, DELETE = "add", "delete"


@dataclass(frozen=True, order=True)
class Target:
    """A predicate to learn: the subgoal (precondition), an event (add), or ``del`` of an event."""

    part: str  # PRECONDITION or EFFECT
    pred: str
    arity: int
    delete: bool = False

    @property
    def kind(self) -> str:
        return PRECONDITION if self.part == PRECONDITION else (DELETE if self.delete else ADD)

    def head_atom(self, a: Atom) -> Atom:
        """The atom a clause of this target derives for target atom ``a`` (``del(a)`` for deletes)."""
        if not self.delete:
            return a
        return Atom(DEL, (a if a.args else Const(a.pred),))

    def __str__(self) -> str:
        name = f"{self.pred}/{self.arity}"
        return f"del({name})" if self.delete else name


@dataclass
class Task:
    """The examples of one target: deduplicated worlds, their labels and weights."""

    target: Target
    worlds: list = field(default_factory=list)  # frozenset of facts per world
    positives: list = field(default_factory=list)  # frozenset of head atoms per world
    ignored: list = field(default_factory=list)  # frozenset of head atoms per world (don't care)
    weights: list = field(default_factory=list)  # transitions merged into each world
    first: list = field(default_factory=list)  # index of the first transition of each world
    _keys: dict = field(default_factory=dict, repr=False)

    def add(self, facts: frozenset, positives: frozenset, ignored: frozenset, source: int, weight: int = 1) -> int:
        """Add one world (merged with an identical one); returns its index."""
        key = (facts, positives, ignored)
        w = self._keys.get(key)
        if w is None:
            w = self._keys[key] = len(self.worlds)
            self.worlds.append(facts)
            self.positives.append(positives)
            self.ignored.append(ignored)
            self.weights.append(0)
            self.first.append(source)
        self.weights[w] += weight
        return w

    def __len__(self) -> int:
        return len(self.worlds)

    def weight_array(self) -> np.ndarray:
        return np.asarray(self.weights, dtype=np.float64)

    def positive_weight(self) -> float:
        return float(sum(w * len(p) for w, p in zip(self.weights, self.positives)))


def targets(signature: Signature) -> list[Target]:
    """Every target of a signature: the subgoal, then per event (by name) its add and delete target."""
    sub = signature.subgoal
    out = [Target(PRECONDITION, sub.name, sub.arity)]
    for e in sorted(signature.events, key=lambda p: p.name):
        out.append(Target(EFFECT, e.name, e.arity))
        out.append(Target(EFFECT, e.name, e.arity, delete=True))
    return out


class TaskBuilder:
    """Turns transitions into the tasks of every target, incrementally (the agent adds as it goes)."""

    def __init__(self, signature: Signature):
        self.signature = signature
        self.tasks: dict[Target, Task] = {t: Task(t) for t in targets(signature)}
        self.count = 0  # transitions added so far

    def add(self, transitions: Sequence[Transition]) -> None:
        sig = self.signature
        events = {t.pred: t for t in self.tasks if t.part == EFFECT and not t.delete}
        deletes = {t.pred: t for t in self.tasks if t.delete}
        pre = self.tasks[next(t for t in self.tasks if t.part == PRECONDITION)]
        for t in transitions:
            i = self.count
            self.count += 1
            facts = contract.precondition_facts(t.state, t.subgoal, sig)
            pre.add(facts, frozenset({t.subgoal}) if t.success else frozenset(), frozenset(), i)
            if not t.success:
                continue
            facts = contract.effect_facts(t.state, t.subgoal, sig, observed=t.next_state)
            before = _by_pred(t.state, events)
            after = _by_pred(t.next_state, events)
            for name, target in events.items():
                was, now = before.get(name, frozenset()), after.get(name, frozenset())
                self.tasks[target].add(facts, now - was, was, i)
                d = deletes[name]
                gone = frozenset(d.head_atom(a) for a in was - now)
                self.tasks[d].add(facts, gone, frozenset(), i)

    def ordered(self) -> list[Task]:
        return [self.tasks[t] for t in targets(self.signature)]


def build_tasks(transitions: Sequence[Transition], signature: Signature) -> list[Task]:
    """The tasks of every target of ``signature`` from ``transitions``, in :func:`targets` order."""
    builder = TaskBuilder(signature)
    builder.add(transitions)
    return builder.ordered()


def _by_pred(atoms, wanted: dict) -> dict[str, frozenset]:
    out: dict[str, set] = {}
    for a in atoms:
        if a.pred in wanted and a.arity == wanted[a.pred].arity:
            out.setdefault(a.pred, set()).add(a)
    return {k: frozenset(v) for k, v in out.items()}

"""Scoring a rule file against a transition log by the contract (what ``hilp check`` prints)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

from .contract import dynamic_atoms
from .simulate import Prediction, Query, Simulator
from .transitions import Transition

BATCH = 4096


@dataclass(frozen=True)
class Mistake:
    transition: Transition
    prediction: Prediction
    kind: str  # "precondition" or "next state"

    def describe(self, signature) -> str:
        t, p = self.transition, self.prediction
        where = f"line {t.line}" if t.line else "transition"
        if self.kind == "precondition":
            expected = "success" if t.success else "failure"
            got = "success" if p.success else "failure"
            extra = ""
            if p.wrong_subgoals:
                extra = "; also derived " + ", ".join(sorted(map(str, p.wrong_subgoals)))
            return f"{where}: {t.subgoal}: predicted {got}, logged {expected}{extra}"
        want, got = dynamic_atoms(t.next_state, signature), dynamic_atoms(p.next_state, signature)
        missing = ", ".join(sorted(map(str, want - got))) or "-"
        spurious = ", ".join(sorted(map(str, got - want))) or "-"
        return f"{where}: {t.subgoal}: next state missing {missing}; predicted but not logged {spurious}"


@dataclass
class Report:
    transitions: int = 0
    precondition_correct: int = 0
    successes: int = 0
    next_state_correct: int = 0
    mistakes: list = field(default_factory=list)

    @property
    def precondition_accuracy(self) -> float:
        return self.precondition_correct / self.transitions if self.transitions else 0.0

    @property
    def next_state_accuracy(self) -> float:
        return self.next_state_correct / self.successes if self.successes else 1.0


def precondition_ok(t: Transition, p: Prediction) -> bool:
    """Derived subgoal atoms are exactly {g} on a success, none on a failure."""
    return p.derived_subgoals == (frozenset({t.subgoal}) if t.success else frozenset())


def next_state_ok(t: Transition, p: Prediction, signature) -> bool:
    """A logged success predicted as one, with the same events and subgoal atoms after."""
    return p.success and dynamic_atoms(p.next_state, signature) == dynamic_atoms(t.next_state, signature)


def predict(sim: Simulator, transitions: Sequence[Transition]) -> list[Prediction]:
    out: list[Prediction] = []
    for i in range(0, len(transitions), BATCH):
        chunk = transitions[i : i + BATCH]
        out.extend(sim.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in chunk]))
    return out


def score(sim: Simulator, transitions: Iterable[Transition]) -> Report:
    """The contract's accuracies of ``sim``'s rules on ``transitions``.

    Repeated transitions (logs repeat themselves) are simulated once and counted as often as they
    occur; a mistake is listed once, at its first occurrence.
    """
    counts: dict = {}
    first: dict = {}
    for t in transitions:
        key = (t.state, t.subgoal, t.next_state, t.success)
        counts[key] = counts.get(key, 0) + 1
        first.setdefault(key, t)
    distinct = list(first.values())
    report = Report(transitions=sum(counts.values()))
    for t, p in zip(distinct, predict(sim, distinct)):
        w = counts[(t.state, t.subgoal, t.next_state, t.success)]
        pre = precondition_ok(t, p)
        report.precondition_correct += w * pre
        if not pre:
            report.mistakes.append(Mistake(t, p, "precondition"))
        if t.success:
            report.successes += w
            if next_state_ok(t, p, sim.signature):
                report.next_state_correct += w
            elif pre:
                report.mistakes.append(Mistake(t, p, "next state"))
    return report

"""From trained slot weights to a crisp program a person would write.

- Candidates that derive exactly the same examples are one column for the weights; the column is
  shown as its simplest clause (:func:`simplicity`): the shortest body, then the fewest variables
  that occur in one literal only, then the fewest comparisons and variables, then the fewest
  argument places, then the text.
- The program is what the trained weights say: each slot's argmax clause unless that is ⊥ (the
  clause that derives nothing), :func:`hilp.learner.model.program`.
- Clauses whose removal adds no crisp error are dropped, smallest first (those that fire on
  nothing, duplicates, clauses subsumed by another, any whose examples the others cover), and
  counted. Nothing is added or swapped here (TaskLearner.simplest swaps a clause for a simpler one
  that derives the same examples, once the program is chosen).
- Each clause is commented with its weight and its coverage (positives covered / negatives
  wrongly covered, counted in transitions).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from hilp.logic.refinement import body_length
from hilp.logic.terms import Clause, Comparison, variables_of


def simplicity(c: Clause) -> tuple:
    """Order of preference between clauses that derive the same examples (smaller is simpler)."""
    counts = Counter(variables_of(c.head))
    for a in c.body_atoms():
        counts.update(variables_of(a))
    singletons = sum(1 for n in counts.values() if n == 1)  # variables of one literal only
    comparisons = sum(1 for b in c.body if isinstance(b, Comparison))
    # then the fewest argument places (a shorter text: a flag `f` before `c(X)`), and only
    # then the text, so that the alphabet decides nothing a clause's size can
    places = sum(len(a.args) for a in c.body_atoms())
    return (body_length(c), singletons, comparisons, len(counts), places, str(c))


def distinct_columns(matrix: np.ndarray, clauses: list[Clause]) -> list[int]:
    """Column indices, one per distinct column (the simplest clause of each), in column order."""
    if matrix.shape[1] == 0:
        return []
    packed = np.packbits(matrix.astype(bool), axis=0)
    keys = np.ascontiguousarray(packed.T).view(np.dtype((np.void, packed.shape[0]))).ravel()
    best: dict = {}
    for j, k in enumerate(keys.tolist()):
        if not matrix[:, j].any():
            continue  # fires on nothing
        if k not in best or simplicity(clauses[j]) < simplicity(clauses[best[k]]):
            best[k] = j
    return sorted(best.values())


@dataclass
class Chosen:
    clause: Clause
    weight: float  # the trained model's weight of the clause: its largest slot weight
    positives: float  # weighted positives it derives
    negatives: float  # weighted negatives it derives
    column: int


def extract(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray, clauses: list[Clause], columns: list[int], slot_weights: np.ndarray | None = None, miss_cost: float = 1.0) -> tuple[list[Chosen], int]:
    """The crisp program ``columns`` (read from the weights), less every clause whose removal adds
    no crisp error; and how many were dropped so.

    Crisp errors count a missed positive ``miss_cost`` times a wrongly derived negative.
    """
    pos, neg = labels == 1, labels == 0

    def size(j: int) -> tuple:
        return (float(weights[matrix[:, j]].sum()), simplicity(clauses[j]))

    cost = weights * np.where(labels == 1, miss_cost, 1.0)
    kept = prune(matrix, labels, cost, [j for j in columns if matrix[:, j].any()], size)
    out = []
    for j in kept:
        fired = matrix[:, j]
        w = float(slot_weights[:, j].max()) if slot_weights is not None else 0.0
        out.append(Chosen(clauses[j], w, float(weights[fired & pos].sum()), float(weights[fired & neg].sum()), j))
    out.sort(key=lambda ch: (-ch.positives, simplicity(ch.clause)))
    return out, len(columns) - len(kept)


def crisp_errors(matrix: np.ndarray, labels: np.ndarray, weights: np.ndarray, columns: list[int]) -> float:
    fired = matrix[:, columns].any(axis=1) if columns else np.zeros(len(labels), dtype=bool)
    return float(weights[fired != (labels == 1)].sum())


def prune(matrix, labels, weights, columns: list[int], size) -> list[int]:
    """Drop, smallest first, every clause whose removal does not add a crisp error."""
    base = crisp_errors(matrix, labels, weights, columns)
    for j in sorted(columns, key=size):
        rest = [k for k in columns if k != j]
        if crisp_errors(matrix, labels, weights, rest) <= base + 1e-9:
            columns = rest
    return columns


def greedy(matrix, labels, weights, columns: list[int], order: list[int], allowed=None) -> list[int]:
    """Add, one at a time, the (allowed) clause that removes the most crisp error, while one does.

    Not part of the learner's choice: the "greedy cover alone" ablation (``Settings.choose``).
    """
    columns = list(columns)
    fired = matrix[:, columns].any(axis=1) if columns else np.zeros(len(labels), dtype=bool)
    signed = np.where(labels == 1, -1.0, 1.0) * weights  # change in error when a row starts firing
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    while True:
        delta = matrix[~fired].T.astype(np.float64) @ signed[~fired]
        delta[columns] = np.inf
        if allowed is not None:
            delta[~allowed] = np.inf
        k = int(np.lexsort((rank, delta))[0])
        if not delta[k] < -1e-9:
            return sorted(columns)
        columns.append(k)
        fired |= matrix[:, k]


def commented(ch: Chosen, total_positives: float) -> Clause:
    text = f"weight {_w(ch.weight)}; covers {_n(ch.positives)}/{_n(total_positives)} positives, {_n(ch.negatives)} negatives"
    return Clause(ch.clause.head, ch.clause.body, text)


def _w(x: float) -> str:
    """Two decimals; a small positive weight is never printed as 0.00."""
    return f"{x:.2f}" if x >= 0.005 or x <= 0 else f"{x:.1g}"


def _n(x: float) -> str:
    return str(int(round(x)))

"""Candidate clauses by refinement, driven by the examples (the paper's Appendix A).

Search starts from the most general clause of a target (:meth:`Refiner.roots_for`) and refines, level
by level, only the clauses that derive negatives — and, among those, the ``beam`` most precise ones;
it stops early once every positive it looks for is derived by a clause that derives no negative.
Each safe clause that derives at least one positive (of the *focus*, when one is given) is kept as a
candidate *beside* its refinements, so a right clause that a few noisy labels make look wrong stays
among the candidates and the weights, trained on all the data, decide. Search goes as deep as
``max_body`` allows, so long bodies are found where one step does not separate the examples.

Unsafe clauses on the way (a head variable not yet bound, as in ``e(Y) :- g(X).``) are refined but
never candidates; of their refinements only those that bind more of the head are followed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Optional, Sequence

import numpy as np

from hilp.logic.refinement import Refiner, body_length
from hilp.logic.terms import Clause, variables_of

from .coverage import Examples, cover


@dataclass(frozen=True)
class SearchSettings:
    beam: int = 5  # inconsistent clauses refined per level
    keep: int = 48  # consistent clauses kept per level (most positives first)


@dataclass
class Candidate:
    clause: Clause
    ids: np.ndarray  # examples derived (on the worlds searched)


def precision(p: float, n: float) -> float:
    """Laplace-corrected precision: prefers clauses that cover more at equal ratios."""
    return (p + 1.0) / (p + n + 2.0)


def unbound_head_vars(c: Clause) -> int:
    bound = {v for a in c.body_atoms() for v in variables_of(a)}
    return sum(1 for v in set(variables_of(c.head)) if v not in bound)


def search(
    refiner: Refiner,
    roots: Sequence[Clause],
    examples: Examples,
    worlds: Sequence[int],
    settings: SearchSettings = SearchSettings(),
    focus: Optional[np.ndarray] = None,
    seen: Optional[set] = None,
    refine: Optional[Callable[[Clause], list]] = None,
    all_children: int = 0,
    stats: Optional[dict] = None,
    workers: int = 1,
) -> list[Candidate]:
    """Candidates reachable from ``roots``, refined where they derive negatives.

    ``focus``: ids of the positives that matter (the unexplained ones); by default all positives.
    ``seen``: texts of clauses already generated (updated), so that repeated searches add only new ones.
    ``refine``: the one-step refinement (default ``refiner.refine``; the learner passes a memoised one).
    ``all_children``: down to this level (roots are level 1), keep every clause met that derives a
    wanted positive, not only the beam (a clause that derives negatives: each refinement that
    excludes some is worth weighing).
    Refinements derive a subset of what their parent derives, so each level is grounded only on
    the worlds where a clause refined at the level before derives something.
    ``stats`` (updated when given): ``grounded``, clauses grounded; ``cut``, whether some level
    refined fewer clauses than deserved it (the beam, not the bounds, ended the search there).
    """
    stats = {} if stats is None else stats
    stats.setdefault("grounded", 0)
    stats.setdefault("cut", False)
    seen = set() if seen is None else seen
    refine = refine or refiner.refine
    frontier = [c for c in roots]
    parent_of: dict[str, tuple] = {}  # clause text -> (its parent's wanted positives, its parent's variables)
    found: list[Candidate] = []
    where = np.asarray(sorted(worlds), dtype=np.int64)
    explained = np.zeros(0, dtype=bool)  # wanted positives derived by a consistent candidate
    level = 0
    while frontier:
        level += 1
        safe = [c for c in frontier if c.is_safe()]
        coverage = cover(examples, safe, where, workers)
        stats["grounded"] += len(safe)
        labels, weights = examples.labels(), examples.weights()
        wanted = np.zeros(len(labels), dtype=bool)
        if focus is None:
            wanted[labels == 1] = True
        else:
            wanted[focus] = True
        wanted &= np.isin(np.asarray(examples.world, dtype=np.int64), where)  # on the worlds searched
        grown = np.zeros(len(labels), dtype=bool)  # ids only grow (new negatives)
        grown[: len(explained)] = explained
        explained = grown
        consistent, inconsistent = [], []
        for c, ids in zip(safe, coverage):
            p = float(weights[ids[wanted[ids]]].sum())
            if p <= 0:
                continue
            n = float(weights[ids[labels[ids] == 0]].sum())
            entry = (-precision(p, n), -p, len(c.body), str(c))
            (inconsistent if n > 0 else consistent).append((entry, n, Candidate(c, ids)))
        consistent.sort(key=lambda e: e[0])
        kept = _diverse([(e, cand) for e, _, cand in consistent], settings.keep, wanted & ~explained)
        found.extend(kept)
        for cand in kept:
            explained[cand.ids] = True
        # Refine for the positives still unexplained: rank by precision on those.
        open_ = wanted & ~explained
        parents = []
        for entry, n, cand in inconsistent:
            p = float(weights[cand.ids[open_[cand.ids]]].sum())
            if p > 0:
                parents.append(((-precision(p, n), -p) + entry[2:], cand))
        parents.sort(key=lambda e: e[0])
        unsafe = sorted((c for c in frontier if not c.is_safe()), key=str)[: settings.beam]
        if not parents and not unsafe:
            # every wanted positive has a clause that derives no negative: deeper adds nothing
            found.extend(cand for _, _, cand in sorted(inconsistent, key=lambda e: e[0])[: settings.beam])
            break
        picked = _diverse(parents, settings.beam, open_)
        picked += _carriers(parents, picked, parent_of, wanted, weights, settings.beam)
        if len(picked) < len(parents):
            stats["cut"] = True
        chosen = [cand.clause for cand in picked]
        found.extend(picked)
        if 1 < level <= all_children:
            found.extend(cand for _, _, cand in inconsistent)
        frontier = _children(refine, chosen + unsafe, seen)
        parent_p = {str(cand.clause): (float(weights[cand.ids[wanted[cand.ids]]].sum()), len(cand.clause.variables())) for cand in picked}
        parent_of = {}
        for parent in chosen:
            info = parent_p.get(str(parent))
            if info is not None:
                for r in refine(parent):
                    parent_of.setdefault(str(r), info)
        if not unsafe:
            w = np.asarray(examples.world, dtype=np.int64)
            hit = [w[cand.ids] for cand in picked]
            where = np.unique(np.concatenate(hit)) if hit else where[:0]
    return found


def _diverse(ranked: list, beam: int, open_: np.ndarray) -> list[Candidate]:
    """The ``beam`` best, then (up to ``beam`` more) the best clause for each unexplained
    positive that none of those derives.

    So a positive that the common clauses miss gets a clause refined for it — also when noise makes
    that clause less precise than the refinements of a common one.
    """
    out = [cand for _, cand in ranked[:beam]]
    covered = np.zeros(len(open_), dtype=bool)
    for cand in out:
        covered[cand.ids] = True
    for _, cand in ranked[beam:]:
        if len(out) >= 2 * beam:
            break
        fresh = open_[cand.ids] & ~covered[cand.ids]
        if fresh.any():
            out.append(cand)
            covered[cand.ids] = True
    return out


def _carriers(parents: list, picked: list, parent_of: dict, wanted: np.ndarray, weights: np.ndarray, beam: int) -> list[Candidate]:
    """Up to ``beam`` more clauses to refine: those whose last literal brings in a new variable and
    loses none of its parent's wanted positives (FOIL's determinate literals).

    Such a literal excludes nothing, so precision never ranks it, yet a later literal on its new
    variable may be what separates the examples (``q(Y,T)`` before ``e(T)``).
    """
    taken = {str(c.clause) for c in picked}
    out = []
    for _, cand in parents:
        key = str(cand.clause)
        info = parent_of.get(key)
        if key in taken or info is None:
            continue
        p = float(weights[cand.ids[wanted[cand.ids]]].sum())
        if p >= info[0] - 1e-9 and len(cand.clause.variables()) > info[1]:
            out.append(cand)
            if len(out) >= beam:
                break
    return out


def _children(refine: Callable[[Clause], list], parents: Iterable[Clause], seen: set) -> list[Clause]:
    out = []
    for parent in parents:
        unbound = unbound_head_vars(parent)
        for r in refine(parent):
            key = str(r)
            if key in seen:
                continue
            if not r.is_safe() and unbound_head_vars(r) >= unbound:
                continue  # follow unsafe clauses only while they bind more of the head
            seen.add(key)
            out.append(r)
    return sorted(out, key=lambda c: (body_length(c), str(c)))

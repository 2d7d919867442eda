"""The learner of one target: candidates, their coverage, trained weights, the program read from them.

:class:`TaskLearner` holds one target's state between calls (the incremental model keeps it):
candidates by data-driven refinement on a sample of the worlds (:mod:`.candidates`), coverage of
every candidate on all worlds (:mod:`.coverage`), slot weights by torch (:mod:`.model`), the crisp
program read from them, pruned and reduced (:mod:`.extract`); then rounds of refinement on what it
gets wrong, a widened search while positives stay missed, and a search past wrong clauses whose
failures are more than noise makes; the program kept has each clause written as the simplest
clause one item away that derives the same examples (:meth:`TaskLearner.simplest`). docs/induce.md.
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from dataclasses import dataclass, field, replace
from typing import Callable, Optional, Sequence

import numpy as np

from hilp.logic import limits
from hilp.logic.refinement import PRECONDITION, Refiner, head_target
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, Clause, Literal, Var, variables_of

from .candidates import SearchSettings, precision, search
from .coverage import Examples, cover
from .examples import Task
from .extract import Chosen, crisp_errors, distinct_columns, extract, greedy, prune, simplicity
from .model import TrainSettings, compress, fit, program

log = logging.getLogger(__name__)

# Settings.tolerance: failures a body item excludes that are less likely than SIGNIFICANCE to be
# noise (at the clause's own failure rate) are the world's. The ilp agent's rule model takes the
# option to fail at least OPTION_FAILURES of the time (Settings.failure_floor), so that one failure
# alone never is the world's (a clause with a thousand successes and no failure yet).
SIGNIFICANCE = 0.001
FEW = 3  # TaskLearner._search: failures' worlds of which a sample would hold fewer are searched on
OPTION_FAILURES = 0.01


def binomial_tail(k: int, n: int, p: float) -> float:
    """P(X >= k) for X ~ Binomial(n, p)."""
    if k <= 0:
        return 1.0
    if k > n or p <= 0.0:
        return 0.0
    if p >= 1.0:
        return 1.0
    lp, lq = math.log(p), math.log1p(-p)
    logs = [math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) + i * lp + (n - i) * lq for i in range(k, n + 1)]
    top = max(logs)
    return min(1.0, math.exp(top) * sum(math.exp(v - top) for v in logs))


def errors(labels: np.ndarray, weights: np.ndarray, fired: np.ndarray, miss: float) -> float:
    """Weighted errors of deriving the examples ``fired`` (a boolean mask): a missed positive costs
    ``miss``, a derived negative 1."""
    return miss * float(weights[(labels == 1) & ~fired].sum()) + float(weights[(labels == 0) & fired].sum())


def beyond(labels: np.ndarray, weights: np.ndarray, old: np.ndarray, new: np.ndarray, miss: float, significance: float = SIGNIFICANCE) -> bool:
    """Whether deriving the examples ``new`` (ids) instead of ``old`` errs less (a missed positive
    costs ``miss``), and the failures among those ``old`` derives and ``new`` does not are too
    many to be noise: a binomial tail below ``significance`` at the failure rate of ``new``'s
    examples (noise turns successes into failures, so it takes failures away in proportion to
    what it keeps)."""

    def mask(ids: np.ndarray) -> np.ndarray:
        fired = np.zeros(len(labels), dtype=bool)
        fired[ids] = True
        return fired

    if errors(labels, weights, mask(new), miss) >= errors(labels, weights, mask(old), miss):
        return False
    gone = np.setdiff1d(old, new)
    failures = round(float(weights[gone][labels[gone] == 0].sum()))
    derived = float(weights[new].sum())
    rate = float(weights[new][labels[new] == 0].sum()) / derived if derived else 0.0
    return failures > 0 and binomial_tail(failures, round(float(weights[gone].sum())), rate) < significance


def pick(held: tuple, train: tuple, miss: float, sizes: Sequence[int], searched: int = 1) -> int:
    """The index of the program to keep of several (:meth:`TaskLearner.pick`), from ``held`` and
    ``train``: each (labels, weights, a boolean mask per program of the examples it derives), and
    ``sizes``, the programs' clause counts; ``searched``, how many candidate clauses the programs
    were chosen from.

    On the held-out worlds, then on the training worlds among those left, the programs within
    noise of the one with the fewest errors there stay: those that miss no more of its positives
    and derive more failures by no more than noise makes likely (:func:`beyond`; on the training
    worlds at SIGNIFICANCE / ``searched``: the programs' clauses were chosen among that many for
    the failures they exclude there, so some exclude a few noisy failures by chance — a
    Bonferroni correction; the held-out worlds took no part in the choice). Of those left,
    the one that misses the fewest training positives (a logged success is certain), then has
    the fewest clauses (a failure or two that a clause more would exclude is noise), then the
    fewest training errors, then the fewest held-out errors; the latest among equals.
    """

    def equals(data: tuple, among: list[int], significance: float) -> list[int]:
        labels, weights, fired = data
        costs = [errors(labels, weights, fired[i], miss) for i in among]
        best = among[min(range(len(among)), key=lambda k: (round(costs[k], 9), -k))]
        pos = labels == 1

        def worse(i: int) -> bool:  # the best is better than i beyond noise
            if float(weights[pos & ~fired[best]].sum()) < float(weights[pos & ~fired[i]].sum()) - 1e-9:
                return True
            return beyond(labels, weights, np.flatnonzero(fired[i]), np.flatnonzero(fired[best]), miss, significance)

        return [i for i in among if i == best or not worse(i)]

    group = equals(train, equals(held, list(range(len(sizes))), SIGNIFICANCE), SIGNIFICANCE / max(searched, 1))
    labels, weights, fired = train
    missed = [float(weights[(labels == 1) & ~fired[i]].sum()) for i in range(len(sizes))]
    held_errors = [errors(held[0], held[1], held[2][i], miss) for i in range(len(sizes))]
    return min(group, key=lambda i: (round(missed[i], 9), sizes[i], round(errors(labels, weights, fired[i], miss), 9), round(held_errors[i], 9), -i))


@dataclass(frozen=True)
class Settings:
    seed: int = 0
    rounds: int = 3  # refine-and-retrain rounds after the first fit
    sample: int = 250  # worlds per task that the search grounds candidates on
    max_slots: int = 12  # clause slots per target to start with (doubled, up to 4×, while all are used)
    # A missed positive costs this many wrongly derived negatives, in training and in the crisp
    # program: the noise hilp expects (`hilp record --noise`) turns successes into failures, never
    # the reverse, so a logged success is certain and a logged failure may be noise.
    miss_cost: float = 3.0
    # Share of the log kept out of training (by episode when there are five or more), seeded; the
    # programs read from the weights are chosen by their errors on it. `hilp induce` uses 0.2.
    holdout: float = 0.0
    # Precondition clauses only: a body item is also dropped when the clause without it derives,
    # beyond what it derived, only negatives that weigh at most this share of the positives it
    # derives, and no more of them than noise makes likely (a binomial tail of at least
    # SIGNIFICANCE at the clause's own failure rate, at least ``failure_floor``). A logged failure
    # may be noise, not the world's (the noise above): without this, a few such failures buy a
    # clause an extra literal that excludes them. A clause that derives no failure has no noise to
    # forgive: with ``failure_floor`` 0 (`hilp induce`) an item that excludes even one failure
    # stays. 0: only items that change nothing are dropped.
    tolerance: float = 0.05
    failure_floor: float = 0.0  # the ilp agent's rule model: OPTION_FAILURES
    # Processes that ground coverage chunks at once (hilp.logic.workers); `hilp induce` uses every core.
    workers: int = 1
    search: SearchSettings = SearchSettings()
    train: TrainSettings = TrainSettings()
    # What reads the crisp program from the candidates, in every round: "trained" (the slot weights
    # after training: the learner); the ablations "bottom" (every slot on ⊥), "random" (seeded
    # random slot weights) and "greedy" (a greedy weighted cover, no weights), which then also
    # drive the rounds' search (benchmarks/induce_ablation.py).
    choose: str = "trained"


@dataclass
class TaskResult:
    target: str
    part: str
    worlds: int
    examples: int
    candidates: int
    epochs: int
    rounds: int
    clauses: list = field(default_factory=list)  # of Chosen
    positives: float = 0.0
    note: str = ""
    pruned: int = 0  # clauses of the trained program dropped because their removal costs no error
    reduced: int = 0  # body items dropped because they change nothing the clause derives
    rewritten: int = 0  # clauses swapped for a simpler one that derives the same examples (TaskLearner.simplest)
    search: str = ""  # what ended a widened search (TaskLearner.widen), when one ran


class TaskLearner:
    """The learner of one target, holding its candidates and their coverage between calls."""

    def __init__(self, task: Task, signature: Signature, settings: Settings, held: Optional[Task] = None):
        self.task = task
        self.settings = settings
        self.examples = Examples(task)
        self.held = Examples(held) if held is not None and len(held) else None  # held-out worlds
        self._held_cover: dict[str, np.ndarray] = {}
        self.pruned = self.reduced = self.rewritten = 0
        self.stopped = ""
        self.tried: list[tuple] = []  # (program, clauses pruned, body items reduced) of every program read so far
        self.refiner = Refiner(signature, task.target.part)
        self.roots = self.refiner.roots_for(task.target.pred, task.target.delete)
        self.pool: dict[str, Clause] = {}
        self.coverage: dict[str, np.ndarray] = {}
        self.covered_worlds = 0  # coverage is known on worlds [0, covered_worlds)
        self.program: list[Chosen] = []
        self.epochs = 0
        self.rounds = 0
        self.rng = np.random.default_rng(settings.seed)
        self._refined: dict[str, list] = {}
        self._swapped: set[str] = set()  # clauses whose swaps were weighed (TaskLearner.swap)
        self.searched = 0  # worlds the last search from the roots saw

    def refine(self, c: Clause) -> list:
        """One refinement step, memoised: rounds refine the same clauses again."""
        key = str(c)
        out = self._refined.get(key)
        if out is None:
            out = self._refined[key] = self.refiner.refine(c)
        return out

    # -- candidates ------------------------------------------------------------------------------
    def sample(self, must: Sequence[int] = ()) -> list[int]:
        """Worlds for a search: those with positives first (they are scarce), then others, at
        least half of the sample each where there are enough; plus the ``must`` worlds."""
        n, size = len(self.task), self.settings.sample
        if n <= size:
            return list(range(n))
        has = np.asarray([bool(p) for p in self.task.positives])
        pos, neg = np.flatnonzero(has), np.flatnonzero(~has)
        n_pos = min(len(pos), size - min(len(neg), size // 2))
        n_neg = min(len(neg), size - n_pos)
        pick = set(self.rng.choice(pos, size=n_pos, replace=False).tolist()) if n_pos else set()
        pick |= set(self.rng.choice(neg, size=n_neg, replace=False).tolist()) if n_neg else set()
        pick.update(list(must)[:size])
        return sorted(pick)

    def grow(self, roots: Sequence[Clause], focus: Optional[np.ndarray] = None, all_children: int = 0, beam: Optional[int] = None, stats: Optional[dict] = None, also: Optional[np.ndarray] = None) -> int:
        """Search from ``roots`` (focused on ``focus`` positives); returns how many clauses are new."""
        found, _ = self._search(roots, focus, all_children, beam, stats, also)
        return self.add([c.clause for c in found])

    def _search(self, roots: Sequence[Clause], focus: Optional[np.ndarray] = None, all_children: int = 0, beam: Optional[int] = None, stats: Optional[dict] = None, also: Optional[np.ndarray] = None) -> tuple[list, list[int]]:
        """(the candidates a search from ``roots`` finds, each with its examples on the worlds
        searched; those worlds), nothing added to the pool. The sample of worlds holds those of
        the ``focus`` positives and of the examples ``also`` (ids: the failures a search past wrong
        clauses is to exclude) where they are so few that a sample would hold almost none: a wrong
        clause on a noise-free log may derive a failure or two."""
        self.examples.sync()
        world = np.asarray(self.examples.world, dtype=np.int64)
        must = world[focus].tolist() if focus is not None and len(focus) else []
        if also is not None and len(also):
            extra = np.unique(world[also])
            # Only where a sample would hold fewer than FEW of them: a noisy log's failures are
            # many, and a sample of worlds drawn for them would overstate how often clauses fail.
            if len(extra) * self.settings.sample < FEW * len(self.task):
                must += extra.tolist()
        settings = self.settings.search if beam is None else replace(self.settings.search, beam=beam)
        where = self.sample(must)
        return search(self.refiner, roots, self.examples, where, settings, focus, refine=self.refine, all_children=all_children, stats=stats, workers=self.settings.workers), where

    def add(self, clauses: Sequence[Clause]) -> int:
        """Add ``clauses`` to the candidates; returns how many are new."""
        new = [c for c in clauses if str(c) not in self.pool]
        for c in new:
            self.pool[str(c)] = c
        return len(new)

    def update_coverage(self) -> None:
        """Coverage of every candidate on every world (new candidates everywhere, all on new worlds)."""
        n = len(self.task)
        self.examples.sync()
        fresh = [c for k, c in self.pool.items() if k not in self.coverage]
        if fresh:
            for c, ids in zip(fresh, cover(self.examples, fresh, range(self.covered_worlds), self.settings.workers)):
                self.coverage[str(c)] = ids
        if n > self.covered_worlds:
            clauses = list(self.pool.values())
            for c, ids in zip(clauses, cover(self.examples, clauses, range(self.covered_worlds, n), self.settings.workers)):
                self.coverage[str(c)] = np.union1d(self.coverage.get(str(c), np.zeros(0, dtype=np.int64)), ids)
            self.covered_worlds = n

    # -- weights and program ---------------------------------------------------------------------
    def matrix(self) -> tuple[np.ndarray, list[Clause]]:
        clauses = [self.pool[k] for k in sorted(self.pool)]
        m = np.zeros((len(self.examples), len(clauses)), dtype=bool)
        for j, c in enumerate(clauses):
            m[self.coverage[str(c)], j] = True
        return m, clauses

    def fit(self, choose: Optional[str] = None) -> list[Chosen]:
        """Train the slot weights on every candidate and read the program from them.

        Each restart of the training says one crisp program (:func:`hilp.learner.model.program`);
        after clauses whose removal costs no error are pruned, the one :meth:`pick` picks (as among
        the rounds' programs: differences within noise settled by the missed positives, then the
        clauses; the priced restarts of ``TrainSettings.price`` say the simpler programs) is the
        program, its clauses reduced (:meth:`reduce`). With nothing held out, the one with the
        fewest training errors (then the fewest clauses).
        """
        self.update_coverage()
        full, clauses = self.matrix()
        labels, weights = self.examples.labels(), self.examples.weights()
        keep = distinct_columns(full, clauses)
        m, clauses = full[:, keep], [clauses[j] for j in keep]
        if not clauses:
            self.program = []
            return self.program
        rows, y, w = compress(m, labels, weights)
        cost = w * np.where(y == 1, self.settings.miss_cost, 1.0)
        options = [extract(rows, y, w, clauses, columns, slot_weights, self.settings.miss_cost) for columns, slot_weights in self.read(rows, y, cost, clauses, choose or self.settings.choose)]
        if self.held is not None and len(options) > 1:  # the choice among the rounds' programs (:meth:`pick`), the best-ranked restart last
            order = options[::-1]
            chosen, pruned = order[self.pick([o[0] for o in order])]
        else:
            chosen, pruned = min(options, key=lambda o: self.choice_key(o[0], crisp_errors(rows, y, cost, [ch.column for ch in o[0]])))
        reduced = [self.reduce(ch) for ch in chosen]
        self.program, dropped = self.prune_reduced([r for r, _ in reduced])
        self.pruned, self.reduced = pruned + dropped, sum(n for _, n in reduced)
        self.tried.append((list(self.program), self.pruned, self.reduced))
        return self.program

    def read(self, rows: np.ndarray, y: np.ndarray, cost: np.ndarray, clauses: list[Clause], choose: str) -> list[tuple]:
        """(columns, slot weights or None) of each program to consider, by ``choose``."""
        n = len(clauses)
        slots = min(self.settings.max_slots, n)
        if choose == "trained":
            matrix = rows.astype(np.float32)
            while True:
                # the priced restarts say programs for the held-out part to choose between: with
                # nothing held out (the agent's rule model) every restart trains at `sparsity`
                train = self.settings.train if self.held is not None else replace(self.settings.train, price=0.0)
                fits = fit(matrix, y, cost, slots, self.settings.seed, train)
                self.epochs += fits[0].epochs  # the restarts train side by side
                if len(program(fits[0].weights)) < slots or slots >= min(n, 4 * self.settings.max_slots):
                    return [(program(f.weights), f.weights) for f in fits]
                slots = min(2 * slots, n, 4 * self.settings.max_slots)  # every slot holds a clause: allow more
        if choose == "bottom":
            weights = np.zeros((slots, n + 1))
            weights[:, -1] = 1.0
            return [(program(weights), weights)]
        if choose == "random":
            logits = self.rng.normal(size=(slots, n + 1))
            weights = np.exp(logits) / np.exp(logits).sum(axis=1, keepdims=True)
            return [(program(weights), weights)]
        if choose == "greedy":
            order = sorted(range(n), key=lambda k: simplicity(clauses[k]))
            return [(greedy(rows, y, cost, [], order), None)]
        raise ValueError(f"Settings.choose must be trained, bottom, random or greedy, got {choose!r}")

    def choice_key(self, chosen: list[Chosen], train_cost: float) -> tuple:
        """Order of preference between the restarts' programs with nothing held out: training
        errors, clauses, the simpler clauses."""
        return (round(train_cost, 9), len(chosen), sorted(simplicity(ch.clause) for ch in chosen))

    def pick(self, programs: Sequence[list[Chosen]]) -> int:
        """The index of the program to keep among ``programs`` (the rounds' programs, in order):
        :func:`pick` on their held-out and training examples. A held-out part of a few dozen
        transitions tells programs apart by a noisy failure or two, the training worlds (four
        times as many) by a few more: differences within noise on both are settled by the
        positives missed, then the clauses. With nothing held out, the latest (a later round was
        trained on more candidates).
        """
        if self.held is None:
            return len(programs) - 1  # nothing held out (the agent's rule model): the latest
        self._ground_held([ch.clause for p in programs for ch in p])  # first: grounding may meet new negatives
        held = [self._held_fired([ch.clause for ch in p]) for p in programs]
        train = [self._fired(p) for p in programs]
        h, t = self.held, self.examples
        return pick((h.labels(), h.weights(), held), (t.labels(), t.weights(), train), self.settings.miss_cost, [len(p) for p in programs], len(self.pool))

    def held_cost(self, clauses: Sequence[Clause]) -> float:
        """Weighted errors of ``clauses`` on the held-out worlds (a miss costs ``miss_cost``)."""
        fired = self._held_fired(clauses)
        return errors(self.held.labels(), self.held.weights(), fired, self.settings.miss_cost)

    def _ground_held(self, clauses: Sequence[Clause]) -> None:
        """The held-out coverage of those of ``clauses`` not yet grounded there."""
        held = self.held
        assert held is not None
        fresh = [c for c in clauses if str(c) not in self._held_cover]
        for c, ids in zip(fresh, cover(held, fresh, range(len(held.task)), self.settings.workers)):
            self._held_cover[str(c)] = ids

    def _held_fired(self, clauses: Sequence[Clause]) -> np.ndarray:
        """The held-out examples ``clauses`` derive (a boolean mask over those met so far),
        grounding those not yet."""
        self._ground_held(clauses)
        fired = np.zeros(len(self.held), dtype=bool)
        for c in clauses:
            fired[self._held_cover[str(c)]] = True
        return fired

    def reduce(self, ch: Chosen) -> tuple[Chosen, int]:
        """The clause with every body item dropped that changes nothing it derives on the data.

        Search may reach a right clause only through a longer one (``p(X,Y,C), p(Y,X,C)``
        where the data always holds both); dropping what is redundant gives the clause a person
        would write. The root literals (``cur_act``, the subgoal, the deleted atom) stay.
        """
        clause, ids = ch.clause, self.coverage[str(ch.clause)]
        changed, dropped = True, 0
        while changed:
            changed = False
            shorter = [self.refiner.canonical(Clause(clause.head, clause.body[:i] + clause.body[i + 1 :])) for i in range(len(clause.body))]
            shorter = [c for c in shorter if c.is_safe() and self._keeps_root(c)]
            got = self.coverage_of(shorter)
            labels, weights = self.examples.labels(), self.examples.weights()  # with the negatives met just now
            same = [(c, g) for c, g in zip(shorter, got) if self._as_good(g, ids, labels, weights)]
            if same:
                clause, ids = min(same, key=lambda e: (len(e[1]), simplicity(e[0])))
                self.pool.setdefault(str(clause), clause)
                self.coverage[str(clause)] = ids
                changed = True
                dropped += 1
        if np.array_equal(ids, self.coverage[str(ch.clause)]):  # the same examples: the same counts
            return replace(ch, clause=clause), dropped
        return replace(ch, clause=clause, positives=float(weights[ids][labels[ids] == 1].sum()), negatives=float(weights[ids][labels[ids] == 0].sum())), dropped

    def _as_good(self, got: np.ndarray, ids: np.ndarray, labels: np.ndarray, weights: np.ndarray) -> bool:
        """Whether a clause deriving ``got`` may stand for one deriving ``ids`` (a superset: it has
        one body item less): the same examples, or, for a precondition under ``tolerance``, more
        negatives only up to that share of the positives it derives (:class:`Settings`)."""
        if np.array_equal(got, ids):
            return True
        tol = self.settings.tolerance
        if not tol or self.task.target.part != PRECONDITION:
            return False
        extra = np.setdiff1d(got, ids, assume_unique=True)
        added = float(weights[extra][labels[extra] == 0].sum())
        if added > tol * float(weights[got][labels[got] == 1].sum()):
            return False
        # ... and only as many failures as noise makes likely: a binomial tail of at least
        # SIGNIFICANCE at the clause's own failure rate (at least ``failure_floor``). An item
        # whose excluded examples fail far more often than those it keeps says something of the
        # world (what the subgoal needs), not of the noise.
        kept_failures = float(weights[ids][labels[ids] == 0].sum())
        rate = max(kept_failures / max(float(weights[ids].sum()), 1.0), self.settings.failure_floor)
        return binomial_tail(round(added), round(float(weights[extra].sum())), rate) >= SIGNIFICANCE

    def prune_reduced(self, program: list[Chosen]) -> tuple[list[Chosen], int]:
        """``program`` less, smallest first, every clause whose removal adds no crisp error now that
        reducing under ``tolerance`` made others more general (:func:`extract.prune` on the reduced
        clauses' coverage); and how many went."""
        if not self.settings.tolerance or len(program) < 2:
            return program, 0
        labels, weights = self.examples.labels(), self.examples.weights()
        matrix = np.zeros((len(labels), len(program)), dtype=bool)
        for j, ch in enumerate(program):
            matrix[self.coverage[str(ch.clause)], j] = True
        cost = weights * np.where(labels == 1, self.settings.miss_cost, 1.0)
        kept = prune(matrix, labels, cost, list(range(len(program))), lambda j: (program[j].positives, simplicity(program[j].clause)))
        return [program[j] for j in kept], len(program) - len(kept)

    def coverage_of(self, clauses: Sequence[Clause]) -> list[np.ndarray]:
        """Coverage on every world: known for candidates, grounded (one call) for the others."""
        fresh = [c for c in clauses if str(c) not in self.coverage]
        got = dict(zip(map(str, fresh), cover(self.examples, fresh, range(len(self.task)), self.settings.workers))) if fresh else {}
        return [self.coverage[str(c)] if str(c) in self.coverage else got[str(c)] for c in clauses]

    def generalisations(self, c: Clause) -> list[Clause]:
        """One step more general: one body item dropped, or one occurrence of a repeated variable
        in a body literal made a new variable (``cur_act(X,X)`` → ``cur_act(Z,X)``).

        Search only specialises; when noise or the sample led it to a too special clause, the one
        the data asks for may sit one step above it.
        """
        counts = Counter(variables_of(c))
        out = [Clause(c.head, c.body[:i] + c.body[i + 1 :]) for i in range(len(c.body))]
        fresh = Var("G_fresh")
        for i, b in enumerate(c.body):
            if isinstance(b, Literal):
                for k, a in enumerate(b.atom.args):
                    if isinstance(a, Var) and counts[a] > 1:
                        atom_ = Atom(b.atom.pred, b.atom.args[:k] + (fresh,) + b.atom.args[k + 1 :])
                        out.append(Clause(c.head, c.body[:i] + (Literal(atom_, b.positive),) + c.body[i + 1 :]))
        seen: dict[str, Clause] = {}
        for g in out:
            if g.is_safe() and self._keeps_root(g) and self.refiner._within_bounds(g):
                g = self.refiner.canonical(g)
                seen.setdefault(str(g), g)
        return [seen[k] for k in sorted(seen)]

    def _same_on_some_worlds(self, groups: dict) -> dict:
        """For each ``k: (clause, the ids it derives, other clauses)``, those of the other clauses
        that derive what the clause derives on a few worlds: up to ``sample`` evenly spaced of the
        worlds where one of the clauses derives something and as many of the others (no random
        draw), all grounded at once; only those are then grounded on every world."""
        world = np.asarray(self.examples.world, dtype=np.int64)
        fires = np.zeros(len(self.task), dtype=bool)
        for _, ids, _ in groups.values():
            fires[world[ids]] = True
        size = self.settings.sample
        where: list[int] = []
        for part in (np.flatnonzero(fires), np.flatnonzero(~fires)):
            if len(part):
                where.extend(part[np.linspace(0, len(part) - 1, num=min(size, len(part)), dtype=np.int64)].tolist())
        clauses = list({str(x): x for c, _, rs in groups.values() for x in [c, *rs]}.values())
        got = dict(zip(map(str, clauses), cover(self.examples, clauses, sorted(set(where)), self.settings.workers)))
        return {k: [r for r in rs if np.array_equal(got[str(r)], got[str(c)])] for k, (c, _, rs) in groups.items()}

    def swap(self, wrong: Sequence[Clause]) -> int:
        """Add the clauses one body item away from a clause that derives negatives — one item
        dropped (:meth:`generalisations`), another added (a refinement) — that are more precise
        than it on a search sample; returns how many are new.

        Search refines only the most precise clauses of each level, and a clause at ``max_body``
        gets no literal added: ``p(X,Y), a, b`` reached where ``p(X,Y), c(Y), b`` is right leaves
        the right one out of reach from it by refinement, one swap away.

        A clause's swaps are weighed once per :meth:`learn` on new worlds: a later round's program
        keeps most of its clauses, and what was not more precise on one search sample is not
        searched for again until the data grows.
        """
        wrong = [c for c in wrong if str(c) not in self._swapped]
        self._swapped.update(str(c) for c in wrong)
        if not wrong:
            return 0
        self.examples.sync()
        where = self.sample()
        seen = set(self.pool)
        pairs = []  # (clause, the wrong clause it swaps an item of)
        for c in wrong:
            for g in self.generalisations(c):
                for r in self.refine(g):
                    key = str(r)
                    if key not in seen and r.is_safe() and self._keeps_root(r):
                        seen.add(key)
                        pairs.append((r, c))
        if not pairs:
            return 0
        ids = cover(self.examples, list(wrong) + [r for r, _ in pairs], where, self.settings.workers)
        labels, weights = self.examples.labels(), self.examples.weights()

        def counts(i: np.ndarray) -> tuple[float, float]:
            return float(weights[i][labels[i] == 1].sum()), float(weights[i][labels[i] == 0].sum())

        base = {str(c): precision(*counts(i)) for c, i in zip(wrong, ids)}
        better = []
        for (r, c), i in zip(pairs, ids[len(wrong):]):
            p, n = counts(i)
            if p > 0 and precision(p, n) > base[str(c)]:
                better.append(r)
        return self.add(better)

    def _keeps_root(self, c: Clause) -> bool:
        preds = {a.pred for a in c.body_atoms()}
        root = "cur_act" if self.task.target.part == PRECONDITION else self.refiner.signature.subgoal.name
        if root not in preds:
            return False
        return not self.task.target.delete or head_target(c) in set(c.body_atoms())

    def failures_of(self, clauses: Sequence[Clause]) -> np.ndarray:
        """Ids of the negatives that ``clauses`` derive."""
        labels = self.examples.labels()
        ids = [self.coverage[str(c)] for c in clauses]
        every = np.unique(np.concatenate(ids)) if ids else np.zeros(0, dtype=np.int64)
        return every[labels[every] == 0]

    def unexplained(self) -> tuple[np.ndarray, list[Clause]]:
        """(ids of positives the program misses, the program's clauses that derive negatives)."""
        labels = self.examples.labels()
        wrong = [ch.clause for ch in self.program if (labels[self.coverage[str(ch.clause)]] == 0).any()]
        return np.flatnonzero((labels == 1) & ~self._fired(self.program)), wrong

    def learn(self, progress: Optional[Callable[[str], None]] = None) -> list[Chosen]:
        """First search and fit, then bounded rounds of refinement on what stays unexplained.

        Of the programs the rounds read, the one :meth:`pick` picks is kept.
        """
        first = len(self.tried)
        if len(self.task) > self.searched:  # new worlds since the last search from the roots
            self._swapped.clear()  # on more data a clause's swaps are worth weighing again
            self.grow(self.roots)
            self.searched = len(self.task)
        program = self.fit()
        for r in range(self.settings.rounds):
            missed, wrong = self.unexplained()
            if not len(missed) and not wrong and (self.held is None or not self.held_cost([ch.clause for ch in self.program])):
                break  # no error on the training or held-out worlds: nothing for a round to mend
            new = 0
            if len(missed):
                new += self.grow(self.roots, focus=missed)
            if wrong:
                new += self.grow(wrong, all_children=2, also=self.failures_of(wrong)) + self.swap(wrong)
            new += self.add([g for ch in self.program for g in self.generalisations(ch.clause)])
            if not new:
                break
            self.rounds += 1
            if progress:
                progress(f"{self.task.target}: round {r + 1}, {new} new candidates")
            before = [str(ch.clause) for ch in program]
            program = self.fit()
            if [str(ch.clause) for ch in program] == before and not len(missed):
                break
        self.widen(progress)
        self.widen_negatives(progress)
        tried = self.tried[first:]
        program, self.pruned, self.reduced = tried[self.pick([t[0] for t in tried])]
        self.program, self.rewritten = self.simplest(list(program))
        return self.program

    def simplest(self, program: list[Chosen]) -> tuple[list[Chosen], int]:
        """``program`` with each clause swapped, while one is, for a simpler clause (by
        :func:`simplicity`, its text aside) one body item away — that item dropped, another
        added — that derives the same training examples and, where some are held out, adds no
        held-out error; and how many clauses were swapped so.

        The weights choose a column (the examples derived), shown as the simplest clause of the
        column among the candidates; search meets only some of the column's clauses (those its
        beam refines), so a right clause of the same column, one item away (a flag ``f`` for
        ``c(X)`` where the log has ``f`` true only where ``c(X)`` holds), may be missing. The
        data cannot tell such clauses apart; the shorter text is what Occam asks.
        """
        out, swapped = list(program), 0
        todo = set(range(len(out)))
        while todo:  # a swapped clause is looked at again; each swap makes it simpler, so this ends
            derived = {k: self.coverage_of([out[k].clause])[0] for k in todo}
            alternatives = {k: self._simpler_neighbours(out[k].clause) for k in sorted(todo)}
            alternatives = {k: a for k, a in alternatives.items() if a}
            if not alternatives:
                break
            kept = self._same_on_some_worlds({k: (out[k].clause, derived[k], a) for k, a in alternatives.items()})
            found = [r for rs in kept.values() for r in rs]
            every = dict(zip(map(str, found), self.coverage_of(found)))
            todo = set()
            for k, rs in kept.items():
                c, ids = out[k].clause, derived[k]
                same = [r for r in rs if np.array_equal(every[str(r)], ids)]
                if self.held is not None and same:
                    others = [ch.clause for j, ch in enumerate(out) if j != k]
                    limit = self.held_cost(others + [c]) + 1e-9
                    same = [r for r in same if self.held_cost(others + [r]) <= limit]
                if not same:
                    continue
                best = min(same, key=simplicity)
                self.pool.setdefault(str(best), best)
                self.coverage[str(best)] = ids
                out[k] = replace(out[k], clause=best)
                swapped += 1
                todo.add(k)
        return out, swapped

    def _simpler_neighbours(self, c: Clause) -> list[Clause]:
        """The clauses one body item away from ``c`` (one dropped, one added) that are simpler by
        :func:`simplicity`, its text aside, safe and with the root literals."""
        key = simplicity(c)[:-1]
        out: dict[str, Clause] = {}
        for i in range(len(c.body)):
            g = Clause(c.head, c.body[:i] + c.body[i + 1 :])
            if not self._keeps_root(g):
                continue
            for r in self.refine(self.refiner.canonical(g)):
                if simplicity(r)[:-1] < key and r.is_safe() and self._keeps_root(r):
                    out.setdefault(str(r), r)
        return list(out.values())

    def widen(self, progress: Optional[Callable[[str], None]] = None) -> None:
        """While the program misses positives of the training log, search again from the roots
        for them with the beam doubled, until they are explained, a search that no beam cut finds
        nothing new (``max_body``/``max_vars`` exhausted), what it finds helps no more (noise, not
        the search, leaves them unexplained), or the budget ``search_clauses`` (the limits
        mechanism, ``--limit``) is spent; :attr:`stopped` says which.

        On noise-free data every positive has a rule within the bounds that derives it; noise
        (successes logged as failures) does not hide positives, so it rarely calls for this.
        """
        budget = limits.current().search_clauses
        spent, beam, before = 0, self.settings.search.beam, None
        self.stopped = ""
        while True:
            missed, _ = self.unexplained()
            if not len(missed):
                self.stopped = "explained" if spent else ""
                return
            if before is not None and len(missed) >= before:
                self.stopped = f"no progress: what a wider search found explains none of the {len(missed)} positive(s) missed"
                return
            before = len(missed)
            if spent >= budget:
                self.stopped = f"budget: the limit search_clauses={budget} (raise it with --limit search_clauses=N)"
                return
            beam *= 2
            stats: dict = {}
            new = self.grow(self.roots, focus=missed, beam=beam, stats=stats)
            spent += stats["grounded"]
            if new:
                if progress:
                    progress(f"{self.task.target}: beam {beam}, {new} new candidates")
                self.fit()
            elif not stats["cut"]:
                b = self.refiner.settings
                self.stopped = f"bounds: max_body={b.max_body}, max_vars={b.max_vars} exhausted with {len(missed)} positive(s) unexplained"
                return

    def widen_negatives(self, progress: Optional[Callable[[str], None]] = None) -> None:
        """While the program derives negatives, search again from one step above its wrong clauses
        (:meth:`generalisations`: the right clause may share only part of a wrong one's body; the
        rounds have refined the wrong clauses themselves), the beam doubling each time. The weights
        are trained again only when some new candidate improves on a wrong clause beyond noise
        (:meth:`beyond_noise`) on that clause's own examples (a more general candidate is not judged
        by the positives it adds), and the program they say is kept only if it improves so on the
        one before. Stops when no wrong clause is left, nothing new or no such candidate is found
        (noise, not the search, is what is left), the program is not kept, or the budget
        ``search_clauses`` is spent; :attr:`stopped` says which, when the program changed.

        Search refines only the most precise clauses of each level, so it misses a right clause
        whose first literal excludes nothing (``q(Y,T)`` before ``e(T)``) once a wrong clause that
        derives every positive is found; no positive is missed, so :meth:`widen` does not start.
        """
        budget = limits.current().search_clauses
        spent, beam = 0, self.settings.search.beam
        while True:
            _, wrong = self.unexplained()
            if not wrong or self.stopped.startswith("budget"):
                return
            if spent >= budget:
                self.stopped = f"budget: the limit search_clauses={budget} (raise it with --limit search_clauses=N)"
                return
            stats: dict = {}
            found, where = self._search([g for c in wrong for g in self.generalisations(c)], beam=beam, stats=stats, also=self.failures_of(wrong))
            spent += stats["grounded"]
            beam *= 2
            fresh = [c for c in found if str(c.clause) not in self.pool]
            # Judged on the search's worlds first, where each candidate's examples are known
            # exactly: only a promising one is grounded on every world and trained on.
            on = np.flatnonzero(np.isin(np.asarray(self.examples.world, dtype=np.int64), where))
            mine = {str(w): np.intersect1d(self.coverage[str(w)], on) for w in wrong}
            if not any(self.beyond_noise(mine[str(w)], np.intersect1d(mine[str(w)], c.ids)) for w in wrong for c in fresh):
                return
            self.add([c.clause for c in fresh])
            self.update_coverage()
            before = list(self.program)
            self.fit()
            old, now = self._fired(before), self._fired(self.program)
            if not self.beyond_noise(np.flatnonzero(old), np.flatnonzero(now)):
                self.program = before
                self.tried.pop()
                return
            labels = self.examples.labels()
            gone = round(float(self.examples.weights()[(labels == 0) & old & ~now].sum()))
            if progress:
                progress(f"{self.task.target}: beam {beam // 2} near the wrong clauses, {gone} failure(s) fewer derived")
            self.stopped = f"negatives: {gone} fewer failures derived" + ("; none left" if not self.unexplained()[1] else "")

    def beyond_noise(self, old: np.ndarray, new: np.ndarray) -> bool:
        """:func:`beyond` on the training examples."""
        return beyond(self.examples.labels(), self.examples.weights(), old, new, self.settings.miss_cost)

    def _fired(self, program: Sequence[Chosen]) -> np.ndarray:
        fired = np.zeros(len(self.examples), dtype=bool)
        for ch in program:
            fired[self.coverage[str(ch.clause)]] = True
        return fired

    def result(self) -> TaskResult:
        return TaskResult(
            str(self.task.target), self.task.target.part, len(self.task), len(self.examples), len(self.pool), self.epochs, self.rounds,
            list(self.program), self.task.positive_weight(), pruned=self.pruned, reduced=self.reduced, rewritten=self.rewritten, search=self.stopped,
        )

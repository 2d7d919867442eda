"""The whole learner: transitions → tasks → candidates → weights → program → check → rule file.

Per target (:func:`learn_task`): candidates by data-driven refinement on a sample of the worlds,
coverage of every candidate on all worlds (one clingo grounding per chunk), slot weights by torch,
the crisp program extracted; then, for a bounded number of rounds, the examples the program gets
wrong send the search back — from the most general clause for positives it misses, from the
program's own clauses for negatives it derives — and the weights are trained again on the grown
candidate set. Rounds end when the program stops changing, nothing new is found, or the bound is
reached, so noisy data ends in the best program found, not in a loop.

The rule file is then checked symbolically with clingo on the distinct transitions of the log
(:mod:`hilp.logic.check`), and the report is part of the result.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from typing import Callable, Optional, Sequence

import numpy as np

from hilp.logic.check import Report, score
from hilp.logic.refinement import PRECONDITION, Refiner, head_target
from hilp.logic.rulefile import RuleFile
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator
from hilp.logic.terms import Clause
from hilp.logic.transitions import Transition

from .candidates import SearchSettings, search
from .coverage import Examples, cover
from .examples import Task, build_tasks
from .extract import Chosen, commented, distinct_columns, extract, simplicity
from .model import TrainSettings, compress, fit

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Settings:
    seed: int = 0
    rounds: int = 3  # refine-and-retrain rounds after the first fit
    sample: int = 250  # worlds per task that the search grounds candidates on
    max_slots: int = 12
    # A missed positive costs this many wrongly derived negatives, in training and in the crisp
    # program: the noise hilp expects (`hilp record --noise`) turns successes into failures, never
    # the reverse, so a logged success is certain and a logged failure may be noise.
    miss_cost: float = 3.0
    search: SearchSettings = SearchSettings()
    train: TrainSettings = TrainSettings()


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


@dataclass
class Result:
    rules: RuleFile
    tasks: list
    check: Report  # the learned rules scored on the log (hilp.logic.check)
    transitions: int
    seconds: float

    @property
    def candidates(self) -> int:
        return sum(t.candidates for t in self.tasks)

    @property
    def epochs(self) -> int:
        return sum(t.epochs for t in self.tasks)

    @property
    def examples(self) -> int:
        return sum(t.examples for t in self.tasks)


class TaskLearner:
    """The learner of one target, holding its candidates and their coverage between calls."""

    def __init__(self, task: Task, signature: Signature, settings: Settings):
        self.task = task
        self.settings = settings
        self.examples = Examples(task)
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

    def grow(self, roots: Sequence[Clause], focus: Optional[np.ndarray] = None, all_children: int = 0) -> int:
        """Search from ``roots`` (focused on ``focus`` positives); returns how many clauses are new."""
        self.examples.sync()
        must = np.asarray(self.examples.world)[focus].tolist() if focus is not None and len(focus) else ()
        found = search(self.refiner, roots, self.examples, self.sample(must), self.settings.search, focus, refine=self.refine, all_children=all_children)
        new = [c.clause for c in found if str(c.clause) not in self.pool]
        for c in new:
            self.pool[str(c)] = c
        return len(new)

    def update_coverage(self) -> None:
        """Coverage of every candidate on every world (new candidates everywhere, all on new worlds)."""
        n = len(self.task)
        self.examples.sync()
        fresh = [c for k, c in self.pool.items() if k not in self.coverage]
        if fresh:
            for c, ids in zip(fresh, cover(self.examples, fresh, range(self.covered_worlds))):
                self.coverage[str(c)] = ids
        if n > self.covered_worlds:
            clauses = list(self.pool.values())
            for c, ids in zip(clauses, cover(self.examples, clauses, range(self.covered_worlds, n))):
                self.coverage[str(c)] = np.union1d(self.coverage.get(str(c), np.zeros(0, dtype=np.int64)), ids)
            self.covered_worlds = n

    # -- weights and program ---------------------------------------------------------------------
    def matrix(self) -> tuple[np.ndarray, list[Clause]]:
        clauses = [self.pool[k] for k in sorted(self.pool)]
        m = np.zeros((len(self.examples), len(clauses)), dtype=bool)
        for j, c in enumerate(clauses):
            m[self.coverage[str(c)], j] = True
        return m, clauses

    def fit(self) -> list[Chosen]:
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
        slots = min(self.settings.max_slots, cover_estimate(rows, y, cost) + 2)
        result = fit(rows.astype(np.float32), y, cost, slots, self.settings.seed, self.settings.train)
        self.epochs += result.epochs
        self.program = [self.reduce(ch) for ch in extract(rows, y, w, clauses, result.weights, self.settings.miss_cost)]
        return self.program

    def reduce(self, ch: Chosen) -> Chosen:
        """The clause with every body item dropped that changes nothing it derives on the data.

        Search may reach a right clause only through a longer one (``p(X,Y,C), p(Y,X,C)``
        where the data always holds both); dropping what is redundant gives the clause a person
        would write. The root literals (``cur_act``, the subgoal, the deleted atom) stay.
        """
        clause, ids = ch.clause, self.coverage[str(ch.clause)]
        changed = True
        while changed:
            changed = False
            shorter = [self.refiner.canonical(Clause(clause.head, clause.body[:i] + clause.body[i + 1 :])) for i in range(len(clause.body))]
            shorter = [c for c in shorter if c.is_safe() and self._keeps_root(c)]
            same = [(c, got) for c, got in zip(shorter, cover(self.examples, shorter, range(len(self.task)))) if np.array_equal(got, ids)]
            if same:
                clause, got = min(same, key=lambda e: simplicity(e[0]))
                self.pool.setdefault(str(clause), clause)
                self.coverage[str(clause)] = got
                changed = True
        return replace(ch, clause=clause)

    def _keeps_root(self, c: Clause) -> bool:
        preds = {a.pred for a in c.body_atoms()}
        root = "cur_act" if self.task.target.part == PRECONDITION else self.refiner.signature.subgoal.name
        if root not in preds:
            return False
        return not self.task.target.delete or head_target(c) in set(c.body_atoms())

    def unexplained(self) -> tuple[np.ndarray, list[Clause]]:
        """(ids of positives the program misses, the program's clauses that derive negatives)."""
        labels = self.examples.labels()
        fired = np.zeros(len(labels), dtype=bool)
        wrong = []
        for ch in self.program:
            ids = self.coverage[str(ch.clause)]
            fired[ids] = True
            if (labels[ids] == 0).any():
                wrong.append(ch.clause)
        return np.flatnonzero((labels == 1) & ~fired), wrong

    def learn(self, progress: Optional[Callable[[str], None]] = None) -> list[Chosen]:
        """First search and fit, then bounded rounds of refinement on what stays unexplained."""
        if len(self.task) > self.searched:  # new worlds since the last search from the roots
            self.grow(self.roots)
            self.searched = len(self.task)
        program = self.fit()
        for r in range(self.settings.rounds):
            missed, wrong = self.unexplained()
            new = 0
            if len(missed):
                new += self.grow(self.roots, focus=missed)
            if wrong:
                new += self.grow(wrong, all_children=2)
            if not new:
                break
            self.rounds += 1
            if progress:
                progress(f"{self.task.target}: round {r + 1}, {new} new candidates")
            before = [str(ch.clause) for ch in program]
            program = self.fit()
            if [str(ch.clause) for ch in program] == before and not len(missed):
                break
        return program

    def result(self) -> TaskResult:
        return TaskResult(
            str(self.task.target), self.task.target.part, len(self.task), len(self.examples), len(self.pool), self.epochs, self.rounds,
            list(self.program), self.task.positive_weight(),
        )


def cover_estimate(rows: np.ndarray, labels: np.ndarray, weights: np.ndarray) -> int:
    """Clauses a greedy cover needs: pick the column with the best positives − negatives gain."""
    uncovered = labels == 1
    neg = (labels == 0).astype(np.float64) * weights
    count = 0
    while uncovered.any():
        gain = (rows & uncovered[:, None]).T.astype(np.float64) @ weights - rows.T.astype(np.float64) @ neg
        j = int(np.argmax(gain))
        if gain[j] <= 0:
            break
        uncovered &= ~rows[:, j]
        count += 1
    return max(count, 1)


def learn_tasks(tasks: Sequence[Task], signature: Signature, settings: Settings = Settings(), progress=None) -> list[TaskResult]:
    out = []
    for task in tasks:
        if task.positive_weight() == 0:
            out.append(TaskResult(str(task.target), task.target.part, len(task), 0, 0, 0, 0, [], 0.0, "no positive example: no rule"))
            continue
        learner = TaskLearner(task, signature, settings)
        learner.learn(progress)
        out.append(learner.result())
        if progress:
            progress(f"{task.target}: {len(learner.program)} clauses from {len(learner.pool)} candidates")
    return out


def rule_file(results: Sequence[TaskResult]) -> RuleFile:
    pre, eff = [], []
    for r in results:
        clauses = [commented(ch, r.positives) for ch in r.clauses]
        (pre if r.part == PRECONDITION else eff).extend(clauses)
    return RuleFile(tuple(pre), tuple(eff))


def induce(transitions: Sequence[Transition], signature: Signature, settings: Settings = Settings(), progress=None) -> Result:
    """Learn a rule file from ``transitions``; the same input and settings give the same result."""
    start = time.perf_counter()
    tasks = build_tasks(transitions, signature)
    results = learn_tasks(tasks, signature, settings, progress)
    rules = rule_file(results)
    report = score(Simulator(rules, signature), transitions)
    return Result(rules, results, report, len(transitions), time.perf_counter() - start)

"""The whole learner: transitions → tasks → candidates → weights → program → check → rule file.

:func:`induce` splits off a seeded held-out share of the log (:func:`split`), builds one task per
target (:mod:`.examples`), learns each with its :class:`~hilp.learner.target.TaskLearner` (the
program read from the trained slot weights, chosen among restarts and rounds by held-out errors,
then only pruned, reduced and each clause written as the simplest that derives the same
examples), writes the rule file, and checks it symbolically with clingo on the
training and held-out parts (:mod:`hilp.logic.check`); the reports are part of the result.
"""

from __future__ import annotations

import gc
import logging
import multiprocessing
import os
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from typing import Optional, Sequence

import numpy as np

from hilp.logic.check import Report, score
from hilp.logic.refinement import PRECONDITION
from hilp.logic.rulefile import RuleFile
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator
from hilp.logic.transitions import Transition

from .coverage import KEEP
from .examples import Task, build_tasks
from .extract import commented
from .target import Settings, TaskLearner, TaskResult

__all__ = ["Result", "Settings", "TaskLearner", "TaskResult", "induce", "learn_tasks", "rule_file", "split"]

log = logging.getLogger(__name__)

@dataclass
class Result:
    rules: RuleFile
    tasks: list
    check: Report  # the learned rules scored on the training part of the log (hilp.logic.check)
    transitions: int
    seconds: float
    held_out: Optional[Report] = None  # ... and on the held-out part, when one was kept
    held_transitions: int = 0
    variants: dict = field(default_factory=dict)  # ablation name -> Result (Settings.choose)

    @property
    def candidates(self) -> int:
        return sum(t.candidates for t in self.tasks)

    @property
    def epochs(self) -> int:
        return sum(t.epochs for t in self.tasks)

    @property
    def examples(self) -> int:
        return sum(t.examples for t in self.tasks)


def learn_tasks(tasks: Sequence[Task], signature: Signature, settings: Settings = Settings(), progress=None, held: Sequence[Task] = (), variants: Sequence[str] = ()) -> list[TaskResult]:
    """Learn every task (with its held-out task, when given: same targets, same order).

    ``variants``: ablations to read from each target's final candidates besides the trained
    program (:attr:`Settings.choose`); their results are in the returned list's ``variants``.

    With ``settings.workers`` > 1, several tasks and none of more than ``coverage.KEEP`` worlds
    (none whose coverage is grounded by worker processes in chunks), the targets are learned side
    by side (:func:`_learn_side_by_side`): each target's learner is independent of the others, so
    the results are those learned one after the other.
    """
    held = list(held) or [None] * len(tasks)
    todo = [k for k, task in enumerate(tasks) if task.positive_weight() > 0]
    side_by_side = settings.workers > 1 and len(todo) > 1 and _can_fork() and all(len(tasks[k]) <= KEEP for k in todo)
    learned = _learn_side_by_side(tasks, held, todo, signature, settings, progress, variants) if side_by_side else {}
    out = _Results()
    out.variants = {v: [] for v in variants}
    for k, task in enumerate(tasks):
        if k not in todo:
            none = TaskResult(str(task.target), task.target.part, len(task), 0, 0, 0, 0, [], 0.0, "no positive example: no rule")
            out.append(none)
            for v in variants:
                out.variants[v].append(none)
            continue
        result, others = learned[k] if k in learned else _learn_one(task, held[k], signature, settings, progress, variants)
        out.append(result)
        for v in variants:
            out.variants[v].append(others[v])
    return out


def _learn_one(task: Task, held: Optional[Task], signature: Signature, settings: Settings, progress, variants: Sequence[str]) -> tuple[TaskResult, dict]:
    """(the target's result, {variant: its result}) of one task's learner."""
    learner = TaskLearner(task, signature, settings, held=held)
    learner.learn(progress)
    result = learner.result()
    if progress:
        progress(_learned(result))
    others = {}
    for v in variants:
        learner.fit(v)
        others[v] = learner.result()
    return result, others


def _learned(result: TaskResult) -> str:
    """The progress message of a target learned (``hilp induce`` counts the targets by it)."""
    return f"{result.target}: {len(result.clauses)} clauses from {result.candidates} candidates"


# A task's share of the work, to spread the targets over processes: its worlds, a precondition's
# four times (its search refines many more candidates than an effect target's).
PRECONDITION_WORK = 4


def _can_fork() -> bool:
    """Forked processes share this one's modules and data at no start-up cost: Linux only (macOS
    forks unsafely, Windows not at all)."""
    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def _learn_side_by_side(tasks: Sequence[Task], held: list, todo: list[int], signature: Signature, settings: Settings, progress, variants: Sequence[str]) -> dict:
    """{task index: what :func:`_learn_one` gives} for the tasks ``todo``, spread over up to
    ``settings.workers`` processes: the targets by their work (longest first, each to the least
    loaded), this process learning the first share, forked children the others (each with one
    worker, its results sent back pickled). A child that fails fails the call, with its error."""
    n = min(settings.workers, len(todo))
    shares: list[list[int]] = [[] for _ in range(n)]
    load = [0] * n
    work = {k: len(tasks[k]) * (PRECONDITION_WORK if tasks[k].target.part == PRECONDITION else 1) for k in todo}
    for k in sorted(todo, key=lambda k: (-work[k], k)):
        i = min(range(n), key=lambda i: (load[i], i))
        shares[i].append(k)
        load[i] += work[k]
    one = replace(settings, workers=1)
    ctx = multiprocessing.get_context("fork")
    children, done = [], False
    try:
        for share in shares[1:]:
            receive, send = ctx.Pipe(duplex=False)
            child = ctx.Process(target=_child, args=(send, [(k, tasks[k], held[k]) for k in share], signature, one, variants), daemon=True)
            child.start()
            send.close()
            children.append((child, receive))
        learned = {k: _learn_one(tasks[k], held[k], signature, settings, progress, variants) for k in shares[0]}
        for child, receive in children:
            try:
                kind, value = receive.recv()
            except EOFError:
                child.join()
                raise RuntimeError(f"a learner process stopped (exit code {child.exitcode})") from None
            if kind == "error":
                raise RuntimeError(f"a learner process failed: {value}")
            for k, (result, others) in value:
                learned[k] = (result, others)
                if progress:
                    progress(_learned(result))
        done = True
        return learned
    finally:
        for child, receive in children:
            receive.close()
            child.join(timeout=10 if done else 0)  # a child that sent its results is exiting
            if child.is_alive():
                child.kill()
                child.join()


def _child(send, jobs: list, signature: Signature, settings: Settings, variants: Sequence[str]) -> None:
    """A forked learner process: learns its tasks and sends their results, then exits at once
    (no exit handler of the parent's runs here)."""
    try:
        try:
            value = [(k, _learn_one(task, held, signature, settings, None, variants)) for k, task, held in jobs]
            send.send(("ok", value))
        except BaseException as err:  # reported to the parent, which raises it
            send.send(("error", f"{type(err).__name__}: {err}"))
        send.close()
    finally:
        os._exit(0)


class _Results(list):
    variants: dict


def split(transitions: Sequence[Transition], share: float, seed: int) -> tuple[list[Transition], list[Transition]]:
    """(training, held out): a seeded ``share`` of the episodes held out when the log has at least
    five, else of the transitions; nothing held out when ``share`` is 0 or too little would stay."""
    if share <= 0 or len(transitions) < 10:
        return list(transitions), []
    rng = np.random.default_rng(seed)
    episodes = sorted({t.episode for t in transitions if t.episode is not None})
    if len(episodes) >= 5 and all(t.episode is not None for t in transitions):
        k = max(1, int(round(share * len(episodes))))
        out = set(rng.choice(len(episodes), size=k, replace=False).tolist())
        held_eps = {episodes[i] for i in out}
        is_held = [t.episode in held_eps for t in transitions]
    else:
        k = max(1, int(round(share * len(transitions))))
        chosen = set(rng.choice(len(transitions), size=k, replace=False).tolist())
        is_held = [i in chosen for i in range(len(transitions))]
    train = [t for t, h in zip(transitions, is_held) if not h]
    held = [t for t, h in zip(transitions, is_held) if h]
    return train, held


def rule_file(results: Sequence[TaskResult]) -> RuleFile:
    pre, eff = [], []
    for r in results:
        clauses = [commented(ch, r.positives) for ch in r.clauses]
        (pre if r.part == PRECONDITION else eff).extend(clauses)
    return RuleFile(tuple(pre), tuple(eff))


# Objects the learner allocates between two runs of Python's cycle collector (gc's first
# threshold, 700 by default). Learning allocates millions of small containers (example keys,
# atoms, clauses) and frees nearly all by reference counting; at the default every
# collection of the older generations walks the long-lived ones again (about a tenth of a
# 100,000-transition run). benchmarks/distinct_worlds.py.
COLLECT_EVERY = 50_000


@contextmanager
def fewer_collections(every: int = COLLECT_EVERY):
    """Run the cycle collector at most every ``every`` allocations inside; as before after."""
    old = gc.get_threshold()
    gc.set_threshold(max(every, old[0]), *old[1:])
    try:
        yield
    finally:
        gc.set_threshold(*old)


def induce(transitions: Sequence[Transition], signature: Signature, settings: Settings = Settings(), progress=None, variants: Sequence[str] = ()) -> Result:
    """Learn a rule file from ``transitions``; the same input and settings give the same result.

    A seeded ``settings.holdout`` share of the log is kept out of training (:func:`split`); the
    programs the learner reads are chosen by their errors on it, and the rules are scored on both
    parts. ``variants``: ablations read from the same final candidates (``Result.variants``).
    """
    with fewer_collections():
        return _induce(transitions, signature, settings, progress, variants)


def _induce(transitions: Sequence[Transition], signature: Signature, settings: Settings, progress, variants: Sequence[str]) -> Result:
    start = time.perf_counter()
    train, held = split(transitions, settings.holdout, settings.seed)
    tasks = build_tasks(train, signature)
    held_tasks = build_tasks(held, signature) if held else []
    results = learn_tasks(tasks, signature, settings, progress, held_tasks, variants)
    rules = rule_file(results)
    report = score(Simulator(rules, signature), train)
    held_report = score(Simulator(rules, signature), held) if held else None
    result = Result(rules, results, report, len(transitions), time.perf_counter() - start, held_report, len(held))
    for v, rs in results.variants.items():
        r = rule_file(rs)
        result.variants[v] = Result(r, rs, score(Simulator(r, signature), train), len(transitions), 0.0, score(Simulator(r, signature), held) if held else None, len(held))
    return result

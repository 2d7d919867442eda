"""Which labelled examples each candidate clause derives, from one clingo grounding.

An *example* is a (world, head atom) pair of a task with a label: positive, or negative (closed
world: every head atom a candidate derives that is neither a positive nor don't care). Examples get
stable integer ids as they are met; a clause's coverage is the sorted array of the ids it derives.
"""

from __future__ import annotations

import itertools
from typing import Sequence

import numpy as np

from hilp.logic.grounding import WorldGrounder, ground_heads, world_facts
from hilp.logic.workers import pool
from hilp.logic.terms import Clause

from .examples import Task

CHUNK = 2000  # worlds per clingo grounding: bounds clingo's memory on long logs
# A task of at most this many worlds keeps them grounded in one clingo session (WorldGrounder):
# every coverage call then parses and grounds its candidates only, not the worlds' facts again.
# Larger tasks are grounded chunk by chunk from text, in worker processes where there are several.
KEEP = CHUNK
PART = 32  # worlds at least in each part of a subset grounded in parts at once (one per worker)


class Examples:
    """The labelled examples of one task, numbered as they are met."""

    def __init__(self, task: Task):
        self.task = task
        self._ids: dict = {}
        self.world: list[int] = []
        self.label: list[int] = []
        self._registered = 0
        self._facts: dict[int, tuple[int, str]] = {}  # first -> (stop, world_facts of first:stop)
        self._grounder: WorldGrounder | None = None
        self.sync()

    def sync(self) -> None:
        """Number the positives of worlds added to the task since the last call."""
        t = self.task
        for w in range(self._registered, len(t)):
            for a in sorted(t.positives[w], key=str):
                self._new(w, a, 1)
        self._registered = len(t)

    def _new(self, w: int, a, label: int) -> int:
        i = self._ids[(w, a)] = len(self.label)
        self.world.append(w)
        self.label.append(label)
        return i

    def lookup(self, w: int, a) -> int:
        """The id of (world, head atom); a new negative if unseen; -1 when it is don't care."""
        i = self._ids.get((w, a))
        if i is not None:
            return i
        if a in self.task.ignored[w]:
            return -1
        return self._new(w, a, 0)

    def __len__(self) -> int:
        return len(self.label)

    def labels(self) -> np.ndarray:
        return np.asarray(self.label, dtype=np.int8)

    def weights(self) -> np.ndarray:
        return self.task.weight_array()[np.asarray(self.world, dtype=np.int64)] if self.world else np.zeros(0)

    def positive_ids(self) -> np.ndarray:
        return np.flatnonzero(self.labels() == 1)

    def facts(self, chunk: np.ndarray) -> str:
        """The grounding program's facts of these worlds (:func:`~hilp.logic.grounding.world_facts`),
        numbered from 0 in chunk order; kept for a contiguous range that starts a chunk (at a
        multiple of ``CHUNK``), which every coverage update of a learner grounds again (a task's
        worlds never change once added), one range per start: the last, partial chunk of a
        growing task replaces its shorter text."""
        first, stop = int(chunk[0]), int(chunk[-1]) + 1
        if first % CHUNK or stop - first != len(chunk) or not (np.diff(chunk) == 1).all():
            return world_facts([self.task.worlds[w] for w in chunk])
        kept = self._facts.get(first)
        if kept is None or kept[0] != stop:
            kept = self._facts[first] = (stop, world_facts(self.task.worlds[first:stop]))
        return kept[1]

    def grounder(self) -> WorldGrounder | None:
        """The task's worlds grounded once (worlds numbered as in the task), brought up to date
        with worlds added since; None for a task of more than ``KEEP`` worlds."""
        t = self.task
        if len(t) > KEEP:
            self._grounder = None
            return None
        if self._grounder is None:
            self._grounder = WorldGrounder()
        if len(self._grounder) < len(t):
            self._grounder.extend(t.worlds[len(self._grounder) :])
        return self._grounder


def _keys(result: tuple) -> tuple[list, list[np.ndarray]]:
    """(head atoms in text order, per clause its world*len(atoms)+head keys, unsorted) of one
    ground_heads result, the heads numbered in that order: keys sort by world, then by the head's
    text, whatever order clingo met the heads in, so examples are numbered alike however the worlds
    were split between groundings."""
    atoms, groundings = result
    n_atoms = max(len(atoms), 1)
    order = sorted(range(len(atoms)), key=lambda i: str(atoms[i]))
    rank = np.empty(len(atoms), dtype=np.int64)
    rank[order] = np.arange(len(atoms), dtype=np.int64)
    return [atoms[i] for i in order], [cg.world * n_atoms + rank[cg.head] for cg in groundings]


def _chunks(worlds: Sequence[int]) -> list[np.ndarray]:
    worlds = np.asarray(worlds, dtype=np.int64)
    return [worlds[i : i + CHUNK] for i in range(0, len(worlds), CHUNK)]


def cover(examples: Examples, clauses: Sequence[Clause], worlds: Sequence[int], workers: int = 1) -> list[np.ndarray]:
    """Per clause, the sorted ids of the examples it derives in the given worlds of the task.

    A task of at most ``KEEP`` worlds is grounded in its :meth:`Examples.grounder`; with ``workers``
    > 1, a subset that it grounds from text (a search's sample) of at least two parts of ``PART``
    worlds is split in up to ``workers`` such parts, all but the first grounded by worker
    processes (:mod:`hilp.logic.workers`) while this one grounds the first. Larger tasks are grounded in
    chunks of ``CHUNK``; with ``workers`` > 1 and more than one chunk, that many worker processes
    ground chunks at once while this one numbers the examples of those done. Examples new to
    ``examples`` are numbered in the order of their worlds, then of their heads' text, so the ids
    do not depend on ``workers``.
    """
    out: list[list[np.ndarray]] = [[] for _ in clauses]
    if not clauses or len(worlds) == 0:
        return [np.zeros(0, dtype=np.int64) for _ in clauses]
    clauses = list(clauses)
    grounder = examples.grounder()
    if grounder is not None:
        ws = np.unique(np.asarray(worlds, dtype=np.int64))
        everything = np.arange(len(grounder))  # the grounder numbers worlds as the task does
        n_parts = min(workers, len(ws) // PART)
        if n_parts > 1 and grounder.from_text(ws):
            parts = np.array_split(ws, n_parts)
            workers_pool = pool(workers)
            remote = workers_pool.map([(clauses, grounder.text(part)) for part in parts[1:]])  # given now
            try:
                first = grounder.heads(clauses, parts[0].tolist())
            except BaseException:
                workers_pool.close()  # the jobs given are not read back: the next call starts a new pool
                raise
            chunks = [everything] * len(parts)
            results = itertools.chain([first], remote)
        else:
            chunks = [everything]
            results = iter([grounder.heads(clauses, ws.tolist())])
    else:
        chunks = _chunks(worlds)
        jobs = ((clauses, examples.facts(chunk)) for chunk in chunks)
        if workers > 1 and len(chunks) > 1:
            results = pool(workers).map(list(jobs))
        else:
            results = (ground_heads(*job) for job in jobs)
    for chunk, result in zip(chunks, results):
        atoms, keys = _keys(result)
        n_atoms = max(len(atoms), 1)
        every = np.unique(np.concatenate(keys)) if keys else np.zeros(0, dtype=np.int64)
        ids = np.fromiter(
            (examples.lookup(int(chunk[k // n_atoms]), atoms[k % n_atoms]) for k in every.tolist()),
            dtype=np.int64,
            count=len(every),
        )
        for i, k in enumerate(keys):
            found = ids[np.searchsorted(every, k)]
            out[i].append(found[found >= 0])
    return [np.unique(np.concatenate(parts)) for parts in out]

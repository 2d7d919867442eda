"""Worker processes that ground chunks of worlds for the learner (``hilp induce --workers N``).

Each worker is a fresh ``python -m hilp.logic.workers``: it imports clingo and this package only
(no torch, none of the caller's data), reads jobs from its stdin and writes results to its stdout,
each a length-prefixed pickle. A job is a call of :func:`hilp.logic.grounding.ground_heads`; its
result comes back as the function's value. Forking the learner instead would start every worker
with a copy of the learner's memory (its log, tasks and coverage: most of a gigabyte at 100k
transitions), and start it again for every batch of candidates.

:class:`Pool` keeps its workers between calls; :func:`pool` gives one per size, closed at exit.
"""

from __future__ import annotations

import atexit
import os
import pickle
import selectors
import struct
import subprocess
import sys
import tempfile
from typing import Iterator, Sequence

_HEADER = struct.Struct("<Q")


def _send(stream, obj) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)))
    stream.write(data)
    stream.flush()


def _receive(stream):
    head = stream.read(_HEADER.size)
    if len(head) < _HEADER.size:
        raise EOFError
    (size,) = _HEADER.unpack(head)
    data = stream.read(size)
    if len(data) < size:
        raise EOFError
    return pickle.loads(data)


class Pool:
    """``n`` grounding workers; :meth:`map` runs jobs on them, results in job order."""

    def __init__(self, n: int):
        # the worker imports the hilp this process imported: its import path, first
        env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
        self.errors = [tempfile.TemporaryFile() for _ in range(n)]  # a pipe nobody reads could fill
        self.procs = [
            subprocess.Popen([sys.executable, "-m", "hilp.logic.workers"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err, env=env)
            for err in self.errors
        ]

    def __len__(self) -> int:
        return len(self.procs)

    def map(self, jobs: Sequence[tuple]) -> Iterator:
        """``ground_heads(*job)`` of each job, yielded in job order as soon as each is ready; at most
        one job waits in each worker. The first jobs are given to the workers at once (the caller
        may work meanwhile), the rest as workers are free."""
        jobs = list(jobs)
        sel = selectors.DefaultSelector()
        busy: dict[int, int] = {}  # worker index -> job index
        todo = iter(range(len(jobs)))
        try:
            for w, proc in enumerate(self.procs):
                sel.register(proc.stdout, selectors.EVENT_READ, w)
            for w in range(len(self.procs)):
                self._give(w, todo, jobs, busy)
        except BaseException:
            sel.close()
            self.close()
            raise
        return self._collect(jobs, sel, busy, todo)

    def _collect(self, jobs: list, sel, busy: dict, todo) -> Iterator:
        done: dict[int, object] = {}
        try:
            following = 0
            while following < len(jobs):
                while following in done:
                    yield done.pop(following)
                    following += 1
                if following >= len(jobs):
                    break
                for key, _ in sel.select():
                    w = key.data
                    done[busy.pop(w)] = self._take(w)
                    self._give(w, todo, jobs, busy)
        finally:
            sel.close()
            if busy:  # left early (an error, or the caller stopped): the workers' state is unknown
                self.close()

    def _give(self, w: int, todo, jobs: list, busy: dict) -> None:
        k = next(todo, None)
        if k is not None:
            try:
                _send(self.procs[w].stdin, jobs[k])
            except BrokenPipeError:
                raise RuntimeError(self._died(w)) from None
            busy[w] = k

    def _take(self, w: int):
        try:
            kind, value = _receive(self.procs[w].stdout)
        except EOFError:
            raise RuntimeError(self._died(w)) from None
        if kind == "error":
            raise RuntimeError(f"a grounding worker failed: {value}")
        return value

    def _died(self, w: int) -> str:
        proc, errors = self.procs[w], self.errors[w]
        proc.wait(timeout=10)
        errors.seek(0)
        err = errors.read().decode(errors="replace").strip().splitlines()
        return f"a grounding worker stopped (exit code {proc.returncode}): {err[-1] if err else 'no message'}"

    def close(self) -> None:
        for proc in self.procs:
            if proc.poll() is None:
                try:
                    proc.stdin.close()
                except OSError:
                    pass
        for proc in self.procs:
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            proc.stdout.close()
        for errors in self.errors:
            errors.close()
        self.procs, self.errors = [], []


_POOLS: dict[int, Pool] = {}


def pool(n: int) -> Pool:
    """The process's pool of ``n`` workers, started on first use and closed at exit."""
    p = _POOLS.get(n)
    if p is None or any(proc.poll() is not None for proc in p.procs) or not p.procs:
        p = _POOLS[n] = Pool(n)
    return p


@atexit.register
def _close_all() -> None:
    for p in _POOLS.values():
        p.close()
    _POOLS.clear()


def _serve() -> None:
    from .grounding import ground_heads

    inp, out = sys.stdin.buffer, sys.stdout.buffer
    while True:
        try:
            job = _receive(inp)
        except EOFError:
            return
        try:
            result = ("ok", ground_heads(*job))
        except Exception as err:  # reported to the parent, which raises it
            result = ("error", f"{type(err).__name__}: {err}")
        _send(out, result)


if __name__ == "__main__":
    _serve()

"""Grounding worker processes give what grounding in-process gives, and report their failures."""

import numpy as np
import pytest

from hilp.logic.asp import parse_atom
from hilp.logic.grounding import ground_heads, world_facts
from hilp.logic.terms import Atom, Clause, Literal, Var
from hilp.logic.workers import Pool, pool

X = Var("X")
P_OF_Q = Clause(Atom("p", (X,)), (Literal(Atom("q", (X,))),))
P_OF_R = Clause(Atom("p", (X,)), (Literal(Atom("r", (X,))),))


def chunk(k: int) -> str:
    return world_facts([[parse_atom(f"q({k + i})"), parse_atom(f"r({i})")] for i in range(3)])


def test_jobs_come_back_in_order_equal_to_in_process_grounding():
    jobs = [([P_OF_Q, P_OF_R], chunk(k)) for k in range(7)]
    got = list(pool(2).map(jobs))
    assert len(got) == 7
    for job, (atoms, groundings) in zip(jobs, got):
        want_atoms, want = ground_heads(*job)
        assert atoms == want_atoms
        for g, w in zip(groundings, want):
            assert np.array_equal(g.world, w.world) and np.array_equal(g.head, w.head)


def test_a_failed_job_raises_here_and_the_next_pool_works():
    negated = Clause(Atom("p", (X,)), (Literal(Atom("q", (X,))), Literal(Atom("r", (X,)), positive=False)))
    with pytest.raises(RuntimeError, match="a grounding worker failed: HilpError: the learner grounds positive bodies only"):
        list(pool(2).map([([P_OF_Q], chunk(0)), ([negated], chunk(1)), ([P_OF_Q], chunk(2))]))
    assert [len(a) for a, _ in pool(2).map([([P_OF_Q], chunk(0))] * 3)] == [3, 3, 3]


def test_a_worker_that_dies_is_named():
    p = Pool(1)
    try:
        p.procs[0].kill()
        p.procs[0].wait()
        with pytest.raises(RuntimeError, match="a grounding worker stopped"):
            list(p.map([([P_OF_Q], chunk(0))]))
    finally:
        p.close()

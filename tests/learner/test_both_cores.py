"""With workers: a search's sample grounded in parts at once, and targets learned side by side in
forked processes, give what one process gives."""

import importlib

import numpy as np
import pytest

from hilp.learner import coverage
from hilp.learner.coverage import Examples, _keys, cover
from hilp.learner.examples import build_tasks
from hilp.learner.induce import Settings, induce
from hilp.logic.asp import parse_atom
from hilp.logic.errors import InputError
from hilp.logic.grounding import ClauseGrounding
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.rulefile import render
from hilp.logic.terms import Atom, Clause, Literal, Var

induce_module = importlib.import_module("hilp.learner.induce")  # hilp.learner.induce is also the function


@pytest.fixture(scope="module")
def sample(room):
    """A room task, every other world of it (a subset grounded from text, as a search's sample
    is), and the root's refinements: clauses that derive many negatives, numbered as met."""
    task = build_tasks(room.generate(900, seed=8), room.sig)[0]
    refiner = Refiner(room.sig, PRECONDITION)
    clauses = [c for c in refiner.refine(refiner.roots()[0]) if c.is_safe()][:12]
    subset = list(range(len(task)))[::2]
    assert len(task) <= coverage.KEEP and len(subset) >= 4 * coverage.PART
    assert Examples(task).grounder().from_text(subset)
    return task, clauses, subset


def test_a_sample_grounded_in_parts_by_two_workers_is_numbered_as_in_one_grounding(sample):
    task, clauses, subset = sample
    serial, parallel = Examples(task), Examples(task)
    one = cover(serial, clauses, subset)
    two = cover(parallel, clauses, subset, workers=2)
    assert len(serial) > len(serial.positive_ids())  # new negatives were numbered
    assert [a.tolist() for a in one] == [b.tolist() for b in two]
    assert serial.label == parallel.label and serial.world == parallel.world
    three = Examples(task)  # three parts: two of them on workers
    assert [a.tolist() for a in cover(three, clauses, subset, workers=3)] == [a.tolist() for a in one] and three.label == serial.label


def test_examples_are_keyed_by_world_then_head_text_whatever_order_clingo_met_the_heads_in():
    """Each part of a split grounding has its own head vocabulary, in the order clingo met the
    heads; numbering by it would depend on how the worlds were split."""
    a, b = parse_atom("p(a)"), parse_atom("p(b)")
    met_b_first = ([b, a], [ClauseGrounding(np.array([0, 0, 1]), np.array([0, 1, 0]), np.zeros((3, 0), dtype=np.int64))])
    met_a_first = ([a, b], [ClauseGrounding(np.array([0, 0, 1]), np.array([1, 0, 1]), np.zeros((3, 0), dtype=np.int64))])
    for atoms, keys in (_keys(met_b_first), _keys(met_a_first)):
        assert atoms == [a, b]
        assert sorted(keys[0].tolist()) == [0, 1, 3]  # world 0: p(a), p(b); world 1: p(b)


def test_a_split_grounding_that_fails_here_leaves_workers_that_work(sample):
    task, clauses, subset = sample
    unsafe = Clause(Atom("reach_room", (Var("Z"),)), (Literal(Atom("cur_act", (Var("X"), Var("Y")))),))  # Z is in no body literal
    with pytest.raises(InputError):
        cover(Examples(task), [unsafe], subset, workers=2)
    assert [a.tolist() for a in cover(Examples(task), clauses, subset, workers=2)] == [a.tolist() for a in cover(Examples(task), clauses, subset)]


def _summary(result):
    return render(result.rules), [(t.target, t.examples, t.candidates, t.epochs, t.rounds, t.pruned, t.reduced, t.rewritten, t.search) for t in result.tasks]


def test_targets_learned_side_by_side_are_those_learned_one_after_the_other(hold, monkeypatch):
    log = hold.generate(600, seed=2, noise=0.1)
    one = induce(log, hold.sig, Settings(seed=2, holdout=0.2))
    calls = []
    original = induce_module._learn_side_by_side
    monkeypatch.setattr(induce_module, "_learn_side_by_side", lambda *args: calls.append(1) or original(*args))
    two = induce(log, hold.sig, Settings(seed=2, holdout=0.2, workers=2))
    assert calls == [1]
    assert _summary(one) == _summary(two)


def test_a_learner_process_that_fails_fails_the_call(hold, monkeypatch):
    original = induce_module._learn_one

    def effects_fail(task, *args):  # the effect targets are the forked child's share
        if task.target.part != PRECONDITION:
            raise ValueError("no effect today")
        return original(task, *args)

    monkeypatch.setattr(induce_module, "_learn_one", effects_fail)
    with pytest.raises(RuntimeError, match="a learner process failed: ValueError: no effect today"):
        induce(hold.generate(300, seed=0), hold.sig, Settings(seed=0, workers=2))


def test_a_learner_process_that_dies_is_named(hold, monkeypatch):
    import os

    original = induce_module._learn_one

    def effects_die(task, *args):
        if task.target.part != PRECONDITION:
            os._exit(3)
        return original(task, *args)

    monkeypatch.setattr(induce_module, "_learn_one", effects_die)
    with pytest.raises(RuntimeError, match=r"a learner process stopped \(exit code 3\)"):
        induce(hold.generate(300, seed=0), hold.sig, Settings(seed=0, workers=2))

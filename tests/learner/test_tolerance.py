"""``Settings.tolerance`` in ``hilp induce``: a body item whose only use is to exclude a few logged
failures, no more than the clause's own failure rate makes likely, is dropped (noise turns
successes into failures); on a noise-free log a clause that derives no failure keeps an item that
excludes even one; a wrong clause whose failures are beyond noise is searched past."""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from hilp.learner.examples import build_tasks
from hilp.learner.induce import Settings, induce, split
from hilp.learner.target import TaskLearner, errors, pick
from hilp.logic.check import score
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules, rules_from_text
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic as syn  # noqa: E402


def preconditions(rules, sig) -> set:
    ref = Refiner(sig, PRECONDITION)
    return {str(ref.canonical(c)) for c in rules.precondition}


def test_an_item_that_excludes_one_noisy_failure_of_many_is_dropped():
    """Robot navigation at 20 % noise, seed 2: without the tolerance grey's clause keeps
    ``connect(Y,Z)``, which excludes one of its dozen logged failures and no success, and a
    noise-free log of the same world refuses it; with it the rules are the reference's."""
    sig = Signature.from_file(shipped("robot_nav", "signature.lp"))
    log, held = syn.nav_log(1000, seed=2, noise=0.2), syn.nav_log(1000, seed=10_000)
    reference = preconditions(load_rules(shipped("robot_nav", "reference.lp"), sig), sig)
    settings = Settings(seed=2, holdout=0.2)
    strict = induce(log, sig, replace(settings, tolerance=0.0)).rules
    assert preconditions(strict, sig) != reference
    assert score(Simulator(strict, sig), held).precondition_accuracy < 1.0
    tolerant = induce(log, sig, settings).rules
    assert preconditions(tolerant, sig) == reference
    assert score(Simulator(tolerant, sig), held).precondition_accuracy == 1.0


def test_on_a_noise_free_log_an_item_that_excludes_one_failure_stays():
    """The two-held-items log with one failure only of a box whose first item is held and its
    second not: the clause without ``needs_b(Y,J), holds(J)`` would derive that one failure. The
    full clause derives none, so no noise is there to forgive; the agent's floor (the option fails
    at least 1 % of the time) forgives it."""
    sig = Signature.from_file(syn.DATA / "hold" / "signature.lp")

    def held_first_only(t) -> bool:
        box = t.subgoal.args[0]
        need = {a.pred: a.args[1] for a in t.state if a.pred in ("needs_a", "needs_b") and a.args[0] == box}
        held = {a.args[0] for a in t.state if a.pred == "holds"}
        return need["needs_a"] in held and need["needs_b"] not in held

    log = syn.hold_log(1000, seed=0)
    odd = [t for t in log if not t.success and held_first_only(t)]
    assert len(odd) > 1
    log = [t for t in log if t.success or not held_first_only(t) or t is odd[0]]
    reference = preconditions(load_rules(syn.DATA / "hold" / "reference.lp", sig), sig)
    settings = Settings(seed=0, holdout=0.0)
    assert settings.tolerance > 0
    assert preconditions(induce(log, sig, settings).rules, sig) == reference
    assert preconditions(induce(log, sig, replace(settings, failure_floor=0.01)).rules, sig) != reference


def test_a_wrong_clause_that_derives_every_positive_is_searched_past():
    """The two-held-items log at 10 % noise, seed 0, with the learner's program set to
    ``cur_act(X,Y), holds(I), needs_a(Y,I), needs_b(Z,I)`` (a clause a first search can settle on:
    it derives every positive, and far more failures than noise makes). No positive is missed, so
    the positives' widened search does not start; the right clause is two literals below one of
    its generalisations (``needs_b(Y,J)`` excludes nothing before ``holds(J)``), which the search
    past wrong clauses finds."""
    sig = Signature.from_file(syn.DATA / "hold" / "signature.lp")
    train, _ = split(syn.hold_log(1000, seed=0, noise=0.1), 0.2, seed=0)  # as `hilp induce` trains
    task = next(t for t in build_tasks(train, sig) if t.target.part == PRECONDITION)
    learner = TaskLearner(task, sig, Settings(seed=0))
    reference = preconditions(load_rules(syn.DATA / "hold" / "reference.lp", sig), sig)
    wrong = rules_from_text("#program precondition.\nopen_box(Y) :- cur_act(X,Y), holds(I), needs_a(Y,I), needs_b(Z,I).", sig).precondition[0]
    learner.add([learner.refiner.canonical(wrong)])
    learner.fit()
    labels = learner.examples.labels()
    assert [str(ch.clause) for ch in learner.program] == [str(learner.refiner.canonical(wrong))]
    missed, wrongs = learner.unexplained()
    assert not len(missed) and wrongs  # every positive derived, failures too
    derived = learner.coverage[str(wrongs[0])]
    assert (labels[derived] == 0).sum() > 50
    learner.widen()
    assert learner.stopped == ""  # nothing missed: the positives' search does not run
    learner.widen_negatives()
    assert {str(learner.refiner.canonical(ch.clause)) for ch in learner.program} == reference
    assert learner.stopped.startswith("negatives:")


def _masks(n: int, *sets) -> list:
    out = []
    for ids in sets:
        m = np.zeros(n, dtype=bool)
        m[list(ids)] = True
        out.append(m)
    return out


def test_a_held_out_difference_within_noise_does_not_choose_the_program():
    """Of two programs, the one with fewer held-out errors derives 3 of 200 held-out failures
    against the other's 4 and makes more training errors: one failure is noise, so the training
    errors choose. (Robot navigation at 10 % noise, seed 1, met this at 30893cc: a program missing
    two training successes, with two clauses for yellow's one, was chosen by 3 held-out failures
    against 4.)"""
    held_labels = np.array([1] * 100 + [0] * 100)
    held = (held_labels, np.ones(200), _masks(200, range(104), list(range(100)) + [100, 101, 102]))
    train_labels = np.array([1] * 400 + [0] * 400)
    train = (train_labels, np.ones(800), _masks(800, list(range(400)) + list(range(400, 410)), list(range(398)) + list(range(400, 406))))
    assert errors(*held[:2], held[2][1], 3.0) < errors(*held[:2], held[2][0], 3.0)  # fewer held-out errors ...
    assert errors(*train[:2], train[2][1], 3.0) > errors(*train[:2], train[2][0], 3.0)  # ... more training ones
    assert pick(held, train, 3.0, [1, 1]) == 0


def test_a_held_out_difference_beyond_noise_chooses_the_program():
    """The same two programs but the second derives 4 of the held-out failures against the first's
    34 (far more than its failure rate makes noise): it is chosen despite its training errors; a
    program that misses fewer held-out successes is chosen over one that misses more; among equals
    the latest."""
    held_labels = np.array([1] * 100 + [0] * 100)
    train_labels = np.array([1] * 400 + [0] * 400)
    train = (train_labels, np.ones(800), _masks(800, list(range(400)) + list(range(400, 410)), list(range(398)) + list(range(400, 406))))
    held = (held_labels, np.ones(200), _masks(200, range(134), range(104)))
    assert pick(held, train, 3.0, [1, 1]) == 1
    # the first misses a held-out success and derives no failure, the second derives three: the
    # same held-out errors (a miss costs 3), but a logged success is certain and missing it is no noise
    misses = (held_labels, np.ones(200), _masks(200, range(1, 100), range(103)))
    assert errors(*misses[:2], misses[2][0], 3.0) == errors(*misses[:2], misses[2][1], 3.0)
    assert pick(misses, train, 3.0, [1, 1]) == 1  # though the first makes fewer training errors
    same = (train_labels, np.ones(800), [train[2][0], train[2][0].copy()])
    assert pick((held_labels, np.ones(200), _masks(200, range(104), range(104))), same, 3.0, [1, 1]) == 1  # equals: the latest


def test_a_training_difference_within_noise_is_not_worth_more_clauses():
    """Two programs alike on the held-out worlds; on the training worlds one clause derives every
    success and 47 failures, five clauses every success and 46 (the two-held-items log at 30 %
    noise, seed 1, met this: four special cases that exclude one noisy failure). One failure is
    noise: the one clause is chosen. A program with fewer clauses that misses a logged success
    (certain: noise only turns successes into failures) is not."""
    held_labels = np.array([1] * 50 + [0] * 50)
    held = (held_labels, np.ones(100), _masks(100, range(59), range(59), range(59)))
    train_labels = np.array([1] * 200 + [0] * 200)
    train = (train_labels, np.ones(400), _masks(400, range(247), range(246), list(range(1, 200)) + list(range(200, 244))))
    assert pick(held, train, 3.0, [1, 5, 1]) == 0
    assert pick(held, train, 3.0, [6, 5, 1]) == 1  # more clauses still: the five are chosen
    # beyond noise on the training worlds: 10 failures against 40 at a failure rate of a fifth
    many = (train_labels, np.ones(400), _masks(400, range(240), range(210), range(1, 210)))
    assert pick(held, many, 3.0, [1, 5, 1]) == 1


def test_training_differences_are_judged_for_the_candidates_searched():
    """Alike on the held-out worlds; on the training worlds one clause derives all 90 successes
    and 32 failures, five special cases 89 successes and 26 failures: 6 failures of the 7
    examples they leave out, beyond noise at SIGNIFICANCE (the five's failure rate is 0.23) but
    not once the special cases count as chosen among 300 candidates for the failures they
    exclude (a random target program at 20 % noise met this: the reference clause and four
    special cases of it, held out alike)."""
    held_labels = np.array([1] * 20 + [0] * 80)
    held = (held_labels, np.ones(100), _masks(100, range(26), range(26)))
    train_labels = np.array([1] * 90 + [0] * 200)
    one, five = list(range(90)) + list(range(90, 122)), list(range(89)) + list(range(90, 116))
    train = (train_labels, np.ones(290), _masks(290, one, five))
    assert pick(held, train, 3.0, [1, 5]) == 1  # searched 1: the five
    assert pick(held, train, 3.0, [1, 5], searched=300) == 0


def test_a_search_past_wrong_clauses_samples_the_worlds_of_their_few_failures():
    """The search grounds a sample of the worlds; a search past wrong clauses must see the
    failures they derive. On a noise-free log a wrong clause may derive a failure or two, in
    worlds a sample holds none of (a random target program met this: the literal that excludes
    its three failures was never tried), so those worlds join the sample; a noisy log's failures
    are many, and a sample drawn for them would overstate how often clauses fail: the sample
    stays as it is."""
    sig = Signature.from_file(syn.DATA / "hold" / "signature.lp")
    task = next(t for t in build_tasks(syn.hold_log(1000, seed=0), sig) if t.target.part == PRECONDITION)
    learner = TaskLearner(task, sig, Settings(seed=0, sample=40))
    wrong = learner.refiner.canonical(rules_from_text("#program precondition.\nopen_box(Y) :- cur_act(X,Y), holds(I), needs_a(Y,I), needs_b(Z,I).", sig).precondition[0])
    learner.add([wrong])
    learner.update_coverage()
    failures = learner.failures_of([wrong])
    world = np.asarray(learner.examples.world)
    assert len(failures) and (learner.examples.labels()[failures] == 0).all()
    assert len(np.unique(world[failures])) * 40 >= 3 * len(task)  # many: a sample holds a few already

    def sampled(also):
        learner.rng = np.random.default_rng(0)
        return learner._search(learner.generalisations(wrong), beam=2, also=also)[1]

    few = failures[:2]
    assert set(world[few].tolist()) <= set(sampled(few)) and not set(world[few].tolist()) <= set(sampled(None))
    assert sampled(failures) == sampled(None)


def test_among_equals_the_fewest_held_out_errors_then_the_latest():
    """Two programs alike on the training worlds, of as many clauses, the first deriving one
    held-out failure fewer (within noise): the first (robot navigation at 10 % noise, seed 2, met
    this: the reference's yellow clause against `is_yellow(Z), visited_red`, 11 held-out failures
    against 12); alike on both: the latest."""
    held_labels = np.array([1] * 50 + [0] * 150)
    held = (held_labels, np.ones(200), _masks(200, list(range(50)) + list(range(50, 61)), list(range(50)) + list(range(50, 62))))
    train_labels = np.array([1] * 200 + [0] * 600)
    same = list(range(200)) + list(range(200, 229))
    train = (train_labels, np.ones(800), _masks(800, same, same))
    assert pick(held, train, 3.0, [6, 6]) == 0
    alike = (held_labels, np.ones(200), _masks(200, range(61), range(61)))
    assert pick(alike, train, 3.0, [6, 6]) == 1

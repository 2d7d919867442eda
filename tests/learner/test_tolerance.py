"""``Settings.tolerance`` in ``hilp induce``: a body item whose only use is to exclude a few logged
failures, no more than the clause's own failure rate makes likely, is dropped (noise turns
successes into failures); on a noise-free log a clause that derives no failure keeps an item that
excludes even one; a wrong clause whose failures are beyond noise is searched past."""

import sys
from dataclasses import replace
from pathlib import Path

from hilp.learner.examples import build_tasks
from hilp.learner.induce import Settings, induce, split
from hilp.learner.target import TaskLearner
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


def test_a_held_out_difference_within_noise_does_not_choose_the_program(monkeypatch):
    """Robot navigation at 10 % noise, seed 1: of the rounds' programs, the one with the fewest
    held-out errors (3, against 4) misses two training successes and writes two clauses for
    yellow's one; a failure or two of 200 held-out transitions is noise, so the training errors
    decide between them, and the rules are the reference's. Chosen by the held-out errors alone
    they are not."""
    sig = Signature.from_file(shipped("robot_nav", "signature.lp"))
    log = syn.nav_log(1000, seed=1, noise=0.1)
    reference = preconditions(load_rules(shipped("robot_nav", "reference.lp"), sig), sig)
    settings = Settings(seed=1, holdout=0.2)
    assert preconditions(induce(log, sig, settings).rules, sig) == reference

    def fewest_held_out_errors(self, programs):
        costs = [self.held_cost([ch.clause for ch in p]) for p in programs]
        return min(range(len(programs)), key=lambda i: (round(costs[i], 9), -i))

    monkeypatch.setattr(TaskLearner, "pick", fewest_held_out_errors)
    assert preconditions(induce(log, sig, settings).rules, sig) != reference

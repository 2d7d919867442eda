"""``Settings.tolerance`` in ``hilp induce``: a body item whose only use is to exclude a few logged
failures, no more than the clause's own failure rate makes likely, is dropped (noise turns
successes into failures); on a noise-free log a clause that derives no failure keeps an item that
excludes even one; a wrong clause whose failures are beyond noise is searched past."""

import sys
from dataclasses import replace
from pathlib import Path

from hilp.learner.induce import Settings, induce
from hilp.learner.target import TaskLearner
from hilp.logic.check import score
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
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


def test_a_wrong_clause_that_derives_every_positive_is_searched_past(monkeypatch):
    """The two-held-items log at 10 % noise, seed 0: the first search settles on
    ``cur_act(X,Y), holds(I), needs_a(Y,I), needs_b(Z,I)``, which derives all 104 positives and
    101 failures, far more than noise makes; the right clause is two literals below one of its
    generalisations (``needs_b(Y,J)`` excludes nothing before ``holds(J)``), and no positive is
    missed for the positives' widened search to start."""
    sig = Signature.from_file(syn.DATA / "hold" / "signature.lp")
    log = syn.hold_log(1000, seed=0, noise=0.1)
    reference = preconditions(load_rules(syn.DATA / "hold" / "reference.lp", sig), sig)
    settings = Settings(seed=0, holdout=0.2)
    result = induce(log, sig, settings)
    assert preconditions(result.rules, sig) == reference
    assert any(t.search.startswith("negatives:") for t in result.tasks)
    monkeypatch.setattr(TaskLearner, "widen_negatives", lambda self, progress=None: None)
    assert preconditions(induce(log, sig, settings).rules, sig) != reference

"""What the ilp agent's rule model learns from (issue 17, the lock-chain maps): states with the
properties seen on the map, no literal bought to exclude one failure of the option, no failure
kept that a success from the same events explains, and a refit for failures alone that comes
soon after the rules change and ever later while refits change nothing.

``data/chain-known-properties.jsonl.gz`` is the model's training set after 30 real episodes of
``hilp train --env room --agent ilp --seed 0`` on ``benchmarks/lock_chains.py``'s map chain1, each
distinct transition with its count: among 745 successes and 119 failures, one failure of the
option (the blue lock tried with the blue key) that no success from the same state outweighs.

``data/nav-black-after-grey.jsonl.gz`` is the model's training set at the end of the nav sweep's
``hilp train --env robot_nav --world train --agent ilp --pretrain 120000 --seed 1`` (150 real
episodes, commit 3c90682): 306 distinct successes and 38 failures, among them 13 attempts at
yellow after grey but before red, which the world refuses.
"""

import gzip
import json
import math
from dataclasses import replace
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.agents import rule_model
from hilp.agents.domain import make
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.ilp_agent import ILPAgent
from hilp.agents.rule_model import ModelConfig, RuleModel, learn_rules
from hilp.learner.target import binomial_tail
from hilp.logic.errors import Where
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.terms import Clause, atom
from hilp.logic.transitions import Transition, transition_from_json

DATA = Path(__file__).resolve().parent / "data" / "chain-known-properties.jsonl.gz"
NAV_DATA = Path(__file__).resolve().parent / "data" / "nav-black-after-grey.jsonl.gz"
SIG = Signature.from_file(shipped("room", "signature.lp"))


def counted_log(path: Path, sig: Signature) -> list:
    out = []
    with gzip.open(path, "rt") as f:
        for line in f:
            obj = json.loads(line)
            out += [transition_from_json({k: v for k, v in obj.items() if k != "count"}, sig, Where(str(path)))] * obj["count"]
    return out


def chain_log() -> list:
    return counted_log(DATA, SIG)


def preconditions(rules) -> set:
    ref = Refiner(SIG, PRECONDITION)
    return {str(ref.canonical(c)) for c in rules.precondition}


def test_a_precondition_keeps_no_literal_whose_only_use_is_to_exclude_one_failure_of_the_option():
    log = chain_log()
    reference = preconditions(load_rules(shipped("room", "reference.lp"), SIG))
    exact = preconditions(learn_rules(log, SIG, 0, tolerance=0.0))
    assert exact != reference and len(exact) > len(reference)  # one failure buys extra literals and a clause
    assert preconditions(learn_rules(log, SIG, 0, tolerance=ModelConfig().tolerance)) == reference


def test_a_precondition_keeps_a_literal_whose_excluded_failures_are_too_many_to_be_the_options():
    """Black counts only after grey: dropping ``is_black(Y)`` from ``connect(X,Y), is_black(Y),
    visited_grey`` adds 13 failures (yellow after grey, before red) against 151 more successes,
    within the 5 % share; but the clause itself has no failure in 122, so 13 are not the option's.
    Every precondition learned is the reference's for train's four colours."""
    sig = Signature.from_file(shipped("robot_nav", "signature.lp"))
    ref = Refiner(sig, PRECONDITION)
    learned = {str(ref.canonical(c)) for c in learn_rules(counted_log(NAV_DATA, sig), sig, 0, tolerance=ModelConfig().tolerance).precondition}
    reference = {str(ref.canonical(c)) for c in load_rules(shipped("robot_nav", "reference.lp"), sig).precondition}
    assert learned == {c for c in reference if "green" not in c and "blue" not in c}  # no such circle on train


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 30), st.integers(0, 30), st.floats(0.001, 0.999))
def test_binomial_tail_is_the_sum_of_the_probabilities(k, n, p):
    want = sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k, n + 1))
    assert math.isclose(binomial_tail(k, n, p), min(want, 1.0), rel_tol=1e-9, abs_tol=1e-12)


def state(*atoms) -> frozenset:
    return frozenset(atom(*a) for a in atoms)


def test_a_failure_is_left_out_where_a_success_from_the_same_events_knew_no_more():
    model = RuleModel(SIG, ignore=frozenset({"visited"}))
    here = [("reach_room", 1), ("connect", 1, 2), ("has_key_color", "red")]
    go = atom("reach_room", 2)
    success = Transition(state(*here, ("visited", 1)), go, state(("reach_room", 2), ("connect", 1, 2), ("has_key_color", "red")), True)
    knows_more = Transition(state(*here, ("lock", 2, 3, "red")), go, state(*here, ("lock", 2, 3, "red")), False)
    other_key = Transition(state(*here[:2], ("has_key_color", "blue")), go, state(*here[:2], ("has_key_color", "blue")), False)
    knows_less = Transition(state(*here[::2]), go, state(*here[::2]), False)
    model.add([success, knows_more, other_key, knows_less])
    assert set(model.training_set()) == {success, other_key, knows_less}


def test_the_rule_model_learns_from_states_with_every_property_seen_on_the_map(tmp_path):
    path = tmp_path / "two.txt"
    path.write_text("#########\n#S..#...#\n#.......#\n#...#..T#\n#########\n")
    agent = ILPAgent(make("room", str(path)), AgentConfig(trials=1, t_max=12), 0)
    agent.known = state(("connect", 1, 2), ("connect", 2, 1), ("lock", 2, 3, "red"))
    t = Transition(state(("reach_room", 1), ("connect", 1, 2)), atom("reach_room", 2), state(("reach_room", 2), ("connect", 2, 1)), True, episode=4)
    (got,) = agent.with_known([t])
    assert got.state == t.state | agent.known and got.next_state == t.next_state | agent.known
    assert (got.subgoal, got.success, got.episode) == (t.subgoal, t.success, t.episode)


def test_a_refit_for_failures_alone_waits_twice_as_long_each_time_it_changes_nothing(monkeypatch):
    reference = load_rules(shipped("room", "reference.lp"), SIG)
    model = RuleModel(SIG, reference, ModelConfig(min_gap=1, refit_gap=8), ignore=frozenset({"visited"}))
    assert model.add(chain_log()) == 1  # the option's failure at the blue lock: the reference says it succeeds
    assert model.pending_successes == 0
    monkeypatch.setattr(rule_model, "learn_rules", lambda ts, sig, seed, tol: reference)
    fits = []
    for episode in range(1, 40):
        before = model.fits
        model.update(episode)
        if model.fits > before:
            fits.append(episode)
    assert fits == [1, 3, 7, 15, 23, 31, 39]  # gaps 2, 4, 8, then refit_gap = 8
    fewer = replace(reference, precondition=reference.precondition[:1])
    monkeypatch.setattr(rule_model, "learn_rules", lambda ts, sig, seed, tol: fewer)
    assert model.update(47) and model.failure_gap == 1  # rules changed: the next refit may come at once


def test_a_refit_that_renews_only_the_comments_changes_nothing(monkeypatch):
    """The learner's comments (weights, coverage counts) move with every fit; the clauses are what
    count, modulo variable names and body order: the gap doubles, and the text shows the new comments."""
    reference = load_rules(shipped("room", "reference.lp"), SIG)
    model = RuleModel(SIG, reference, ModelConfig(min_gap=1, refit_gap=8), ignore=frozenset({"visited"}))
    model.add(chain_log())
    renamed = [Clause(c.head, tuple(reversed(c.body)), f"weight 0.50; fit {k}") for k, c in enumerate(reference.precondition)]
    commented = replace(reference, precondition=tuple(renamed))
    monkeypatch.setattr(rule_model, "learn_rules", lambda ts, sig, seed, tol: commented)
    assert not model.update(1) and model.failure_gap == 2
    assert "% weight 0.50; fit 0" in model.text
    assert not model.update(3) and model.failure_gap == 4


def test_only_a_success_the_rules_call_unachievable_refits_at_once():
    """A success whose next state holds an event no rule says (a side effect) is unexplained, but
    the rules knew it could succeed: it waits the failure gap like a failure."""
    reference = load_rules(shipped("room", "reference.lp"), SIG)
    model = RuleModel(SIG, reference, ModelConfig(min_gap=1, refit_gap=8), ignore=frozenset({"visited"}))
    here = [("reach_room", 1), ("connect", 1, 2)]
    side = Transition(state(*here), atom("reach_room", 2), state(("reach_room", 2), ("connect", 1, 2), ("visited", 2), ("has_key_color", "red")), True)
    assert model.add([side]) == 1 and model.pending_successes == 0
    locked = [("reach_room", 1), ("lock", 1, 2, "red")]  # no key: the reference says it fails
    blocked = Transition(state(*locked), atom("reach_room", 2), state(("reach_room", 2), ("lock", 1, 2, "red"), ("visited", 2)), True)
    assert model.add([blocked]) == 1 and model.pending_successes == 1

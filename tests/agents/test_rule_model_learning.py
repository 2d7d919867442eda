"""What the ilp agent's rule model learns from (issue 17, the lock-chain maps): states with the
properties seen on the map, no literal bought to exclude one failure of the option, no failure
kept that a success from the same events explains, and a refit for failures alone that comes
soon after the rules change and ever later while refits change nothing.

``data/chain-known-properties.jsonl.gz`` is the model's training set after 30 real episodes of
``hilp train --env room --agent ilp --seed 0`` on ``benchmarks/lock_chains.py``'s map chain1, each
distinct transition with its count: among 745 successes and 119 failures, one failure of the
option (the blue lock tried with the blue key) that no success from the same state outweighs.
"""

import gzip
import json
from dataclasses import replace
from pathlib import Path

from hilp.agents import rule_model
from hilp.agents.domain import make
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.ilp_agent import ILPAgent
from hilp.agents.rule_model import ModelConfig, RuleModel, learn_rules
from hilp.logic.errors import Where
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.terms import atom
from hilp.logic.transitions import Transition, transition_from_json

DATA = Path(__file__).resolve().parent / "data" / "chain-known-properties.jsonl.gz"
SIG = Signature.from_file(shipped("room", "signature.lp"))


def chain_log() -> list:
    out = []
    with gzip.open(DATA, "rt") as f:
        for line in f:
            obj = json.loads(line)
            out += [transition_from_json({k: v for k, v in obj.items() if k != "count"}, SIG, Where(str(DATA)))] * obj["count"]
    return out


def preconditions(rules) -> set:
    ref = Refiner(SIG, PRECONDITION)
    return {str(ref.canonical(c)) for c in rules.precondition}


def test_a_precondition_keeps_no_literal_whose_only_use_is_to_exclude_one_failure_of_the_option():
    log = chain_log()
    reference = preconditions(load_rules(shipped("room", "reference.lp"), SIG))
    exact = preconditions(learn_rules(log, SIG, 0, tolerance=0.0))
    assert exact != reference and len(exact) > len(reference)  # one failure buys extra literals and a clause
    assert preconditions(learn_rules(log, SIG, 0, tolerance=ModelConfig().tolerance)) == reference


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

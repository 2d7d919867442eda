"""The shared grounding answers exactly as a fresh clingo Control per query does.

:meth:`Simulator.simulate` and :meth:`Simulator.simulate_batch` answer from one grounding of the
rule file over ``#external`` inputs, with answers cached by the ground rules that can fire;
:meth:`Simulator.simulate_fresh` grounds each part by name over the query's facts, as the
contract reads a rule file. These tests hold the two equal on every transition of the shipped
example logs and of logs recorded in both domains' worlds, on learned-looking rule files with
negation and deletion, and on random states.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules, rules_from_text
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator, stratified
from hilp.logic.terms import atom
from hilp.logic.transitions import read_log

DOMAINS = {"room": ("train", "test1", "test2"), "robot_nav": ("train", "test1", "test2")}

# Room rules as a learner or a person might write them: negation on inputs and on derived events,
# deletion, comparisons, a rule that reads no cur_act.
ROOM_EDITED = """
#program precondition.
reach_room(Y) :- cur_act(X,Y), connect(X,Y), not visited(Y).
reach_room(Y) :- cur_act(X,Y), connect(X,Y), visited(Y), X < Y.
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C).
reach_room(Y) :- cur_act(X,Y), room_has_key_color(Y,C), not has_key_color(C), visited(X).

#program effect.
visited(X) :- reach_room(X).
has_key_color(C) :- reach_room(X), room_has_key_color(X,C), not visited(X).
del(has_key_color(D)) :- reach_room(X), room_has_key_color(X,C), has_key_color(D), D != C.
del(visited(Y)) :- reach_room(X), connect(X,Y), has_key_color(C), not room_has_key_color(X,C).
"""


def _sig(domain: str) -> Signature:
    return Signature.from_file(shipped(domain, "signature.lp"))


def _logs(domain: str) -> list:
    sig = _sig(domain)
    log = read_log(shipped(domain, "example.jsonl"), sig)
    for seed, world in enumerate(DOMAINS[domain]):
        log += list(record(make(domain, world), episodes=4, seed=seed))
    return log


def _assert_same_as_fresh(sim: Simulator, log: list) -> None:
    fresh_observed = [sim.simulate_fresh(t.state, t.subgoal, t.next_state) for t in log]
    fresh_unobserved = [sim.simulate_fresh(t.state, t.subgoal) for t in log]
    assert [sim.simulate(t.state, t.subgoal, t.next_state) for t in log] == fresh_observed
    assert [sim.simulate(t.state, t.subgoal) for t in log] == fresh_unobserved
    batched = Simulator(sim.rules, sim.signature)
    assert batched.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in log]) == fresh_observed
    assert batched.simulate_batch([Query(t.state, t.subgoal) for t in log]) == fresh_unobserved


@pytest.fixture(scope="module", params=sorted(DOMAINS))
def domain_log(request):
    return request.param, _logs(request.param)


def test_reference_rules_answer_every_recorded_transition_as_a_fresh_control(domain_log):
    domain, log = domain_log
    sig = _sig(domain)
    _assert_same_as_fresh(Simulator(load_rules(shipped(domain, "reference.lp"), sig), sig), log)


def test_edited_room_rules_with_negation_and_deletion_answer_as_a_fresh_control():
    sig = _sig("room")
    sim = Simulator(rules_from_text(ROOM_EDITED, sig), sig)
    _assert_same_as_fresh(sim, _logs("room"))


def test_known_objects_are_answered_without_grounding_again(room_sim):
    sim = Simulator(room_sim.rules, room_sim.signature)
    log = list(record(make("room", "train"), episodes=6, seed=3))
    sim.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in log])
    assert sim.groundings == 1
    for t in log:  # new combinations of known objects and facts: same grounding, same answers
        assert sim.simulate(t.state, t.subgoal) == sim.simulate_fresh(t.state, t.subgoal)
    assert sim.groundings == 1


def test_a_new_object_is_answered_correctly(room_sim):
    sim = Simulator(room_sim.rules, room_sim.signature)
    first = frozenset({atom("reach_room", 1), atom("connect", 1, 2)})
    assert sim.simulate(first, atom("reach_room", 2)).success
    later = frozenset({atom("reach_room", 1), atom("lock", 1, 40, "blue"), atom("has_key_color", "blue")})
    p = sim.simulate(later, atom("reach_room", 40))
    assert p == sim.simulate_fresh(later, atom("reach_room", 40))
    assert p.success and atom("visited", 40) in p.next_state


def test_rules_that_are_not_stratified_are_answered_by_a_fresh_control(room_sig):
    text = """
#program precondition.
reach_room(Y) :- cur_act(X,Y), connect(X,Y).

#program effect.
visited(X) :- reach_room(X), not has_key_color(red).
has_key_color(red) :- reach_room(X), not visited(X).
"""
    rules = rules_from_text(text, room_sig)
    assert not stratified(rules.effect) and stratified(rules.precondition)
    sim = Simulator(rules, room_sig)
    state = frozenset({atom("reach_room", 1), atom("connect", 1, 2)})
    assert sim.simulate(state, atom("reach_room", 2)) == sim.simulate_fresh(state, atom("reach_room", 2))
    assert sim.groundings == 0


ROOMS = st.integers(1, 6)
COLORS = st.sampled_from(["red", "blue"])
ROOM_FACTS = st.one_of(
    st.builds(lambda x, y: atom("connect", x, y), ROOMS, ROOMS),
    st.builds(lambda x, y, c: atom("lock", x, y, c), ROOMS, ROOMS, COLORS),
    st.builds(lambda x, c: atom("room_has_key_color", x, c), ROOMS, COLORS),
    st.builds(lambda x: atom("visited", x), ROOMS),
    st.builds(lambda c: atom("has_key_color", c), COLORS),
)


@pytest.fixture(scope="module")
def room_sims():
    sig = _sig("room")
    reference = load_rules(shipped("room", "reference.lp"), sig)
    # one simulator per rule file for the whole run: its grounding grows and its caches fill
    return [Simulator(reference, sig), Simulator(rules_from_text(ROOM_EDITED, sig), sig)]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    here=ROOMS,
    target=ROOMS,
    facts=st.frozensets(ROOM_FACTS, max_size=12),
    seen=st.one_of(st.none(), st.frozensets(ROOM_FACTS, max_size=8)),
)
def test_random_room_states_are_answered_as_by_a_fresh_control(room_sims, here, target, facts, seen):
    state = facts | {atom("reach_room", here)}
    subgoal = atom("reach_room", target)
    observed = None if seen is None else seen | {subgoal}
    for sim in room_sims:
        want = sim.simulate_fresh(state, subgoal, observed)
        assert sim.simulate(state, subgoal, observed) == want
        assert sim.simulate_batch([Query(state, subgoal, observed), Query(state, subgoal)]) == [want, sim.simulate_fresh(state, subgoal)]


NAV_FACTS = st.one_of(
    st.builds(lambda x, y: atom("connect", x, y), st.sampled_from(["start", 1, 2, 3, 4]), st.integers(1, 4)),
    st.builds(lambda p, x: atom(p, x), st.sampled_from(["is_red", "is_yellow", "is_grey", "is_black"]), st.integers(1, 4)),
    st.sampled_from([atom("visited_red"), atom("visited_grey"), atom("visited_yellow")]),
)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(here=st.sampled_from(["start", 1, 2, 3, 4]), target=st.integers(1, 4), facts=st.frozensets(NAV_FACTS, max_size=10))
def test_random_navigation_states_are_answered_as_by_a_fresh_control(nav_sim, here, target, facts):
    state = facts | {atom("achieve_obj", here)}
    subgoal = atom("achieve_obj", target)
    assert nav_sim.simulate(state, subgoal) == nav_sim.simulate_fresh(state, subgoal)


@pytest.mark.parametrize("domain", sorted(DOMAINS))
def test_plans_are_those_of_a_fresh_control_per_horizon(domain):
    from hilp.logic.plan import plan, plan_fresh

    sig = _sig(domain)
    rules = load_rules(shipped(domain, "reference.lp"), sig)
    goals = {"room": [[atom("reach_room", 16)], [atom("reach_room", 9)], [atom("has_key_color", "red"), atom("reach_room", 1)]],
             "robot_nav": [[atom("visited_yellow")], [atom("visited_black"), atom("visited_red")], [atom("achieve_obj", 2)]]}[domain]
    states = list(dict.fromkeys(t.state for t in _logs(domain)))[::7][:25]
    found = 0
    for s in states:
        for g in goals:
            for horizon in (3, 6):
                want = plan_fresh(rules, sig, s, g, horizon=horizon)
                assert plan(rules, sig, s, g, horizon=horizon) == want
                found += want is not None
    assert found  # some of them have plans


def test_one_fresh_control_per_query_answers_as_one_per_part(room_sim, nav_sim):
    for sim, domain in ((room_sim, "room"), (nav_sim, "robot_nav")):
        for t in read_log(shipped(domain, "example.jsonl"), sim.signature):
            assert sim.simulate_one_control(t.state, t.subgoal, t.next_state) == sim.simulate_fresh(t.state, t.subgoal, t.next_state)

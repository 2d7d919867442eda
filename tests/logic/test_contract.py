"""The rule-file contract on hand-built transitions: preconditions, adds, deletes, partial observation."""

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.logic import contract
from hilp.logic.asp import parse_atom
from hilp.logic.check import score
from hilp.logic.errors import InputError
from hilp.logic.resources import shipped
from hilp.logic.rulefile import rules_from_text
from hilp.logic.simulate import Query, Simulator
from hilp.logic.transitions import Transition, read_log


def atoms(text):
    return frozenset(parse_atom(a) for a in text.split())


def names(atom_set):
    return sorted(map(str, atom_set))


# Room 1 (robot here, holding green) - corridor - room 2 (key red, unseen yet) ; room 1 =red= room 3.
STATE = atoms("reach_room(1) visited(1) connect(1,2) connect(2,1) lock(1,3,red) lock(3,1,red) has_key_color(green)")


def test_precondition_facts_drop_subgoal_atoms_and_add_cur_act(room_sig):
    facts = contract.precondition_facts(STATE, parse_atom("reach_room(2)"), room_sig)
    assert "reach_room(1)" not in names(facts)
    assert "cur_act(1,2)" in names(facts)
    assert facts - {parse_atom("cur_act(1,2)")} == STATE - {parse_atom("reach_room(1)")}


def test_corridor_succeeds_and_lock_needs_matching_key(room_sim):
    assert room_sim.simulate(STATE, parse_atom("reach_room(2)")).success
    assert not room_sim.simulate(STATE, parse_atom("reach_room(3)")).success
    with_red = (STATE - {parse_atom("has_key_color(green)")}) | {parse_atom("has_key_color(red)")}
    assert room_sim.simulate(with_red, parse_atom("reach_room(3)")).success


def test_failure_leaves_state_unchanged(room_sim):
    p = room_sim.simulate(STATE, parse_atom("reach_room(3)"))
    assert p.next_state == STATE and p.added == frozenset() and p.deleted == frozenset()


def test_observed_key_is_picked_up_and_held_key_deleted(room_sim):
    observed = STATE | atoms("room_has_key_color(2,red)")
    p = room_sim.simulate(STATE, parse_atom("reach_room(2)"), observed)
    assert p.success
    assert names(p.added) == ["has_key_color(red)", "visited(2)"]
    assert names(p.deleted) == ["has_key_color(green)"]
    assert names(p.next_state) == ["connect(1,2)", "connect(2,1)", "has_key_color(red)", "lock(1,3,red)", "lock(3,1,red)", "reach_room(2)", "visited(1)", "visited(2)"]


def test_without_observation_the_unseen_key_is_not_predicted(room_sim):
    p = room_sim.simulate(STATE, parse_atom("reach_room(2)"))
    assert p.success
    assert names(p.added) == ["visited(2)"]
    assert "has_key_color(green)" in names(p.next_state)


def test_entering_a_room_with_the_held_key_colour_keeps_it(room_sim):
    state = atoms("reach_room(1) connect(1,2) connect(2,1) has_key_color(red) visited(1)")
    p = room_sim.simulate(state, parse_atom("reach_room(2)"), state | atoms("room_has_key_color(2,red)"))
    assert "has_key_color(red)" in names(p.next_state) and not p.deleted


def test_deriving_an_other_subgoal_is_a_wrong_prediction(room_sig):
    loose = rules_from_text("#program precondition.\nreach_room(Y) :- connect(X,Y).\n#program effect.\n", room_sig)
    sim = Simulator(loose, room_sig)
    t = Transition(STATE, parse_atom("reach_room(2)"), (STATE - atoms("reach_room(1)")) | atoms("reach_room(2) visited(2)"), True)
    p = sim.simulate(t.state, t.subgoal, t.next_state)
    assert p.success and names(p.wrong_subgoals) == ["reach_room(1)"]
    report = score(sim, [t])
    assert report.precondition_correct == 0 and report.mistakes[0].kind == "precondition"


def test_only_events_can_be_deleted(room_sig):
    with pytest.raises(InputError, match="only events can be deleted"):
        rules_from_text("#program effect.\ndel(connect(X,Y)) :- reach_room(X), connect(X,Y).\n", room_sig, "d.lp")


def test_next_state_accuracy_ignores_observed_properties(room_sim):
    after = (STATE - atoms("reach_room(1)")) | atoms("reach_room(2) visited(2) connect(2,5) connect(5,2)")
    t = Transition(STATE, parse_atom("reach_room(2)"), after, True)
    report = score(room_sim, [t])
    assert report.next_state_accuracy == 1.0 and report.precondition_accuracy == 1.0


def test_zero_arity_events_robot_nav(nav_sim):
    s = atoms("achieve_obj(start) is_red(1) is_yellow(2) connect(start,1) connect(start,2) connect(1,2)")
    assert not nav_sim.simulate(s, parse_atom("achieve_obj(2)")).success  # yellow needs red first
    p = nav_sim.simulate(s, parse_atom("achieve_obj(1)"))
    assert p.success and names(p.added) == ["visited_red"]
    assert nav_sim.simulate(p.next_state, parse_atom("achieve_obj(2)")).success


def test_state_without_subgoal_atom_is_an_error(room_sig):
    with pytest.raises(InputError, match="exactly one"):
        contract.precondition_facts(atoms("connect(1,2)"), parse_atom("reach_room(2)"), room_sig)


@pytest.mark.parametrize("domain", ["room", "robot_nav"])
def test_reference_rules_score_one_on_shipped_example_logs(domain, request):
    sig = request.getfixturevalue("room_sig" if domain == "room" else "nav_sig")
    sim = request.getfixturevalue("room_sim" if domain == "room" else "nav_sim")
    log = read_log(shipped(domain, "example.jsonl"), sig)
    report = score(sim, log)
    assert report.transitions == len(log) > 50
    assert 0 < report.successes < report.transitions
    assert report.precondition_accuracy == 1.0 and report.next_state_accuracy == 1.0, [m.describe(sig) for m in report.mistakes]


def test_example_room_log_exercises_the_delete_rule(room_sig, room_sim):
    log = read_log(shipped("room", "example.jsonl"), room_sig)
    deletes = [p for p in room_sim.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in log]) if p.deleted]
    assert deletes


def _random_room_state(rng):
    n = rng.randint(2, 6)
    here = rng.randint(1, n)
    s = {f"reach_room({here})"}
    for a in range(1, n + 1):
        for b in range(1, n + 1):
            r = rng.random()
            if a != b and r < 0.3:
                s.add(f"connect({a},{b})")
            elif a != b and r < 0.45:
                s.add(f"lock({a},{b},{rng.choice(['red', 'green'])})")
        if rng.random() < 0.5:
            s.add(f"visited({a})")
        if rng.random() < 0.3:
            s.add(f"room_has_key_color({a},{rng.choice(['red', 'green', 'blue'])})")
    if rng.random() < 0.6:
        s.add(f"has_key_color({rng.choice(['red', 'green', 'blue'])})")
    return frozenset(parse_atom(x) for x in s), n


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_batched_simulation_equals_one_by_one(room_sim, seed):
    rng = random.Random(seed)
    queries = []
    for _ in range(6):
        state, n = _random_room_state(rng)
        observed = state if rng.random() < 0.5 else None
        queries.append(Query(state, parse_atom(f"reach_room({rng.randint(1, n)})"), observed))
    assert room_sim.simulate_batch(queries) == [room_sim.simulate(q.state, q.subgoal, q.observed) for q in queries]


def test_show_statements_are_accepted_and_change_nothing(tmp_path):
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature

    sig = Signature.from_file(shipped("room", "signature.lp"))
    plain = shipped("room", "reference.lp")
    shown = tmp_path / "shown.lp"
    shown.write_text("#show reach_room/1.\n" + plain.read_text() + "#show visited/1.\n#show has_key_color(C) : has_key_color(C).\n")
    a, b = load_rules(plain, sig), load_rules(shown, sig)
    assert (a.precondition, a.effect) == (b.precondition, b.effect)

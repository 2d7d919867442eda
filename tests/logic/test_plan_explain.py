"""Planning over rule files (shortest plans, by the contract) and explanations of single steps."""

import pytest

from hilp.cli import main
from hilp.logic.asp import parse_atom
from hilp.logic.explain import describe, explain
from hilp.logic.plan import offered_subgoals, plan
from hilp.logic.resources import shipped
from hilp.logic.rulefile import rules_from_text


def atoms(text):
    return frozenset(parse_atom(a) for a in text.split())


KEY_BEHIND = atoms("reach_room(1) connect(1,2) connect(2,1) lock(1,3,red) lock(3,1,red) room_has_key_color(2,red) visited(1)")


def test_plan_fetches_the_key_before_the_lock(room_sim):
    p = plan(room_sim.rules, room_sim.signature, KEY_BEHIND, [parse_atom("reach_room(3)")], horizon=6)
    assert [str(g) for g in p.steps] == ["reach_room(2)", "reach_room(1)", "reach_room(3)"]
    assert parse_atom("reach_room(3)") in p.states[-1] and parse_atom("has_key_color(red)") in p.states[-1]


def test_every_plan_step_is_a_success_by_the_simulator(room_sim):
    p = plan(room_sim.rules, room_sim.signature, KEY_BEHIND, [parse_atom("reach_room(3)")], horizon=6)
    for before, g, after in zip(p.states, p.steps, p.states[1:]):
        pred = room_sim.simulate(before, g)
        assert pred.success and pred.next_state == after


def test_plan_is_shortest_and_empty_when_goal_holds(room_sim):
    assert plan(room_sim.rules, room_sim.signature, KEY_BEHIND, [parse_atom("reach_room(1)")]).steps == ()
    assert len(plan(room_sim.rules, room_sim.signature, KEY_BEHIND, [parse_atom("reach_room(2)")]).steps) == 1


def test_no_plan_within_horizon(room_sim):
    assert plan(room_sim.rules, room_sim.signature, KEY_BEHIND, [parse_atom("reach_room(3)")], horizon=2) is None
    assert plan(room_sim.rules, room_sim.signature, atoms("reach_room(1) lock(1,3,red)"), [parse_atom("reach_room(3)")]) is None


def test_event_goals_and_ordering_constraints(nav_sim):
    s = atoms("achieve_obj(start) is_red(1) is_yellow(2) connect(start,1) connect(start,2) connect(1,2) connect(2,1)")
    p = plan(nav_sim.rules, nav_sim.signature, s, [parse_atom("visited_yellow")])
    assert [str(g) for g in p.steps] == ["achieve_obj(1)", "achieve_obj(2)"]


def test_plan_uses_the_rules_it_is_given(room_sig):
    # Hand-edited rules: locks open without keys. The plan goes straight through.
    edited = rules_from_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), lock(X,Y,C).\n#program effect.\nvisited(X) :- reach_room(X).\n", room_sig)
    p = plan(edited, room_sig, KEY_BEHIND, [parse_atom("reach_room(3)")])
    assert [str(g) for g in p.steps] == ["reach_room(3)"]


def test_offered_subgoals_are_known_objects_of_the_subgoal_type(room_sig):
    offered = offered_subgoals(KEY_BEHIND, room_sig)
    assert [str(a) for a in offered] == ["reach_room(1)", "reach_room(2)", "reach_room(3)"]


def test_explain_names_facts_and_failing_literal(room_sim):
    s = atoms("reach_room(1) connect(1,2) lock(1,3,red) has_key_color(green)")
    ok = explain(room_sim, s, parse_atom("reach_room(2)"), s | atoms("room_has_key_color(2,red)"))
    assert ok.prediction.success
    assert [tuple(map(str, f.used)) for f in ok.fired] == [("cur_act(1,2)", "connect(1,2)")]
    assert sorted(str(f.head) for f in ok.effects) == ["del(has_key_color(green))", "has_key_color(red)", "visited(2)"]
    no = explain(room_sim, s, parse_atom("reach_room(3)"))
    assert not no.prediction.success and not no.fired
    lock_rule = next(b for b in no.blocked if "lock" in str(b.clause))
    assert [str(x) for x in lock_rule.satisfied] == ["cur_act(1,3)", "lock(1,3,red)"]
    assert str(lock_rule.failing) == "has_key_color(red)"
    text = describe(no, parse_atom("reach_room(3)"), room_sim.signature)
    assert "not achievable" in text and "no true atom matches has_key_color(red)" in text


def test_explain_reports_comparisons_that_fail(room_sig):
    from hilp.logic.simulate import Simulator

    rules = rules_from_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y), X != Y.\n#program effect.\n", room_sig)
    s = atoms("reach_room(1) connect(1,1)")
    blocked = explain(Simulator(rules, room_sig), s, parse_atom("reach_room(1)")).blocked[0]
    assert str(blocked.failing) == "1 != 1" and "does not hold" in blocked.reason


def test_plan_and_explain_commands(capsys):
    ref = str(shipped("room", "reference.lp"))
    state = "reach_room(1). connect(1,2). connect(2,1). lock(1,3,red). room_has_key_color(2,red)."
    assert main(["plan", ref, "--state", state, "--goal", "reach_room(3)", "--quiet"]) == 0
    assert capsys.readouterr().out.split() == ["reach_room(2)", "reach_room(1)", "reach_room(3)"]
    assert main(["plan", ref, "--state", "reach_room(1).", "--goal", "reach_room(3)"]) == 1
    assert "no plan within 10 steps" in capsys.readouterr().out
    assert main(["explain", ref, "--state", state, "--subgoal", "reach_room(3)"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("reach_room(3): not achievable") and "has_key_color(red)" in out


@pytest.mark.parametrize("argv, fragment", [
    (["--goal", "portal(3)"], "unknown predicate portal/1"),
    (["--goal", "reach_room(3)", "--horizon", "-1"], "--horizon must be at least 0"),
])
def test_plan_bad_input(capsys, argv, fragment):
    assert main(["plan", str(shipped("room", "reference.lp")), "--state", "reach_room(1)."] + argv) == 2
    assert fragment in capsys.readouterr().err

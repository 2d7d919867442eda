"""Signature files: read by grounding their facts; every mistake named with its line."""

import pytest

from hilp.logic.errors import InputError
from hilp.logic.resources import shipped
from hilp.logic.signature import Signature


def test_room_signature(room_sig):
    assert str(room_sig.subgoal) == "reach_room/1"
    assert [str(p) for p in room_sig.properties] == ["connect/2", "lock/3", "room_has_key_color/2"]
    assert [str(p) for p in room_sig.events] == ["visited/1", "has_key_color/1"]
    assert room_sig.get("lock").types == ("room", "room", "color")
    assert room_sig.cur_act().types == ("room", "room")
    assert (room_sig.max_body, room_sig.max_vars) == (4, 4)


def test_zero_arity_events_and_defaults():
    sig = Signature.from_text("subgoal(achieve_obj, 1). property(is_red, 1). event(visited_red, 0).")
    assert [(p.name, p.arity) for p in sig.events] == [("visited_red", 0)]
    assert (sig.max_body, sig.max_vars) == (4, 4)
    assert sig.get("is_red").arg_type(0) == "any"


def test_robot_nav_signature_has_the_test_colours():
    sig = Signature.from_file(shipped("robot_nav", "signature.lp"))
    assert {"is_green", "is_blue"} <= {p.name for p in sig.properties}
    assert all(p.arity == 0 for p in sig.events)


@pytest.mark.parametrize(
    "text, where, fragment",
    [
        ("subgoal(at, 1).\npredicate(link, 2).", "s.lp:2:1", "unknown signature fact predicate(link,2)"),
        ("subgoal(at, 1).\nevent(seen, 1) :- foo.", "s.lp:2:1", "facts only"),
        ("property(link, 2).", "s.lp", "exactly one subgoal"),
        ("subgoal(at, 1).\nsubgoal(go, 1).", "s.lp", "exactly one subgoal"),
        ("subgoal(at, 2).", "s.lp:1", "must be unary"),
        ("subgoal(at, 1).\nevent(at, 1).", "s.lp:2", "declared twice"),
        ("subgoal(at, 1).\nproperty(cur_act, 2).", "s.lp:2", "reserved"),
        ("subgoal(at, 1).\ntype(at, (a, b)).", "s.lp:2", "arity is 1"),
        ("subgoal(at, 1).\ntype(link, (a, b)).", "s.lp:2", "undeclared predicate link"),
        ("subgoal(at, 1).\nmax_body(0).", "s.lp:2", "positive integer"),
        ("subgoal(at, 1).\nevent(seen 1).", "s.lp:2:12", "syntax error"),
    ],
)
def test_signature_errors_name_their_line(text, where, fragment):
    with pytest.raises(InputError) as err:
        Signature.from_text(text, "s.lp")
    assert str(err.value).startswith(where + ":") or str(err.value).startswith(where + " "), str(err.value)
    assert fragment in str(err.value)

"""Static bounds on rule files and signatures: what would make grounding infinite or a search
explode is refused before clingo runs, naming the bound and how to raise it (issue 15, part 2)."""

import pytest

from hilp.logic import limits
from hilp.logic.errors import InputError, LimitError
from hilp.logic.resources import shipped
from hilp.logic.rulefile import rules_from_text
from hilp.logic.signature import Signature

PRE = "#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n"


@pytest.mark.parametrize(
    "effect, where, fragment",
    [
        ("visited(f(X)) :- visited(X).", "r.lp:4", "function term f(X)"),
        ("visited(f(X,Y,Z)) :- connect(X,Y), connect(Y,Z).", "r.lp:4", "function term f(X,Y,Z)"),
        ("del(visited(g(X))) :- visited(X).", "r.lp:4", "function term g(X)"),
        ("visited(X) :- visited(X), connect(X,h(Y)), connect(Y,X).", "r.lp:4", "function term h(Y)"),
        ("visited(_) :- reach_room(X).", "r.lp:4", "anonymous variable _ in the head"),
        ("has_key_color(X) :- reach_room(X).", "r.lp:4", "X is a color in has_key_color(X) but a room in reach_room(X)"),
    ],
)
def test_unbounded_or_ill_typed_rules_are_refused(room_sig, effect, where, fragment):
    with pytest.raises(InputError) as err:
        rules_from_text(PRE + "#program effect.\n" + effect + "\n", room_sig, "r.lp")
    assert str(err.value).startswith(where + ": ") and fragment in str(err.value)


def test_the_reference_rules_meet_every_bound(room_sig, nav_sig):
    for domain, sig in (("room", room_sig), ("robot_nav", nav_sig)):
        rules_from_text(shipped(domain, "reference.lp").read_text(), sig, domain)


def test_rule_size_is_bounded_and_the_bound_can_be_raised(room_sig):
    body = ", ".join(f"connect(X{i},X{i + 1})" for i in range(8))
    text = PRE + f"#program effect.\nvisited(X0) :- reach_room(X0), {body}.\n"
    with pytest.raises(LimitError, match=r"r.lp:4: the number of variables of this rule is 9, over the limit rule_vars=8 \(raise it with --limit rule_vars=9\)"):
        rules_from_text(text, room_sig, "r.lp")
    with limits.configured(rule_vars=9):
        assert len(rules_from_text(text, room_sig, "r.lp").effect) == 1
        with limits.configured(rule_body=8), pytest.raises(LimitError, match="body literals of this rule is 9, over the limit rule_body=8"):
            rules_from_text(text, room_sig, "r.lp")


SIG = "subgoal(at, 1).\nevent(seen, 1).\n"


@pytest.mark.parametrize(
    "extra, where, fragment",
    [
        ("max_body(8).", "s.lp:3", "max_body is 8, over the limit max_body=6 (raise it with --limit max_body=8)"),
        ("max_vars(100).", "s.lp:3", "max_vars is 100, over the limit max_vars=6"),
        ("max_body(3).\nmax_body(4).", "s.lp:4", "a second max_body fact"),
        ("type(at, (place,)).\ntype(at, (thing,)).", "s.lp:4", "a second type for at"),
        ("max_body(4294967300).", "s.lp:3:10", "outside clingo's range"),
    ],
)
def test_signature_settings_are_single_and_bounded(extra, where, fragment):
    with pytest.raises(InputError) as err:
        Signature.from_text(SIG + extra + "\n", "s.lp")
    assert str(err.value).startswith(where) and fragment in str(err.value)


def test_a_raised_limit_admits_a_larger_search():
    with limits.configured(max_body=8, max_vars=8):
        sig = Signature.from_text(SIG + "max_body(8).\nmax_vars(8).\n", "s.lp")
    assert (sig.max_body, sig.max_vars) == (8, 8)


def test_limit_flags_are_checked():
    assert limits.from_flags(["max_body=9", "horizon=5"]) == limits.Limits(max_body=9, horizon=5)
    for spec in ("nope=3", "max_body", "max_body=x", "depth=-1"):
        with pytest.raises(Exception, match="--limit"):
            limits.from_flags([spec])


def test_the_untrusted_input_page_lists_every_limit_with_its_default():
    import re
    from dataclasses import fields
    from pathlib import Path

    page = (Path(__file__).resolve().parents[2] / "docs" / "untrusted-input.md").read_text(encoding="utf-8")
    table = dict(re.findall(r"^\| `(\w+)` \| (\d+) \|", page, re.M))
    assert table == {f.name: str(f.default) for f in fields(limits.Limits)}


@pytest.mark.parametrize("text", ["f(f(f(f(f(a)))))", 'f(f(f(f(f("a b")))))'])
def test_an_atom_read_under_a_loose_nesting_limit_is_refused_under_a_strict_one(text):
    """read_atom caches the atoms it reads by text (logs repeat them): the cache must not let an
    atom through a stricter ``depth`` limit set later in the same process."""
    from hilp.logic.errors import Where
    from hilp.logic.transitions import read_atom

    assert str(read_atom(text, Where("log.jsonl", 1))) == text
    with limits.configured(depth=3):
        with pytest.raises(InputError) as err:
            read_atom(text, Where("log.jsonl", 7))
    assert "log.jsonl:7" in str(err.value) and "depth=3" in str(err.value)
    assert str(read_atom(text, Where("log.jsonl", 9))) == text

"""Refinement operators: counts on a tiny signature, bounds, typing, no duplicates up to renaming."""

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.logic.refinement import EFFECT, PRECONDITION, Refiner, body_length, canonical
from hilp.logic.signature import Signature
from hilp.logic.terms import Clause, Literal, Var, substitute

TINY = """
subgoal(at, 1). property(link, 2). event(seen, 1).
type(at, (place,)). type(link, (place, place)). type(seen, (place,)).
max_body(2). max_vars(3).
"""


@pytest.fixture(scope="module")
def tiny():
    return Signature.from_text(TINY, "tiny.lp")


def texts(clauses):
    return [str(c) for c in clauses]


def test_root_clauses(tiny, room_sig):
    assert texts(Refiner(tiny, PRECONDITION).roots()) == ["at(Y) :- cur_act(X,Y)."]
    assert texts(Refiner(tiny, EFFECT).roots()) == ["seen(Y) :- at(X).", "del(seen(Y)) :- at(X), seen(Y)."]
    assert "del(has_key_color(C)) :- reach_room(X), has_key_color(C)." in texts(Refiner(room_sig, EFFECT).roots())


def test_one_step_count_on_tiny_signature(tiny):
    r = Refiner(tiny, PRECONDITION, inequalities=False)
    out = r.refine(r.roots()[0])
    # unify X=Y (1) + link over {X,Y,new} linked to the clause (8) + seen(X), seen(Y) (2)
    assert len(out) == 11
    assert "at(X) :- cur_act(X,X)." in texts(out)
    assert "at(Y) :- cur_act(X,Y), link(X,Y)." in texts(out)
    assert "at(Y) :- cur_act(X,Y), link(Y,Z)." in texts(out)
    with_neq = Refiner(tiny, PRECONDITION).refine(r.roots()[0])
    assert len(with_neq) == 12 and "at(Y) :- cur_act(X,Y), X != Y." in texts(with_neq)


def test_bounds_hold_at_every_depth(room_sig):
    r = Refiner(room_sig, PRECONDITION, max_body=3, max_vars=4)
    for c in r.descendants(r.roots()[0], 3):
        assert body_length(c) <= 3
        assert len(c.variables()) <= 4


def test_no_duplicates_up_to_renaming(room_sig):
    r = Refiner(room_sig, EFFECT)
    found = [c for root in r.roots() for c in r.descendants(root, 2)]
    keys = [str(r.canonical(c)) for c in found]
    assert len(keys) == len(set(keys))


def test_arguments_respect_types(room_sig):
    r = Refiner(room_sig, PRECONDITION)
    slot_types = {p.name: p.types for p in room_sig.predicates} | {"cur_act": ("room", "room")}
    for c in r.descendants(r.roots()[0], 2):
        seen = {}
        for a in [c.head, *c.body_atoms()]:
            for t, arg in zip(slot_types[a.pred], a.args):
                assert seen.setdefault(arg, t) == t, str(c)


def test_paper_rules_are_reachable(room_sig):
    pre = Refiner(room_sig, PRECONDITION)
    reach = texts(pre.descendants(pre.roots()[0], 2))
    assert "reach_room(Y) :- cur_act(X,Y), connect(X,Y)." in reach
    assert "reach_room(Y) :- cur_act(X,Y), has_key_color(C), lock(X,Y,C)." in reach or "reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C)." in reach
    eff = Refiner(room_sig, EFFECT)
    dels = texts(eff.descendants(eff.roots_for("has_key_color", delete=True)[0], 2))
    assert any("room_has_key_color(X,D)" in t and "C != D" in t for t in dels)


def test_only_safe_clauses_are_marked_safe(room_sig):
    eff = Refiner(room_sig, EFFECT)
    root = eff.roots_for("visited")[0]
    assert not root.is_safe()
    assert any(c.is_safe() and str(c) == "visited(X) :- reach_room(X)." for c in eff.refine(root))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10**6))
def test_canonical_ignores_variable_names_and_body_order(seed):
    sig = Signature.from_text(TINY.replace("max_body(2)", "max_body(4)").replace("max_vars(3)", "max_vars(4)"))
    r = Refiner(sig, PRECONDITION)
    rng = random.Random(seed)
    c = r.roots()[0]
    for _ in range(rng.randint(1, 4)):
        options = r.refine(c)
        if not options:
            break
        c = rng.choice(options)
    names = [Var(f"Q{i}") for i in range(len(c.variables()))]
    rng.shuffle(names)
    renamed = substitute(c, dict(zip(c.variables(), names)))
    body = list(renamed.body)
    rng.shuffle(body)
    assert r.canonical(Clause(renamed.head, tuple(body))) == r.canonical(c)
    assert canonical(c) == canonical(Clause(renamed.head, tuple(body)))


def test_refine_is_deterministic(room_sig):
    a = Refiner(room_sig, PRECONDITION)
    b = Refiner(room_sig, PRECONDITION)
    assert texts(a.descendants(a.roots()[0], 2)) == texts(b.descendants(b.roots()[0], 2))


def test_unification_never_contradicts_an_inequality(tiny):
    r = Refiner(tiny, PRECONDITION)
    neq = next(c for c in r.refine(r.roots()[0]) if "!=" in str(c))
    assert all("cur_act(X,X)" not in str(c) for c in r.refine(neq))
    assert not any(isinstance(b, Literal) and b.atom.pred == "cur_act" and b.atom.args[0] == b.atom.args[1] for c in r.refine(neq) for b in c.body)

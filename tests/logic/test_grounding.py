"""One clingo grounding of all candidates over all worlds gives each clause's true instances."""

import itertools
import random

from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.logic import contract
from hilp.logic.asp import parse_atom
from hilp.logic.grounding import WorldGrounder, ground_clauses, ground_heads, world_facts
from hilp.logic.refinement import PRECONDITION, Refiner
from hilp.logic.terms import Comparison, Const, Literal, Var, substitute


def naive_instances(clause, world):
    """Every (head, body) instance by brute force over the world's constants."""
    consts = sorted({t for a in world for t in a.args}, key=str)
    vs = clause.variables()
    out = set()
    for values in itertools.product(consts, repeat=len(vs)):
        m = dict(zip(vs, values))
        body = [substitute(b, m) for b in clause.body]
        ok = True
        for b in body:
            if isinstance(b, Literal):
                ok &= b.atom in world
            else:
                assert b.op == "!="
                ok &= b.left != b.right
        if ok:
            out.add((substitute(clause.head, m), tuple(b.atom for b in body if isinstance(b, Literal))))
    return out


def random_world(rng, sig):
    n = rng.randint(2, 4)
    s = {f"reach_room({rng.randint(1, n)})"}
    for a in range(1, n + 1):
        for b in range(1, n + 1):
            if a != b and rng.random() < 0.4:
                s.add(f"connect({a},{b})")
            if a != b and rng.random() < 0.2:
                s.add(f"lock({a},{b},{rng.choice(['red', 'green'])})")
        if rng.random() < 0.4:
            s.add(f"visited({a})")
    if rng.random() < 0.5:
        s.add(f"has_key_color({rng.choice(['red', 'green'])})")
    state = frozenset(parse_atom(x) for x in s)
    return contract.precondition_facts(state, parse_atom(f"reach_room({rng.randint(1, n)})"), sig)


def random_case(rng, sig, n_worlds):
    """12 safe precondition clauses of up to three body items, and ``n_worlds`` random worlds."""
    r = Refiner(sig, PRECONDITION, max_body=3)
    pool = [c for c in r.descendants(r.roots()[0], 2) if c.is_safe()]
    return rng.sample(pool, 12), [random_world(rng, sig) for _ in range(n_worlds)]


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10**6))
def test_grounding_matches_brute_force(room_sig, seed):
    clauses, worlds = random_case(random.Random(seed), room_sig, 4)
    g = ground_clauses(clauses, worlds)
    for c, cg in zip(clauses, g.clauses):
        for w, world in enumerate(worlds):
            got = {(g.atoms[h], tuple(g.atoms[b] for b in body)) for ww, h, body in zip(cg.world, cg.head, cg.body) if ww == w}
            assert got == naive_instances(c, world), str(c)


def test_facts_index_the_worlds(room_sig):
    worlds = [random_world(random.Random(i), room_sig) for i in range(3)]
    g = ground_clauses([], worlds)
    for w, world in enumerate(worlds):
        assert {g.atoms[i] for i in g.facts[w]} == set(world)


def test_chain_lets_derived_heads_feed_other_bodies(room_sig):
    from hilp.logic.terms import Atom, Clause

    a = Clause(Atom("p", (Var("X"),)), (Literal(Atom("q", (Var("X"),))),))
    b = Clause(Atom("r", (Var("X"),)), (Literal(Atom("p", (Var("X"),))), Comparison("!=", Var("X"), Const(2))))
    world = [parse_atom("q(1)"), parse_atom("q(2)")]
    plain = ground_clauses([a, b], [world])
    assert len(plain.clauses[0]) == 2 and len(plain.clauses[1]) == 0
    chained = ground_clauses([a, b], [world], chain=True)
    assert [str(chained.atoms[h]) for h in chained.clauses[1].head] == ["r(1)"]


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10**6))
def test_heads_are_the_distinct_heads_of_the_instances(room_sig, seed):
    """ground_heads, read fast (clingo's own values) and through the public API, gives each
    clause's distinct (world, head) pairs of ground_clauses, sorted."""
    clauses, worlds = random_case(random.Random(seed), room_sig, 5)
    g = ground_clauses(clauses, worlds)
    text = world_facts(worlds)
    fast_atoms, fast = ground_heads(clauses, text)
    slow_atoms, slow = ground_heads(clauses, text, fast=False)
    assert fast_atoms == slow_atoms
    for cg, f, s_ in zip(g.clauses, fast, slow):
        want = sorted({(int(w), g.atoms[h]) for w, h in zip(cg.world, cg.head)}, key=lambda x: (x[0], str(x[1])))
        for got in (f, s_):
            pairs = [(int(w), fast_atoms[h]) for w, h in zip(got.world, got.head)]
            assert sorted(pairs, key=lambda x: (x[0], str(x[1]))) == want
            assert pairs == sorted(set(pairs), key=lambda x: (x[0], fast_atoms.index(x[1])))
            assert got.body.shape == (len(pairs), 0)


def _pairs(result, worlds=None):
    atoms, groundings = result
    return [sorted(((worlds[w] if worlds else int(w)), str(atoms[h])) for w, h in zip(g.world, g.head)) for g in groundings]


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 10**6))
def test_a_world_grounder_gives_what_ground_heads_gives(room_sig, seed):
    """Grounded once and queried again and again, over every world or a subset, as worlds are
    added and across a renewed session: each query gives ground_heads' pairs on those worlds'
    facts, and no query sees the clauses of an earlier one."""
    rng = random.Random(seed)
    clauses, worlds = random_case(rng, room_sig, 8)
    grounder = WorldGrounder(worlds[:5], renew=2)
    for step in range(5):
        if step == 2:
            grounder.extend(worlds[5:])
        n = len(grounder)
        subset = sorted(rng.sample(range(n), rng.randint(1, n))) if step % 2 else None
        some = rng.sample(clauses, rng.randint(1, len(clauses)))
        chosen = subset if subset is not None else list(range(n))
        want = _pairs(ground_heads(some, world_facts([worlds[w] for w in chosen])), chosen)
        assert _pairs(grounder.heads(some, subset)) == want
        assert _pairs(grounder.heads(some, subset, fast=False)) == want


def test_world_facts_name_each_predicate_apart():
    world = [parse_atom("connect(1,2)"), parse_atom("visited_black"), parse_atom('note("a(b")')]
    assert world_facts([world]) == 'ex_connect(0,1,2).\nex_note(0,"a(b").\nex_visited_black(0).\nworld(0).\n'


def test_a_world_grounder_recovers_from_a_query_clingo_refuses():
    from hilp.logic.errors import InputError
    from hilp.logic.terms import Atom, Clause

    worlds = [[parse_atom("q(1)")], [parse_atom("q(2)")]]
    grounder = WorldGrounder(worlds)
    unsafe = Clause(Atom("g", (Var("Z"),)), (Literal(Atom("q", (Var("X"),))),))  # Z is in no body literal
    good = Clause(Atom("g", (Var("X"),)), (Literal(Atom("q", (Var("X"),))),))
    try:
        grounder.heads([unsafe])
    except InputError as err:
        assert "<candidates>" in str(err)
    else:
        raise AssertionError("clingo grounded an unsafe rule")
    assert _pairs(grounder.heads([good])) == [[(0, "g(1)"), (1, "g(2)")]]

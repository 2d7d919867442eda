"""Hypothesis strategies for hilp values (terms, atoms, clauses)."""

from __future__ import annotations

from hypothesis import strategies as st

from hilp.logic.terms import Atom, Clause, Comparison, Const, Literal, Var

names = st.from_regex(r"[a-z][a-z0-9_]{0,6}", fullmatch=True).filter(lambda s: s not in {"not"})
var_names = st.from_regex(r"[A-Z][A-Za-z0-9_]{0,4}", fullmatch=True)
variables = var_names.map(Var)
constants = st.one_of(
    names.map(Const),
    st.integers(-50, 50).map(Const),
    st.text(st.characters(min_codepoint=32, max_codepoint=126), max_size=6).map(lambda s: Const(s, string=True)),
)


def terms(depth: int = 2):
    leaves = st.one_of(variables, constants)
    if depth == 0:
        return leaves
    return st.one_of(leaves, st.builds(lambda n, a: Atom(n, tuple(a)), names, st.lists(terms(depth - 1), min_size=1, max_size=3)))


def atoms(ground: bool = False):
    arg = constants if ground else terms(1)
    return st.builds(lambda n, a: Atom(n, tuple(a)), names, st.lists(arg, max_size=3))


literals = st.builds(Literal, atoms(), st.booleans())
comparisons = st.builds(Comparison, st.sampled_from(["=", "!=", "<", "<=", ">", ">="]), st.one_of(variables, constants), st.one_of(variables, constants))
clauses = st.builds(lambda h, b: Clause(h, tuple(b)), atoms(), st.lists(st.one_of(literals, comparisons), max_size=4))

"""Every ASP program hilp generates comes from here, rendered from hilp values (never string pieces).

- :func:`facts` — a set of ground atoms as facts.
- :func:`tagged` — a program rewritten to run many worlds at once: each atom ``a`` of world ``W``
  becomes ``T(W,a)``, so one grounding answers every world (batched simulation).
- :func:`flat_atom` — the same for the learner's grounding, one predicate per predicate:
  ``p(X,Y)`` of world ``W`` becomes ``ex_p(W,X,Y)``, so clingo indexes each predicate apart instead
  of matching every atom of a world against every body literal.
"""

from __future__ import annotations

from typing import Iterable, Sequence

from .terms import Atom, Clause, Comparison, Const, Literal, Var, variables_of

WORLD = "world"  # world(W): W is a world (query, example) of a tagged program


def facts(atoms: Iterable[Atom]) -> str:
    return "".join(f"{a}.\n" for a in atoms)


def fresh_var(clauses: Sequence[Clause], base: str = "W") -> Var:
    """A variable name that occurs in none of ``clauses``."""
    used = {v.name for c in clauses for v in variables_of(c)}
    name = base
    while name in used:
        name += "_"
    return Var(name)


def tag_atom(tag: str, world, a: Atom) -> Atom:
    w = world if isinstance(world, (Var, Const)) else Const(world)
    return Atom(tag, (w, a))


def flat_atom(prefix: str, world, a: Atom) -> Atom:
    """``p(X,Y)`` of ``world`` as ``<prefix>p(world,X,Y)`` (``p`` as ``<prefix>p(world)``)."""
    w = world if isinstance(world, (Var, Const)) else Const(world)
    return Atom(prefix + a.pred, (w,) + a.args)


def flat_facts(prefix: str, world: int, atoms: Iterable[Atom]) -> str:
    """:func:`flat_atom` of each atom as a fact, and ``world(world).`` (from the atoms' text: the
    predicate name holds no parenthesis, so the first one opens the arguments)."""
    lines = []
    for a in atoms:
        text = str(a)
        lines.append(f"{prefix}{text.replace('(', f'({world},', 1)}.\n" if a.args else f"{prefix}{text}({world}).\n")
    return "".join(lines) + f"{WORLD}({world}).\n"


def shared_chunk(target: str, link: str, chunk: str) -> str:
    """``target(W,A) :- link(W,K), chunk(K,A).``: a set of facts many worlds share, written once."""
    return f"{target}(W,A) :- {link}(W,K), {chunk}(K,A).\n"


def tagged_clause(c: Clause, tag: str, head_tag: str, w: Var) -> Clause:
    """``h :- b1, not b2, X != Y.`` as ``head_tag(W,h) :- world(W), tag(W,b1), not tag(W,b2), X != Y.``"""
    body: list = [Literal(Atom(WORLD, (w,)))]
    for item in c.body:
        if isinstance(item, Literal):
            body.append(Literal(tag_atom(tag, w, item.atom), item.positive))
        elif isinstance(item, Comparison):
            body.append(item)
        else:  # pragma: no cover - Clause bodies hold only these two kinds
            raise TypeError(type(item).__name__)
    return Clause(tag_atom(head_tag, w, c.head), tuple(body))


def tagged(clauses: Sequence[Clause], tag: str, head_tag: str | None = None, world: Const | None = None) -> str:
    """The clauses as one program over tagged worlds: derived atoms stay in ``tag`` unless
    ``head_tag`` names another predicate (then derivations do not chain). With ``world``, the
    clauses speak of that one world (a constant, or a part's parameter such as ``t``)."""
    w = world if world is not None else fresh_var(clauses)
    return "".join(f"{tagged_clause(c, tag, head_tag or tag, w)}\n" for c in clauses)


def show(tag: str, arity: int = 2) -> str:
    return f"#show {tag}/{arity}.\n"


def pattern(name: str, arity: int, prefix: str = "V") -> Atom:
    """``name(V1,...,Vn)``: the atom pattern of a predicate."""
    return Atom(name, tuple(Var(f"{prefix}{i + 1}") for i in range(arity)))


def show_tagged(tag: str, patterns: Iterable[Atom]) -> str:
    """Show only the tagged atoms that match ``patterns``: ``#show tag(W,p) : tag(W,p).``

    Includes ``#show.``, which hides every atom not shown explicitly.
    """
    w = Var("W")
    return "#show.\n" + "".join(f"#show {tag_atom(tag, w, p)} : {tag_atom(tag, w, p)}.\n" for p in patterns)


def externals(atoms: Iterable[Atom]) -> str:
    """``#external a.`` for each atom: inputs a multi-shot grounding is asked about (:mod:`hilp.logic.multishot`)."""
    return "".join(f"#external {a}.\n" for a in atoms)


def bridge(target: str, source: str) -> str:
    """``target(W,A) :- source(W,A).``: inputs held apart from the atoms rules derive, then joined."""
    w, a = Var("W"), Var("A")
    return f"{Clause(Atom(target, (w, a)), (Literal(Atom(source, (w, a))),))}\n"

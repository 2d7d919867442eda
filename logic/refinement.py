"""Refinement operators (the paper's Appendix A; Cropper & Morel's specialisation).

From a clause, one refinement step either adds one body literal built from the signature
(respecting argument types, ``max_body`` and ``max_vars``), unifies two variables of the same type,
or (optionally) adds a built-in ``X != Y``. Search starts from the most general clauses:

- preconditions: ``g(Y) :- cur_act(X,Y).``
- effects: ``e(V1,...,Vn) :- g(X).`` for each event ``e``, and ``del(e(V1,...,Vn)) :- g(X), e(V1,...,Vn).``

Clauses on the way may be unsafe (a head variable not yet bound); only safe clauses are candidates
for weighting and export (:meth:`Clause.is_safe`). Results are free of duplicates up to variable
renaming (:func:`canonical`) and sorted, so a run is reproducible.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Iterable, Iterator, Optional

from .errors import HilpError
from .signature import CUR_ACT, DEL, Predicate, Signature
from .terms import Atom, Clause, Comparison, Literal, Var, as_atom, substitute, variables_of

PRECONDITION, EFFECT = "precondition", "effect"
_VAR_NAMES = "XYZUVWABCDEFGHIJKLMNOPQRST"


def var_name(i: int) -> str:
    """X, Y, Z, U, V, W, A, B, ... then X1, Y1, ..."""
    n = len(_VAR_NAMES)
    return _VAR_NAMES[i % n] + (str(i // n) if i >= n else "")


def body_length(c: Clause) -> int:
    """Body literals other than comparisons (``cur_act`` included): what ``max_body`` bounds."""
    return sum(1 for b in c.body if isinstance(b, Literal))


def head_target(c: Clause) -> Atom:
    """The atom a clause derives, ``e(...)`` for ``del(e(...))``."""
    if c.head.pred == DEL and c.head.arity == 1:
        inner = as_atom(c.head.args[0])
        if inner is not None:
            return inner
    return c.head


@dataclass(frozen=True)
class Settings:
    max_body: int
    max_vars: int
    inequalities: bool = True  # allow X != Y between variables of one type


class Refiner:
    """Refinement over one signature and one part (``precondition`` or ``effect``)."""

    def __init__(self, signature: Signature, part: str, *, max_body: Optional[int] = None, max_vars: Optional[int] = None, inequalities: bool = True):
        if part not in (PRECONDITION, EFFECT):
            raise ValueError(f"part must be {PRECONDITION!r} or {EFFECT!r}, got {part!r}")
        self.signature = signature
        self.part = part
        self.settings = Settings(max_body or signature.max_body, max_vars or signature.max_vars, inequalities)
        self._body_preds: list[Predicate] = sorted(signature.properties + signature.events, key=lambda p: (p.name, p.arity))
        self._types: dict[str, tuple] = {p.name: tuple(p.arg_type(i) for i in range(p.arity)) for p in signature.predicates}
        cur = signature.cur_act()
        self._types[CUR_ACT] = tuple(cur.arg_type(i) for i in range(2))

    # -- roots -------------------------------------------------------------------------------
    def roots(self) -> list[Clause]:
        """The most general clauses of this part, one per target (two per event for effects)."""
        sub = self.signature.subgoal
        X, Y = Var("X"), Var("Y")
        if self.part == PRECONDITION:
            return [self.canonical(Clause(Atom(sub.name, (Y,)), (Literal(Atom(CUR_ACT, (X, Y))),)))]
        out = []
        for e in sorted(self.signature.events, key=lambda p: p.name):
            args = tuple(Var(var_name(i + 1)) for i in range(e.arity))
            target = Atom(e.name, args)
            start = Literal(Atom(sub.name, (X,)))
            out.append(self.canonical(Clause(target, (start,))))
            out.append(self.canonical(Clause(Atom(DEL, (target,)), (start, Literal(target)))))
        return out

    def canonical(self, c: Clause) -> Clause:
        """:func:`canonical` with this signature's types, the root literal (cur_act / subgoal) first."""
        return canonical(c, self.var_types(c), (CUR_ACT, self.signature.subgoal.name))

    def roots_for(self, target: str, delete: bool = False) -> list[Clause]:
        """Roots deriving predicate ``target`` (``del(target(...))`` when ``delete``)."""
        out = [r for r in self.roots() if head_target(r).pred == target and (r.head.pred == DEL) == delete]
        if not out:
            raise HilpError(f"no {self.part} target {target!r} in {self.signature.path}")
        return out

    # -- one step ----------------------------------------------------------------------------
    def refine(self, clause: Clause) -> list[Clause]:
        """Every one-step specialisation of ``clause``: canonical, distinct, sorted."""
        seen: dict[str, Clause] = {}
        for c in itertools.chain(self._add_literal(clause), self._unify(clause), self._add_inequality(clause)):
            if self._within_bounds(c):
                c = self.canonical(c)
                seen.setdefault(str(c), c)
        return [seen[k] for k in sorted(seen)]

    def _within_bounds(self, c: Clause) -> bool:
        return body_length(c) <= self.settings.max_body and len(c.variables()) <= self.settings.max_vars

    def var_types(self, c: Clause) -> dict[Var, str]:
        """Each variable's type, from its first typed occurrence."""
        types: dict[Var, str] = {}
        for a in itertools.chain([head_target(c)], c.body_atoms()):
            for t, arg in zip(self._types.get(a.pred, ()), a.args):
                if isinstance(arg, Var):
                    types.setdefault(arg, t)
        return types

    def _add_literal(self, c: Clause) -> Iterator[Clause]:
        if body_length(c) >= self.settings.max_body:
            return
        types = self.var_types(c)
        existing = set(c.body)
        free_names = len(c.variables())
        for p in self._body_preds:
            slots = self._types[p.name]
            for args in self._argument_choices(slots, types, free_names):
                lit = Literal(Atom(p.name, args))
                if lit in existing or lit.atom == c.head:
                    continue  # a repeated literal, or the head itself (deriving a true atom changes nothing)
                # Keep clauses linked: a new literal shares a variable with the clause (arity 0 excepted).
                if args and not any(a in types for a in args):
                    continue
                yield Clause(c.head, c.body + (lit,))

    def _argument_choices(self, slots: tuple, types: dict[Var, str], n_vars: int) -> Iterator[tuple]:
        """Argument tuples: per slot an existing variable of that type or a new variable.

        New variables are numbered in order, so ``p(A,B)`` and ``p(B,A)`` with both new are one choice.
        """
        limit = self.settings.max_vars

        def go(i: int, chosen: tuple, fresh: int) -> Iterator[tuple]:
            if i == len(slots):
                yield chosen
                return
            for v, t in types.items():
                if t == slots[i]:
                    yield from go(i + 1, chosen + (v,), fresh)
            for j in range(fresh):  # a new variable introduced earlier in this literal
                v = Var(f"_N{j}")
                if _slot_type(chosen, slots, v) == slots[i]:
                    yield from go(i + 1, chosen + (v,), fresh)
            if n_vars + fresh < limit:
                yield from go(i + 1, chosen + (Var(f"_N{fresh}"),), fresh + 1)

        for args in go(0, (), 0):
            yield _rename_fresh(args, n_vars)

    def _unify(self, c: Clause) -> Iterator[Clause]:
        types = self.var_types(c)
        vs = c.variables()
        for a, b in itertools.combinations(vs, 2):
            if types.get(a, "any") != types.get(b, "any"):
                continue
            if any(isinstance(x, Comparison) and {x.left, x.right} == {a, b} for x in c.body):
                continue  # X != Y and then X = Y is a contradiction
            u = substitute(c, {b: a})
            body = tuple(dict.fromkeys(u.body))  # unification may make two literals equal
            yield Clause(u.head, body)

    def _add_inequality(self, c: Clause) -> Iterator[Clause]:
        if not self.settings.inequalities:
            return
        types = self.var_types(c)
        bound = {v for a in c.body_atoms() for v in variables_of(a)}
        present = {frozenset((x.left, x.right)) for x in c.body if isinstance(x, Comparison)}
        for a, b in itertools.combinations(sorted(bound), 2):
            if types.get(a, "any") == types.get(b, "any") and frozenset((a, b)) not in present:
                yield Clause(c.head, c.body + (Comparison("!=", a, b),))

    # -- search helpers ----------------------------------------------------------------------
    def descendants(self, clause: Clause, depth: int) -> list[Clause]:
        """Every clause reachable in 1..depth steps (breadth first), canonical and sorted."""
        frontier, seen = [clause], {str(self.canonical(clause))}
        out: list[Clause] = []
        for _ in range(depth):
            nxt = []
            for c in frontier:
                for r in self.refine(c):
                    k = str(r)
                    if k not in seen:
                        seen.add(k)
                        nxt.append(r)
            out.extend(nxt)
            frontier = nxt
        return sorted(out, key=str)


def _slot_type(chosen: tuple, slots: tuple, v: Var) -> Optional[str]:
    for arg, t in zip(chosen, slots):
        if arg == v:
            return t
    return None


def _rename_fresh(args: tuple, n_vars: int) -> tuple:
    """Placeholder variables ``_Nk`` become names not used by the clause (renamed canonically later)."""
    return tuple(Var(f"V_{n_vars + int(a.name[2:])}") if isinstance(a, Var) and a.name.startswith("_N") else a for a in args)


def canonical(c: Clause, types: Optional[dict] = None, first: tuple = ()) -> Clause:
    """``c`` with body literals ordered and variables renamed so that renamings of a clause coincide.

    Two steps. The *key*: head variables numbered in head order, body literals sorted by their
    shape (predicate, sign, which head variables they use), every order tried within literals of
    equal shape (bounded), the smallest text wins. The *display*: from the key alone, literals of
    the predicates in ``first`` (the root literal: ``cur_act``, the subgoal) lead, and variables are
    named by first appearance per type: the first type met gets X, Y, Z, ...; another type its
    initial (T, U, ... for a type ``thing``). So equal keys print equally, and rules read as one writes them.
    """
    head_vars: dict[Var, int] = {}
    for v in variables_of(head_target(c)):
        head_vars.setdefault(v, len(head_vars))
    lits = [b for b in c.body if isinstance(b, Literal)]
    comps = [b for b in c.body if isinstance(b, Comparison)]

    def shape(lit: Literal):
        return (lit.atom.pred, not lit.positive, tuple(head_vars.get(a, -1) if isinstance(a, Var) else str(a) for a in lit.atom.args))

    lits.sort(key=shape)
    groups = [list(g) for _, g in itertools.groupby(lits, key=shape)]
    best: Optional[tuple[str, Clause, dict]] = None
    for order in _group_orders(groups):
        key, back = _placeholders(c.head, order, comps, head_vars)
        text = str(key)
        if best is None or text < best[0]:
            best = (text, key, back)
    assert best is not None
    _, key, back = best
    key_types = {ph: (types or {}).get(orig, "any") for ph, orig in back.items()}
    return _display(key, key_types, first)


def _group_orders(groups: list[list[Literal]], limit: int = 720) -> Iterable[list[Literal]]:
    total = 1
    for g in groups:
        for k in range(2, len(g) + 1):
            total *= k
    if total > limit:
        return [list(itertools.chain.from_iterable(groups))]
    per_group = [list(itertools.permutations(g)) for g in groups]
    return [list(itertools.chain.from_iterable(choice)) for choice in itertools.product(*per_group)]


def _placeholders(head: Atom, lits: list[Literal], comps: list[Comparison], head_vars: dict[Var, int]) -> tuple[Clause, dict]:
    """The clause with variables renamed ``V0, V1, ...`` by first appearance (head first); and the map back."""
    mapping: dict[Var, Var] = {}
    for v, _ in sorted(head_vars.items(), key=lambda kv: kv[1]):
        mapping[v] = Var(f"V{len(mapping)}")
    for item in itertools.chain(lits, comps):
        for v in variables_of(item):
            if v not in mapping:
                mapping[v] = Var(f"V{len(mapping)}")
    new_lits = [substitute(l, mapping) for l in lits]
    new_comps = sorted({_ordered(substitute(x, mapping)) for x in comps}, key=str)  # unification can make two equal
    key = Clause(substitute(head, mapping), tuple(new_lits) + tuple(new_comps))
    return key, {ph: orig for orig, ph in mapping.items()}


def _ordered(x: Comparison) -> Comparison:
    if x.op in ("!=", "=") and str(x.right) < str(x.left):
        return Comparison(x.op, x.right, x.left)
    return x


def _display(key: Clause, types: dict, first: tuple) -> Clause:
    lits = [b for b in key.body if isinstance(b, Literal)]
    lead = [l for l in lits if l.atom.pred in first]
    rest = [l for l in lits if l.atom.pred not in first]
    comps = [b for b in key.body if isinstance(b, Comparison)]
    order: dict[Var, None] = {}
    for item in itertools.chain(lead, rest, [head_target(key)], comps):
        for v in variables_of(item):
            order.setdefault(v)
    names: dict[Var, Var] = {}
    used: set[str] = set()
    primary = types.get(next(iter(order), None), "any") if order else "any"
    for v in order:
        names[v] = Var(_fresh_name(types.get(v, "any"), primary, used))
        used.add(names[v].name)
    new_comps = sorted({_ordered(substitute(x, names)) for x in comps}, key=str)
    body = tuple(substitute(l, names) for l in lead + rest) + tuple(new_comps)
    return Clause(substitute(key.head, names), body)


def _fresh_name(type_name: str, primary: str, used: set) -> str:
    if type_name == primary or not type_name[:1].isalpha():
        pool = list(_VAR_NAMES)
    else:
        start = type_name[0].upper()
        pool = [chr(c) for c in range(ord(start), ord("Z") + 1)] + list(_VAR_NAMES)
    for name in pool:
        if name not in used:
            return name
    i = 1
    while True:
        for name in _VAR_NAMES:
            if f"{name}{i}" not in used:
                return f"{name}{i}"
        i += 1

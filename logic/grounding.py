"""Grounding candidate clauses over many worlds at once, for the learner.

All candidates and all worlds (each a set of facts: one transition's part input) go into **one**
clingo grounding, each fact ``p(a,b)`` of world ``w`` as ``ex_p(w,a,b)`` and each candidate ``i``
rewritten as

    inst(i, W, Head, (B1,...,Bn)) :- world(W), ex_b1(W,...), ..., ex_bn(W,...), comparisons.

so clingo returns exactly the substitutions whose body atoms are true in some world — no dense
(atoms × constants^vars) tensors. One predicate per predicate (not one ``ex(W,Atom)``) lets clingo
index each apart: a body literal is matched against the world's atoms of its predicate only.

- :func:`ground_clauses` — every instance: flat integer arrays over one atom vocabulary shared by
  all worlds, ready to be turned into index tensors.
- :func:`ground_heads` — only the distinct (world, head) pairs each clause derives, over worlds
  rendered once by :func:`world_facts` (the learner grounds the same worlds for every new batch of
  candidates); the model is read as clingo's own values (:func:`hilp.logic.asp.solve_arguments`).

Each world's facts are written in text order, so the program handed to clingo, the vocabulary and
every index do not depend on set iteration order (Python's hash seed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from . import asp, encode
from .errors import HilpError
from .terms import Atom, Clause, Comparison, Const, Literal, Var


@dataclass
class ClauseGrounding:
    """The instances of one clause: world index, head atom index and body atom indices per instance."""

    world: np.ndarray  # (n,) int64
    head: np.ndarray  # (n,) int64
    body: np.ndarray  # (n, body length) int64

    def __len__(self) -> int:
        return int(self.world.shape[0])


@dataclass
class Grounding:
    atoms: list  # vocabulary: index -> ground Atom
    index: dict  # Atom -> index
    facts: list  # per world: np.ndarray of the atom indices true in it
    clauses: list  # per clause: ClauseGrounding


PREFIX = "ex_"  # p(...) of a world W is ex_p(W,...) in the grounding program


def world_facts(worlds: Sequence[Iterable[Atom]], first: int = 0) -> str:
    """The worlds as facts of a grounding program: ``p(a,b)`` of the ``w``-th world as
    ``ex_p(w,a,b)``, and ``world(w)``, worlds numbered from ``first``; each world's facts in text
    order (not set order)."""
    return "".join(encode.flat_facts(PREFIX, w, sorted(world, key=str)) for w, world in enumerate(worlds, first))


def ground_clauses(clauses: Sequence[Clause], worlds: Sequence[Iterable[Atom]], *, chain: bool = False) -> Grounding:
    """Instances of every clause in every world, from one clingo grounding.

    With ``chain``, derived heads count as possibly true for other clauses' bodies (the supported
    atoms of several deduction steps); otherwise bodies match the worlds' facts only.
    """
    _positive_bodies(clauses)
    atoms: list[Atom] = []
    index: dict[Atom, int] = {}
    by_text: dict[str, int] = {}

    def intern(a: Atom) -> int:
        i = index.get(a)
        if i is None:
            i = index[a] = len(atoms)
            atoms.append(a)
            by_text[str(a)] = i
        return i

    worlds = [sorted(world, key=str) for world in worlds]
    facts = [np.fromiter((intern(a) for a in world), dtype=np.int64, count=len(world)) for world in worlds]
    program = [("base", world_facts(worlds) + _instance_rules(clauses, chain))]
    symbols = asp.solve(program, ["base"], origin="<candidates>", shown=True)
    rows: list[list[tuple]] = [[] for _ in clauses]
    cache: dict = {}

    def lookup(sym) -> int:
        i = cache.get(sym)
        if i is None:
            text = str(sym)
            i = by_text.get(text)
            if i is None:
                i = intern(asp.symbol_to_atom(sym))
            cache[sym] = i
        return i

    for sym in symbols:
        if sym.name != "inst":
            continue
        cid, world, head, body = sym.arguments
        rows[cid.number].append((world.number, lookup(head), tuple(lookup(b) for b in body.arguments)))
    out = []
    for c, r in zip(clauses, rows):
        k = sum(1 for b in c.body if isinstance(b, Literal))
        r.sort()
        out.append(
            ClauseGrounding(
                np.array([x[0] for x in r], dtype=np.int64),
                np.array([x[1] for x in r], dtype=np.int64),
                np.array([x[2] for x in r], dtype=np.int64).reshape(len(r), k),
            )
        )
    return Grounding(atoms, index, facts, out)


def ground_heads(clauses: Sequence[Clause], facts: str, *, fast: bool = True) -> tuple[list[Atom], list[ClauseGrounding]]:
    """(head vocabulary, per clause its distinct (world, head) pairs sorted, bodies of length 0)
    of ``clauses`` over the worlds of ``facts`` (:func:`world_facts`; worlds numbered as there).

    What a learner over crisp facts needs, and far fewer symbols to read back than every
    instance. Each distinct number and head is converted once, not once per symbol; ``fast`` off
    reads the model through clingo's public Python API instead (the same result).
    """
    _positive_bodies(clauses)
    program = [("base", facts + _instance_rules(clauses, False, heads_only=True))]
    return _heads(asp.solve_arguments(program, ["base"], 3, origin="<candidates>", fast=fast), len(clauses))


SUBSET_SHARE = 0.75  # WorldGrounder: a subset of fewer worlds than this share is grounded from text


class WorldGrounder:
    """:func:`ground_heads` over worlds whose facts clingo reads and grounds once (an
    :class:`hilp.logic.asp.Session`), for a learner that grounds new candidates over the same
    worlds again and again: only the candidates are parsed and grounded per call.

    Worlds are numbered 0, 1, ... as added (:meth:`extend`); :meth:`heads` grounds over all of them
    or over a subset (one of fewer than ``SUBSET_SHARE`` of the worlds from its facts' text).
    After ``renew`` calls the session is started again from the facts (each call leaves a little
    of clingo's memory behind).
    """

    def __init__(self, worlds: Sequence[Iterable[Atom]] = (), renew: int = 64):
        self.renew = renew
        self._facts: list[str] = []
        self._session: asp.Session | None = None
        self.extend(worlds)

    def __len__(self) -> int:
        return len(self._facts)

    def extend(self, worlds: Sequence[Iterable[Atom]]) -> None:
        text = [world_facts([w], len(self._facts) + i) for i, w in enumerate(worlds)]
        self._facts.extend(text)
        if self._session is not None and text:
            self._session.add("".join(text))

    def from_text(self, worlds: Sequence[int]) -> bool:
        """Whether :meth:`heads` grounds these worlds from their facts' text, not in the session:
        clingo grounds a query's body over every world of the session before the selection
        prunes it, so a small subset is quicker grounded from its own facts."""
        return len(worlds) < SUBSET_SHARE * len(self._facts)

    def text(self, worlds: Sequence[int]) -> str:
        """The facts of these worlds, numbered as here (:func:`world_facts`)."""
        return "".join(self._facts[int(w)] for w in worlds)

    def heads(self, clauses: Sequence[Clause], worlds: Sequence[int] | None = None, *, fast: bool = True) -> tuple[list[Atom], list[ClauseGrounding]]:
        """What ``ground_heads(clauses, world_facts(those worlds, numbered as here))`` gives."""
        _positive_bodies(clauses)
        n = len(self._facts)
        if worlds is not None and len(worlds) == n and np.array_equal(np.asarray(worlds), np.arange(n)):
            worlds = None  # every world, in order: no selection
        if worlds is not None and self.from_text(worlds):
            return ground_heads(clauses, self.text(worlds), fast=fast)
        if self._session is None or self._session.queries >= self.renew:
            self._session = asp.Session("".join(self._facts), origin="<candidates>")
        session = self._session
        on = session.external()
        if worlds is None:
            select, world = "", encode.WORLD
        else:
            world = f"hilp_sel{session.queries}"
            select = "".join(f"{world}({int(w)}).\n" for w in worlds)
        head = f"hd{session.queries}"
        rules = select + _instance_rules(clauses, False, heads_only=True, world=world, head=head, extra=(Literal(Atom(on, ())),))
        try:
            return _heads(session.query(rules, 3, fast=fast), len(clauses))
        except BaseException:
            self._session = None  # a control that failed mid-step is not used again
            raise


def _heads(columns: list[list], n_clauses: int) -> tuple[list[Atom], list[ClauseGrounding]]:
    cids, worlds, heads = columns
    numbers: dict = {}
    found: dict = {}
    atoms: list[Atom] = []

    def number(h) -> int:
        v = numbers.get(h)
        if v is None:
            v = numbers[h] = asp.handle_number(h)
        return v

    def atom(h) -> int:
        i = found.get(h)
        if i is None:
            i = found[h] = len(atoms)
            atoms.append(asp.handle_atom(h))
        return i

    cid = np.fromiter(map(number, cids), dtype=np.int64, count=len(cids))
    world = np.fromiter(map(number, worlds), dtype=np.int64, count=len(worlds))
    head = np.fromiter(map(atom, heads), dtype=np.int64, count=len(heads))
    order = np.lexsort((head, world, cid))
    cid, world, head = cid[order], world[order], head[order]
    bounds = np.searchsorted(cid, np.arange(n_clauses + 1))
    return atoms, [ClauseGrounding(world[a:b], head[a:b], np.zeros((b - a, 0), dtype=np.int64)) for a, b in zip(bounds[:-1], bounds[1:])]


def _positive_bodies(clauses: Sequence[Clause]) -> None:
    for c in clauses:
        if any(isinstance(b, Literal) and not b.positive for b in c.body):
            raise HilpError(f"the learner grounds positive bodies only: {c}")


def _instance_rules(clauses: Sequence[Clause], chain: bool, heads_only: bool = False, *, world: str = encode.WORLD, head: str = "hd", extra: tuple = ()) -> str:
    w = encode.fresh_var(clauses)
    lines = []
    for i, c in enumerate(clauses):
        body_atoms = [b.atom for b in c.body if isinstance(b, Literal)]
        body: list = [*extra, Literal(Atom(world, (w,)))]
        body += [Literal(encode.flat_atom(PREFIX, w, a)) for a in body_atoms]
        body += [b for b in c.body if isinstance(b, Comparison)]
        head_atom = Atom(head, (Const(i), w, c.head)) if heads_only else Atom("inst", (Const(i), w, c.head, Atom("", tuple(body_atoms))))
        lines.append(str(Clause(head_atom, tuple(body))))
    if chain:  # a derived head is one more fact of its world: ex_p(W,V1,...) :- inst(I,W,p(V1,...),B).
        for pred, arity in sorted({(c.head.pred, len(c.head.args)) for c in clauses}):
            pattern = encode.pattern(pred, arity)
            lines.append(str(Clause(encode.flat_atom(PREFIX, w, pattern), (Literal(Atom("inst", (Var("I"), w, pattern, Var("B")))),))))
    if heads_only:
        assert not chain, "heads_only reads no bodies, so derived heads cannot chain"
        return "\n".join(lines) + f"\n#show {head}/3.\n"
    return "\n".join(lines) + "\n#show inst/4.\n"

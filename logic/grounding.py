"""Grounding candidate clauses over many worlds at once, for the learner.

All candidates and all worlds (each a set of facts: one transition's part input) go into **one**
clingo grounding, each candidate ``i`` rewritten as

    inst(i, W, Head, (B1,...,Bn)) :- world(W), ex(W,B1), ..., ex(W,Bn), comparisons.

so clingo returns exactly the substitutions whose body atoms are true in some world — no dense
(atoms × constants^vars) tensors. Out come flat integer arrays over one atom vocabulary shared by
all worlds, ready to be turned into index tensors. Each world's facts are read in text order, so
the vocabulary, the program handed to clingo and every index do not depend on set iteration order
(Python's hash seed).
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


def ground_clauses(clauses: Sequence[Clause], worlds: Sequence[Iterable[Atom]], *, chain: bool = False, heads_only: bool = False) -> Grounding:
    """Instances of every clause in every world, from one clingo grounding.

    With ``chain``, derived heads count as possibly true for other clauses' bodies (the supported
    atoms of several deduction steps); otherwise bodies match the worlds' facts only. With
    ``heads_only``, only the distinct (world, head) pairs each clause derives come back (bodies of
    length 0): what a learner over crisp facts needs, and far fewer symbols to read back.
    """
    for c in clauses:
        if any(isinstance(b, Literal) and not b.positive for b in c.body):
            raise HilpError(f"the learner grounds positive bodies only: {c}")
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

    facts: list[np.ndarray] = []
    chunks: list[str] = []
    for w, world in enumerate(worlds):
        world = sorted(world, key=str)  # not set order: that changes with the hash seed
        facts.append(np.fromiter((intern(a) for a in world), dtype=np.int64, count=len(world)))
        chunks.append(encode.tagged_facts("ex", w, world))
    chunks.append(_instance_rules(clauses, chain, heads_only))

    symbols = asp.solve([("base", "".join(chunks))], ["base"], origin="<candidates>", shown=True)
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

    if heads_only:
        _read_heads(symbols, rows, by_text, intern)
    for sym in symbols if not heads_only else ():
        if sym.name != "inst":
            continue
        cid, world, head, body = sym.arguments
        rows[cid.number].append((world.number, lookup(head), tuple(lookup(b) for b in body.arguments)))
    out = []
    for c, r in zip(clauses, rows):
        k = 0 if heads_only else sum(1 for b in c.body if isinstance(b, Literal))
        r.sort()
        out.append(
            ClauseGrounding(
                np.array([x[0] for x in r], dtype=np.int64),
                np.array([x[1] for x in r], dtype=np.int64),
                np.array([x[2] for x in r], dtype=np.int64).reshape(len(r), k),
            )
        )
    return Grounding(atoms, index, facts, out)


def _read_heads(symbols, rows: list, by_text: dict, intern) -> None:
    """``hd(I,W,Head)`` symbols into rows, read from their text (one call into clingo per symbol)."""
    for sym in symbols:
        text = str(sym)
        if not text.startswith("hd("):
            continue
        cid, world, head = text[3:-1].split(",", 2)
        i = by_text.get(head)
        if i is None:
            i = intern(asp.parse_atom(head))
        rows[int(cid)].append((int(world), i, ()))


def _instance_rules(clauses: Sequence[Clause], chain: bool, heads_only: bool = False) -> str:
    w = encode.fresh_var(clauses)
    lines = []
    for i, c in enumerate(clauses):
        body_atoms = [b.atom for b in c.body if isinstance(b, Literal)]
        body: list = [Literal(Atom(encode.WORLD, (w,)))]
        body += [Literal(encode.tag_atom("ex", w, a)) for a in body_atoms]
        body += [b for b in c.body if isinstance(b, Comparison)]
        head = Atom("hd", (Const(i), w, c.head)) if heads_only else Atom("inst", (Const(i), w, c.head, Atom("", tuple(body_atoms))))
        lines.append(str(Clause(head, tuple(body))))
    if chain:
        lines.append(str(Clause(encode.tag_atom("ex", w, Var("H")), (Literal(Atom("inst", (Var("I"), w, Var("H"), Var("B")))),))))
    if heads_only:
        assert not chain, "heads_only reads no bodies, so derived heads cannot chain"
        return "\n".join(lines) + "\n#show hd/3.\n"
    return "\n".join(lines) + "\n#show inst/4.\n"

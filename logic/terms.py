"""Terms, atoms, literals and clauses: small immutable values that print as clingo text.

Printing is canonical: ``str(atom)`` of a ground atom is exactly what clingo prints for the same
symbol (``edge(1,2,a)``, ``done_a``), so atom strings in logs, sets and tensors agree with
clingo's models. Rules print as ``head :- lit, lit.`` with ``, `` between body literals.

Parsing text into these values lives in :mod:`hilp.logic.parse` (clingo's own parser).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Iterable, Iterator, Union

_SYMBOLIC = re.compile(r"_*[a-z][A-Za-z0-9_']*\Z")


@dataclass(frozen=True, slots=True, order=True)
class Var:
    """A logic variable (``X``, ``Place``); ``_`` alone is clingo's anonymous variable."""

    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True, order=True)
class Const:
    """A constant: a symbolic name (``red``), an integer (``3``) or, with ``string``, a quoted string."""

    value: Union[int, str]
    string: bool = False

    def __str__(self) -> str:
        if self.string:
            escaped = str(self.value).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
            return f'"{escaped}"'
        return str(self.value)


@dataclass(frozen=True, slots=True, order=True)
class Atom:
    """``pred(arg, ...)``; also a compound term inside another atom (``del(holds(a))``).

    The empty predicate name is a tuple term, as in clingo: ``(a,b)``, ``(a,)``. Atoms live in
    many sets and are printed into many programs, so the hash and the text are computed once.
    """

    pred: str
    args: tuple = ()
    _hash: int = field(default=0, init=False, compare=False, repr=False)
    _text: str = field(default="", init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_hash", hash((self.pred, self.args)))
        inner = ",".join(str(a) for a in self.args)
        if not self.pred:
            text = f"({inner},)" if len(self.args) == 1 else f"({inner})"
        else:
            text = f"{self.pred}({inner})" if self.args else self.pred
        object.__setattr__(self, "_text", text)

    def __hash__(self) -> int:
        return self._hash

    @property
    def arity(self) -> int:
        return len(self.args)

    @property
    def signature(self) -> tuple[str, int]:
        return (self.pred, len(self.args))

    def is_ground(self) -> bool:
        return not any(True for _ in variables_of(self))

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:  # clingo's text, not the dataclass's fields, in tracebacks and test output
        return self._text

    def __getstate__(self):
        return (self.pred, self.args)

    def __setstate__(self, state) -> None:
        object.__setattr__(self, "pred", state[0])
        object.__setattr__(self, "args", state[1])
        self.__post_init__()


Term = Union[Var, Const, Atom]

COMPARISON_OPS = ("=", "!=", "<", "<=", ">", ">=")


@dataclass(frozen=True, slots=True, order=True)
class Literal:
    """A body atom, possibly under default negation (``not p(X)``)."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"not {self.atom}"


@dataclass(frozen=True, slots=True, order=True)
class Comparison:
    """A built-in comparison between two terms: ``X != Y``, ``N < 3``."""

    op: str
    left: Term
    right: Term

    def __post_init__(self) -> None:
        assert self.op in COMPARISON_OPS, self.op

    def __str__(self) -> str:
        return f"{self.left} {self.op} {self.right}"


BodyItem = Union[Literal, Comparison]


@dataclass(frozen=True, slots=True)
class Clause:
    """``head :- body.``; a fact when the body is empty.

    ``comment`` is printed as a ``%`` line above the clause and takes no part in equality.
    ``line`` is where the clause was read from, for messages; it takes no part in equality either.
    """

    head: Atom
    body: tuple = ()
    comment: str = field(default="", compare=False)
    line: int = field(default=0, compare=False)

    def body_atoms(self) -> Iterator[Atom]:
        for item in self.body:
            if isinstance(item, Literal):
                yield item.atom

    def variables(self) -> list[Var]:
        """Distinct variables in order of first appearance, head first."""
        seen: dict[Var, None] = {}
        for v in variables_of(self.head):
            seen.setdefault(v)
        for item in self.body:
            for v in variables_of(item):
                seen.setdefault(v)
        return list(seen)

    def is_safe(self) -> bool:
        """Every variable of the head, of negated literals and of comparisons occurs in a positive literal."""
        bound = {v for item in self.body if isinstance(item, Literal) and item.positive for v in variables_of(item.atom)}
        return all(v in bound for v in self.variables())

    def __str__(self) -> str:
        text = f"{self.head}." if not self.body else f"{self.head} :- {', '.join(str(b) for b in self.body)}."
        if self.comment:
            lines = "".join(f"% {c}\n" if c else "%\n" for c in self.comment.splitlines())
            return lines + text
        return text


def variables_of(item: object) -> Iterator[Var]:
    """Every variable occurrence inside a term, atom, literal, comparison or clause, left to right."""
    if isinstance(item, Var):
        if item.name != "_":
            yield item
    elif isinstance(item, Atom):
        for a in item.args:
            yield from variables_of(a)
    elif isinstance(item, Literal):
        yield from variables_of(item.atom)
    elif isinstance(item, Comparison):
        yield from variables_of(item.left)
        yield from variables_of(item.right)
    elif isinstance(item, Clause):
        yield from variables_of(item.head)
        for b in item.body:
            yield from variables_of(b)


def substitute(item, mapping: dict):
    """``item`` with every variable in ``mapping`` replaced by its image (a term)."""
    if isinstance(item, Var):
        return mapping.get(item, item)
    if isinstance(item, Atom):
        return Atom(item.pred, tuple(substitute(a, mapping) for a in item.args))
    if isinstance(item, Literal):
        return Literal(substitute(item.atom, mapping), item.positive)
    if isinstance(item, Comparison):
        return Comparison(item.op, substitute(item.left, mapping), substitute(item.right, mapping))
    if isinstance(item, Clause):
        return Clause(substitute(item.head, mapping), tuple(substitute(b, mapping) for b in item.body), item.comment, item.line)
    if isinstance(item, Const):
        return item
    raise TypeError(f"cannot substitute into {type(item).__name__}")


def as_atom(term: Term):
    """``term`` read as an atom: a function term, or a bare name (``done_a``); else None.

    Inside an atom a zero-arity name is a :class:`Const`; where an atom is expected (a head, a
    body literal, the argument of ``del``) the same name is the zero-arity atom.
    """
    if isinstance(term, Atom) and term.pred:
        return term
    if isinstance(term, Const) and isinstance(term.value, str) and not term.string:
        return Atom(term.value)
    return None


def constant(value: Union[int, str]) -> Const:
    """A constant from a Python value: ints as integers, lowercase names as symbols, else a string."""
    if isinstance(value, int):
        return Const(value)
    if _SYMBOLIC.match(value):
        return Const(value)
    return Const(value, string=True)


def atom(pred: str, *args: Union[int, str, Term]) -> Atom:
    """Build an atom from Python values: ``atom("edge", 1, 2, "a")``; capitalised strings are variables."""
    terms = []
    for a in args:
        if isinstance(a, (Var, Const, Atom)):
            terms.append(a)
        elif isinstance(a, str) and a[:1].isupper():
            terms.append(Var(a))
        else:
            terms.append(constant(a))
    return Atom(pred, tuple(terms))


def sorted_atoms(atoms: Iterable[Atom]) -> list[Atom]:
    """Atoms in a stable, readable order (by predicate, then printed arguments)."""
    return sorted(atoms, key=lambda a: (a.pred, a.arity, str(a)))

"""Signature files: the language bias of a domain, read by grounding its ASP facts with clingo.

See ``docs/rule-files.md`` (Signature files). A :class:`Signature` knows every predicate's role,
arity and argument types, and checks atoms, states and rule files against them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional, Union

import clingo

from . import asp, limits
from .errors import InputError, Where
from .fileio import read_text
from .parse import parse_statements, rule_to_clause
from .terms import Atom, Const

SUBGOAL, PROPERTY, EVENT = "subgoal", "property", "event"
ROLES = (SUBGOAL, PROPERTY, EVENT)
CUR_ACT, DEL = "cur_act", "del"
RESERVED = (CUR_ACT, DEL)
DEFAULT_MAX_BODY, DEFAULT_MAX_VARS = 4, 4
_FACTS = {"subgoal": 2, "property": 2, "event": 2, "type": 2, "max_body": 1, "max_vars": 1}


@dataclass(frozen=True)
class Predicate:
    name: str
    arity: int
    role: str
    types: tuple = ()  # one type name per argument; empty when the signature gives none

    def arg_type(self, i: int) -> str:
        """The type of argument i; untyped arguments share the type ``any``."""
        return self.types[i] if self.types else "any"

    def __str__(self) -> str:
        return f"{self.name}/{self.arity}"


@dataclass(frozen=True)
class Signature:
    predicates: tuple  # of Predicate, in file order by role
    max_body: int = DEFAULT_MAX_BODY
    max_vars: int = DEFAULT_MAX_VARS
    path: str = "<signature>"
    _by_name: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        self._by_name.update({p.name: p for p in self.predicates})

    @property
    def subgoal(self) -> Predicate:
        return next(p for p in self.predicates if p.role == SUBGOAL)

    @property
    def properties(self) -> list[Predicate]:
        return [p for p in self.predicates if p.role == PROPERTY]

    @property
    def events(self) -> list[Predicate]:
        return [p for p in self.predicates if p.role == EVENT]

    def get(self, name: str) -> Optional[Predicate]:
        return self._by_name.get(name)

    def cur_act(self) -> Predicate:
        """``cur_act/2``: the subgoal argument's type in both places."""
        t = self.subgoal.arg_type(0)
        return Predicate(CUR_ACT, 2, "input", (t, t) if self.subgoal.types else ())

    def role_of(self, a: Atom) -> Optional[str]:
        p = self._by_name.get(a.pred)
        return p.role if p is not None and p.arity == a.arity else None

    def check_atom(self, a: Atom, where: Union[Where, str], roles: tuple = ROLES) -> str:
        """The role of ground atom ``a``; an error naming ``where`` if it is not in the signature."""
        p = self._by_name.get(a.pred)
        if p is None:
            raise InputError(where, f"unknown predicate {a.pred}/{a.arity} in {a} (not in {self.path})")
        if p.arity != a.arity:
            raise InputError(where, f"{a} has {a.arity} arguments, but {p} is declared in {self.path}")
        if p.role not in roles:
            raise InputError(where, f"{a} is a {p.role} atom; expected a {' or '.join(roles)} atom here")
        return p.role

    @classmethod
    def from_file(cls, path: Union[str, Path]) -> "Signature":
        path = Path(path)
        return cls.from_text(read_text(path, "signature"), str(path))

    @classmethod
    def from_text(cls, text: str, path: str = "<signature>") -> "Signature":
        # Check each statement is a known fact (for its line number), then read the atoms with clingo.
        lines: dict[str, int] = {}
        for stm in parse_statements(text, path):
            if stm.ast_type.name == "Comment" or (stm.ast_type.name == "Program" and stm.name == "base"):
                continue
            where = Where(path, stm.location.begin.line, stm.location.begin.column)
            if stm.ast_type.name != "Rule" or stm.body:
                raise InputError(where, f"a signature holds facts only, got: {stm}")
            fact = rule_to_clause(stm, path).head
            if fact.pred not in _FACTS or _FACTS[fact.pred] != fact.arity:
                known = ", ".join(f"{k}/{v}" for k, v in _FACTS.items())
                raise InputError(where, f"unknown signature fact {fact} (expected one of {known})")
            lines.setdefault(str(fact), stm.location.begin.line)
        symbols = asp.solve([("base", text)], ["base"], origin=path)
        return _build(symbols, path, lines)


def _build(symbols: list[clingo.Symbol], path: str, lines: dict[str, int]) -> Signature:
    preds: dict[str, Predicate] = {}
    types: dict[str, tuple] = {}
    settings: dict[str, int] = {}

    def where(sym) -> Where:
        return Where(path, lines.get(str(sym)))

    for sym in sorted(symbols, key=lambda s: lines.get(str(s), 0)):
        args = sym.arguments
        if sym.name in ROLES:
            name, arity = args
            if name.type != clingo.SymbolType.Function or name.arguments or arity.type != clingo.SymbolType.Number or arity.number < 0:
                raise InputError(where(sym), f"expected {sym.name}(name, arity), got {sym}")
            if name.name in RESERVED:
                raise InputError(where(sym), f"{name.name} is reserved by the rule-file contract")
            if name.name in preds:
                raise InputError(where(sym), f"{name.name} is declared twice")
            preds[name.name] = Predicate(name.name, arity.number, sym.name)
        elif sym.name == "type":
            name, tup = args
            if tup.type != clingo.SymbolType.Function or tup.name or any(a.type != clingo.SymbolType.Function or a.arguments for a in tup.arguments):
                raise InputError(where(sym), f"expected type(name, (T1,...,Tn)) with type names, got {sym} (a unary tuple is (T,))")
            if str(name) in types:
                raise InputError(where(sym), f"a second type for {name}: {sym} (one type/2 fact per predicate)")
            types[str(name)] = tuple(a.name for a in tup.arguments)
            lines.setdefault(f"type:{name}", lines.get(str(sym), 0))
        else:
            value = args[0]
            if value.type != clingo.SymbolType.Number or value.number < 1:
                raise InputError(where(sym), f"{sym.name} takes a positive integer, got {sym}")
            if sym.name in settings:
                raise InputError(where(sym), f"a second {sym.name} fact: {sym} (a signature gives it once)")
            limits.check(sym.name, value.number, where(sym), sym.name)
            settings[sym.name] = value.number
    for name, tup in types.items():
        p = preds.get(name)
        if p is None:
            raise InputError(Where(path, lines.get(f"type:{name}")), f"type given for undeclared predicate {name}")
        if len(tup) != p.arity:
            raise InputError(Where(path, lines.get(f"type:{name}")), f"type of {name} has {len(tup)} entries, arity is {p.arity}")
        preds[name] = Predicate(p.name, p.arity, p.role, tup)
    subgoals = [p for p in preds.values() if p.role == SUBGOAL]
    if len(subgoals) != 1:
        raise InputError(path, f"a signature declares exactly one subgoal predicate, found {len(subgoals)}")
    if subgoals[0].arity != 1:
        raise InputError(Where(path, lines.get(f"subgoal({subgoals[0].name},{subgoals[0].arity})")), f"the subgoal predicate must be unary, {subgoals[0]} is not")
    order = {r: i for i, r in enumerate(ROLES)}
    ordered = tuple(sorted(preds.values(), key=lambda p: order[p.role]))
    return Signature(ordered, settings.get("max_body", DEFAULT_MAX_BODY), settings.get("max_vars", DEFAULT_MAX_VARS), path)


def constants_of(atoms) -> set:
    """Every constant argument (as :class:`Const`) of the given atoms, nested terms included."""
    out: set = set()
    stack = list(atoms)
    while stack:
        a = stack.pop()
        for t in a.args:
            if isinstance(t, Atom):
                stack.append(t)
            elif isinstance(t, Const):
                out.add(t)
    return out

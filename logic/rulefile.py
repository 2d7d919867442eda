"""Rule files in the contract (``docs/rule-files.md``): loading, checking against a signature, printing.

:func:`render` is the one function that turns clauses into rule-file text; every file hilp writes
goes through it, and ``parse -> render -> parse`` gives the same :class:`RuleFile`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Union

from . import limits
from .errors import InputError, Where
from .fileio import atomic_write_text, read_text
from .parse import parse_program
from .signature import CUR_ACT, DEL, EVENT, PROPERTY, SUBGOAL, Signature
from .terms import Atom, Clause, Literal, Var, as_atom

PRECONDITION, EFFECT = "precondition", "effect"
PARTS = (PRECONDITION, EFFECT)


@dataclass(frozen=True)
class RuleFile:
    """A domain model: precondition and effect clauses (plus verbatim scripts, when allowed)."""

    precondition: tuple = ()
    effect: tuple = ()
    scripts: tuple = field(default=(), compare=False)
    path: str = field(default="<rules>", compare=False)

    def part(self, name: str) -> tuple:
        if name == PRECONDITION:
            return self.precondition
        if name == EFFECT:
            return self.effect
        raise ValueError(f"unknown part {name!r}")

    def text(self, header: str = "") -> str:
        return render(self, header)


def load_rules(path: Union[str, Path], signature: Signature, *, allow_scripts: bool = False) -> RuleFile:
    path = Path(path)
    text = read_text(path, "rule file")
    return rules_from_text(text, signature, str(path), allow_scripts=allow_scripts)


def rules_from_text(text: str, signature: Signature, path: str = "<rules>", *, allow_scripts: bool = False) -> RuleFile:
    parsed = parse_program(text, path, allow_scripts=allow_scripts)
    for name, clauses in parsed.parts.items():
        if name not in PARTS:
            first = clauses[0]
            where = Where(path, first.line)
            if name == "base":
                raise InputError(where, f"rule outside '#program precondition.' or '#program effect.': {first}")
            raise InputError(where, f"unknown part '#program {name}.' (a rule file has 'precondition' and 'effect')")
    rules = RuleFile(
        tuple(parsed.parts.get(PRECONDITION, ())),
        tuple(parsed.parts.get(EFFECT, ())),
        tuple(parsed.scripts),
        path,
    )
    check_rules(rules, signature)
    return rules


def check_rules(rules: RuleFile, signature: Signature) -> None:
    """Every clause uses declared predicates in the places their roles allow, and is safe."""
    sub = signature.subgoal
    for part in PARTS:
        for c in rules.part(part):
            where = Where(rules.path, c.line or None)
            if part == PRECONDITION:
                if c.head.pred != sub.name or c.head.arity != sub.arity:
                    raise InputError(where, f"a precondition rule derives the subgoal {sub}, not {c.head}")
                allowed = (PROPERTY, EVENT)
            else:
                head = c.head
                if head.pred == DEL:
                    inner = as_atom(head.args[0]) if head.arity == 1 else None
                    if inner is None or signature.role_of(inner) != EVENT:
                        raise InputError(where, f"del/1 takes an event atom: only events can be deleted, not {head}")
                elif signature.role_of(head) != EVENT:
                    _check_declared(head, signature, where)
                    raise InputError(where, f"an effect rule derives an event or del(event), not {head}")
                allowed = (SUBGOAL, PROPERTY, EVENT)
            for lit in c.body:
                if not isinstance(lit, Literal):
                    continue
                a = lit.atom
                if a.pred == CUR_ACT and part == PRECONDITION:
                    if a.arity != 2:
                        raise InputError(where, f"cur_act takes 2 arguments: {a}")
                    continue
                _check_declared(a, signature, where)
                role = signature.role_of(a)
                if role not in allowed:
                    raise InputError(where, f"{a} ({role}) may not appear in the body of a {part} rule")
            if not c.is_safe():
                raise InputError(where, f"unsafe rule (a variable of the head, a 'not' or a comparison is bound by no positive literal): {c}")
            check_bounds(c, signature, where)


def check_bounds(c: Clause, signature: Signature, where: Where) -> None:
    """What keeps grounding a rule finite and small: flat arguments (a function term the signature
    does not declare could build ever larger terms), no ``_`` in the head, arguments of one variable
    agreeing with the signature's ``type/2`` facts, and the rule-size limits."""
    if any(v.name == "_" for v in _vars(c.head)):
        raise InputError(where, f"the anonymous variable _ in the head is unsafe: {c.head}")
    types: dict[str, tuple[str, Atom]] = {}
    atoms = [c.head] + list(c.body_atoms())
    for a in atoms:
        args = a.args
        if a.pred == DEL and a.arity == 1 and isinstance(a.args[0], Atom):
            a, args = a.args[0], a.args[0].args
        for i, t in enumerate(args):
            if isinstance(t, Atom):
                raise InputError(where, f"the function term {t} in {a} is not declared by the signature (function terms can make grounding infinite); arguments are variables and constants")
            p = signature.cur_act() if a.pred == CUR_ACT else signature.get(a.pred)
            if isinstance(t, Var) and t.name != "_" and p is not None and p.types and i < len(p.types):
                seen = types.setdefault(t.name, (p.types[i], a))
                if seen[0] != p.types[i]:
                    raise InputError(where, f"{t} is a {seen[0]} in {seen[1]} but a {p.types[i]} in {a} (type/2 in {signature.path})")
    limits.check("rule_body", len(c.body), where, "the number of body literals of this rule")
    limits.check("rule_vars", len(c.variables()), where, "the number of variables of this rule")


def _vars(a: Atom):
    for t in a.args:
        if isinstance(t, Var):
            yield t
        elif isinstance(t, Atom):
            yield from _vars(t)


def _check_declared(a: Atom, signature: Signature, where: Where) -> None:
    p = signature.get(a.pred)
    if a.pred == CUR_ACT:
        raise InputError(where, f"cur_act/2 is precondition input; it cannot appear here: {a}")
    if p is None:
        import difflib

        close = difflib.get_close_matches(a.pred, [q.name for q in signature.predicates], n=1)
        hint = f"; did you mean {close[0]}?" if close else ""
        raise InputError(where, f"unknown predicate {a.pred}/{a.arity} (not in {signature.path}){hint}")
    if p.arity != a.arity:
        raise InputError(where, f"{a} has {a.arity} arguments, but {p} is declared in {signature.path}")


def render(rules: RuleFile, header: str = "") -> str:
    """Canonical rule-file text: header comment, then the two parts, one clause per line."""
    out: list[str] = []
    for line in header.splitlines():
        out.append(f"% {line}" if line else "%")
    if out:
        out.append("")
    for s in rules.scripts:
        out.extend([s, ""])
    for part in PARTS:
        out.append(f"#program {part}.")
        out.extend(str(c) for c in rules.part(part))
        out.append("")
    return "\n".join(out)


def write_rules(path: Union[str, Path], rules: RuleFile, header: str = "") -> None:
    atomic_write_text(path, render(rules, header))


def clauses_text(clauses: Iterable[Clause]) -> str:
    return "\n".join(str(Clause(c.head, c.body)) for c in clauses)

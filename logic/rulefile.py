"""Rule files in the contract (``docs/rule-files.md``): loading, checking against a signature, printing.

:func:`render` is the one function that turns clauses into rule-file text; every file hilp writes
goes through it, and ``parse -> render -> parse`` gives the same :class:`RuleFile`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Optional, Union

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
    check_rules(rules, signature, text)
    return rules


def check_rules(rules: RuleFile, signature: Signature, text: Optional[str] = None) -> None:
    """Every clause uses declared predicates in the places their roles allow, and is safe. With the
    file's ``text``, an error about one atom names its column (the atom's first place in the clause)."""
    for part in PARTS:
        for c in rules.part(part):
            where = Where(rules.path, c.line or None)
            try:
                _check_clause(c, part, signature, where)
            except _AtomError as err:
                raise InputError(locate(text, err.where, err.atom.pred) if text else err.where, err.message) from None


class _AtomError(InputError):
    """An error about one atom of a clause, which :func:`check_rules` places at the atom's column."""

    def __init__(self, where: Where, message: str, atom: Atom):
        super().__init__(where, message)
        self.atom = atom


_NAME_CHAR = "A-Za-z0-9_'"


def locate(text: str, where: Where, name: str, span: int = 50) -> Where:
    """``where`` (a clause's line) with the column of the first ``name`` at or after it, outside
    comments, within ``span`` lines; ``where`` as it is when there is none."""
    import re

    if where.line is None:
        return where
    pattern = re.compile(rf"(?<![{_NAME_CHAR}]){re.escape(name)}(?![{_NAME_CHAR}])")
    lines = text.splitlines()
    for n in range(where.line - 1, min(len(lines), where.line - 1 + span)):
        m = pattern.search(lines[n].split("%", 1)[0])
        if m:
            return Where(where.path, n + 1, m.start() + 1)
    return where


def _check_clause(c: Clause, part: str, signature: Signature, where: Where) -> None:
    sub = signature.subgoal
    if part == PRECONDITION:
        if c.head.pred != sub.name or c.head.arity != sub.arity:
            raise _AtomError(where, f"a precondition rule derives the subgoal {sub}, not {c.head}", c.head)
        allowed = (PROPERTY, EVENT)
    else:
        head = c.head
        if head.pred == DEL:
            inner = as_atom(head.args[0]) if head.arity == 1 else None
            if inner is None or signature.role_of(inner) != EVENT:
                raise _AtomError(where, f"del/1 takes an event atom: only events can be deleted, not {head}", inner or head)
        elif signature.role_of(head) != EVENT:
            _check_declared(head, signature, where)
            raise _AtomError(where, f"an effect rule derives an event or del(event), not {head}", head)
        allowed = (SUBGOAL, PROPERTY, EVENT)
    for lit in c.body:
        if not isinstance(lit, Literal):
            continue
        a = lit.atom
        if a.pred == CUR_ACT and part == PRECONDITION:
            if a.arity != 2:
                raise _AtomError(where, f"cur_act takes 2 arguments: {a}", a)
            continue
        _check_declared(a, signature, where)
        role = signature.role_of(a)
        if role not in allowed:
            raise _AtomError(where, f"{a} ({role}) may not appear in the body of a {part} rule", a)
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
        raise _AtomError(where, f"cur_act/2 is precondition input; it cannot appear here: {a}", a)
    if p is None:
        import difflib

        close = difflib.get_close_matches(a.pred, [q.name for q in signature.predicates], n=1)
        hint = f"; did you mean {close[0]}?" if close else ""
        raise _AtomError(where, f"unknown predicate {a.pred}/{a.arity} (not in {signature.path}){hint}", a)
    if p.arity != a.arity:
        raise _AtomError(where, f"{a} has {a.arity} arguments, but {p} is declared in {signature.path}", a)


def render(rules: RuleFile, header: str = "", part_lines=None) -> str:
    """Canonical rule-file text: header comment, then the two parts, one clause per line (or the
    lines ``part_lines(part, clauses)`` gives for a part's clauses)."""
    out: list[str] = []
    for line in header.splitlines():
        out.append(f"% {line}" if line else "%")
    if out:
        out.append("")
    for s in rules.scripts:
        out.extend([s, ""])
    for part in PARTS:
        out.append(f"#program {part}.")
        clauses = rules.part(part)
        out.extend([str(c) for c in clauses] if part_lines is None else part_lines(part, clauses))
        out.append("")
    return "\n".join(out)


def write_rules(path: Union[str, Path], rules: RuleFile, header: str = "") -> None:
    atomic_write_text(path, render(rules, header))


def clauses_text(clauses: Iterable[Clause]) -> str:
    return "\n".join(str(Clause(c.head, c.body)) for c in clauses)


# -- comparing, and printing rules the way a start file wrote them --------------------------------
def clause_key(clause: Clause) -> str:
    """The text of ``clause`` with its variables renamed and its body ordered canonically: equal
    for two clauses exactly when one is the other renamed and reordered."""
    from .refinement import canonical

    return str(canonical(clause))


def compare_rules(a: RuleFile, b: RuleFile) -> dict:
    """``{part: (clauses only in a, clauses only in b, shared count)}``, clauses in file order,
    equal modulo variable names and body order (:func:`clause_key`)."""
    out = {}
    for part in PARTS:
        ka = {clause_key(c): c for c in a.part(part)}
        kb = {clause_key(c): c for c in b.part(part)}
        out[part] = ([c for k, c in ka.items() if k not in kb], [c for k, c in kb.items() if k not in ka], len(ka.keys() & kb.keys()))
    return out


def comment_block_above(lines: list, line: int) -> list:
    """The ``%`` comment lines directly above 1-based ``line`` (a contiguous block), verbatim."""
    i = line - 2
    while i >= 0 and lines[i].lstrip().startswith("%") and not lines[i].lstrip().startswith("%*"):
        i -= 1
    return lines[i + 1 : line - 1]


def source_blocks(text: str, path: str = "<rules>", *, allow_scripts: bool = False) -> dict:
    """``{part: [(clause key, lines), ...]}`` in file order: each clause of rule-file ``text`` as
    the file writes it — the comment lines directly above it, then its own lines (a blank line
    first where the file had one before them). A clause sharing a line with another statement is
    given as its rendered text, with its comments."""
    import clingo.ast as ast

    from .parse import parse_statements, rule_to_clause

    statements = parse_statements(text, path, allow_scripts=allow_scripts)
    lines = text.splitlines()
    touched: dict = {}
    for s in statements:
        if s.ast_type != getattr(ast.ASTType, "Comment", None):
            for n in range(s.location.begin.line, s.location.end.line + 1):
                touched[n] = touched.get(n, 0) + 1
    out: dict = {}
    part = "base"
    for s in statements:
        if s.ast_type == ast.ASTType.Program:
            part = s.name
        elif s.ast_type == ast.ASTType.Rule:
            c = rule_to_clause(s, path)
            begin, end = s.location.begin.line, s.location.end.line
            own = range(begin, end + 1)
            comments = comment_block_above(lines, begin)
            first = begin - len(comments)
            gap = [""] if first >= 2 and not lines[first - 2].strip() else []
            if all(touched.get(n, 0) == 1 for n in own):
                body = lines[begin - 1 : end]
            else:
                body = [str(Clause(c.head, c.body))]
            out.setdefault(part, []).append((clause_key(c), gap + comments + body))
    return out


def render_keeping(start_text: str, rules: RuleFile, header: str = "", path: str = "<rules>", *, allow_scripts: bool = False) -> str:
    """Rule-file text of ``rules`` that keeps what a person wrote in ``start_text``: each clause
    ``rules`` shares with it (modulo variable names and body order) is printed as the start file
    wrote it — its lines and the comments directly above them — in the start file's order; the
    clauses ``rules`` adds follow in each part, as :func:`render` prints them."""
    blocks = source_blocks(start_text, path, allow_scripts=allow_scripts)

    def part_lines(part: str, clauses) -> list:
        new = {clause_key(c): c for c in clauses}
        out: list[str] = []
        for key, lines in blocks.get(part, []):
            if new.pop(key, None) is not None:
                out.extend(lines[1:] if not out and lines and not lines[0] else lines)  # no blank line first
        return out + [str(c) for c in new.values()]

    return render(rules, header, part_lines)


SIGNATURE_HASH = "signature-sha256: "
"""How a rule file's header records the content hash of the signature it was written with
(beside ``signature: SPEC``); readers warn when the named signature no longer has it."""


def signature_hash(path: Union[str, Path]) -> str:
    import hashlib

    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def signature_header(spec: str, path: Union[str, Path]) -> str:
    """The two header lines (without ``%``) naming the signature ``spec`` and its content hash."""
    return f"signature: {spec}\n{SIGNATURE_HASH}{signature_hash(path)}\n"

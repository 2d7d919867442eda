"""Reading ASP text into hilp values with clingo's own parser (``clingo.ast``).

Only the constructs the rule-file contract gives a meaning are accepted: normal rules and facts
whose literals are atoms, ``not`` atoms and comparisons, in named ``#program`` parts. Anything else
(choice rules, aggregates, constraints, ``#const``, ``#show``) is refused with its file:line:column.
``#include`` is refused before clingo's parser sees the text, because the parser would open the
file; ``#script`` is refused unless the caller allows scripts.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Optional

import clingo
import clingo.ast as ast

from .errors import InputError, UnsafeInputError, Where
from .terms import Atom, Clause, Comparison, Const, Literal, Term, Var, as_atom

_OPS = {
    ast.ComparisonOperator.Equal: "=",
    ast.ComparisonOperator.NotEqual: "!=",
    ast.ComparisonOperator.LessThan: "<",
    ast.ComparisonOperator.LessEqual: "<=",
    ast.ComparisonOperator.GreaterThan: ">",
    ast.ComparisonOperator.GreaterEqual: ">=",
}

# clingo 5.8 reports comments as statements; older 5.x releases drop them.
_COMMENT = getattr(ast.ASTType, "Comment", None)


@dataclass
class ParsedText:
    """Clauses by ``#program`` part (in file order), plus the verbatim ``#script`` blocks if allowed."""

    parts: dict[str, list[Clause]] = field(default_factory=dict)
    scripts: list[str] = field(default_factory=list)


def _where(path: str, loc) -> Where:
    return Where(path, loc.begin.line, loc.begin.column)


def find_directive(text: str, directive: str) -> Optional[tuple[int, int]]:
    """(line, column) of ``directive`` (e.g. ``#include``) outside comments and strings, or None."""
    line, col, i, n = 1, 1, 0, len(text)
    while i < n:
        ch = text[i]
        if text.startswith("%*", i):
            end = text.find("*%", i + 2)
            end = n if end < 0 else end + 2
            chunk = text[i:end]
            line += chunk.count("\n")
            col = (len(chunk) - chunk.rfind("\n")) if "\n" in chunk else col + len(chunk)
            i = end
            continue
        if ch == "%":
            end = text.find("\n", i)
            i = n if end < 0 else end
            continue
        if ch == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            col += j + 1 - i
            i = j + 1
            continue
        if text.startswith(directive, i):
            return line, col
        if ch == "\n":
            line, col = line + 1, 1
        else:
            col += 1
        i += 1
    return None


def parse_statements(text: str, path: str, *, allow_scripts: bool = False) -> list[ast.AST]:
    """clingo's parse of ``text`` as a list of statements; syntax errors name path:line:col."""
    found = find_directive(text, "#include")
    if found and not allow_scripts:
        raise UnsafeInputError(Where(path, *found), "#include is refused: it reads other files (pass --allow-scripts to allow it)")
    messages: list[str] = []
    statements: list[ast.AST] = []
    try:
        ast.parse_string(text, statements.append, logger=lambda _code, msg: messages.append(msg), message_limit=1)
    except RuntimeError:
        raise _clingo_error(messages, path) from None
    return statements


def _clingo_error(messages: list[str], path: str) -> InputError:
    """clingo's first message (``<string>:L:C-C2: error: ...``) as an error at path:L:C."""
    if not messages:
        return InputError(path, "syntax error")
    head, _, rest = messages[0].strip().partition(": error: ")
    m = re.match(r"<string>:(\d+):(\d+)", head)
    where = Where(path, int(m.group(1)), int(m.group(2))) if m else Where(path)
    return InputError(where, " ".join(rest.split()) or messages[0].strip())


def parse_program(text: str, path: str = "<input>", *, allow_scripts: bool = False) -> ParsedText:
    """Parse rule-file text into clauses by part; refuses what the contract does not define."""
    result = ParsedText()
    current: list[Optional[str]] = ["base"]

    def on_statement(stm: ast.AST) -> None:
        kind = stm.ast_type
        if kind == _COMMENT:
            return
        if kind == ast.ASTType.Program:
            if stm.parameters:
                raise InputError(_where(path, stm.location), f"#program {stm.name} takes no parameters here")
            current[0] = stm.name
            return
        if kind == ast.ASTType.Script:
            if not allow_scripts:
                raise UnsafeInputError(_where(path, stm.location), "#script is refused: it would run code (pass --allow-scripts to allow it)")
            result.scripts.append(str(stm))
            return
        if kind == ast.ASTType.Rule:
            clause = rule_to_clause(stm, path)
            result.parts.setdefault(current[0], []).append(clause)
            return
        raise InputError(_where(path, stm.location), f"unsupported statement in a rule file: {stm}")

    for stm in parse_statements(text, path, allow_scripts=allow_scripts):
        on_statement(stm)
    return result


def rule_to_clause(rule: ast.AST, path: str) -> Clause:
    """One ``ast.Rule`` as a :class:`Clause`."""
    head = rule.head
    if head.ast_type != ast.ASTType.Literal or head.atom.ast_type != ast.ASTType.SymbolicAtom:
        what = "an integrity constraint" if head.ast_type == ast.ASTType.Literal else "a choice, aggregate or disjunctive head"
        raise InputError(_where(path, rule.location), f"{what} is not a transition rule: {rule}")
    if head.sign != ast.Sign.NoSign:
        raise InputError(_where(path, rule.location), f"a negated head is not a transition rule: {rule}")
    body = tuple(_body_item(item, path) for item in rule.body)
    return Clause(_atom(head.atom.symbol, path), body, line=rule.location.begin.line)


def _body_item(item: ast.AST, path: str):
    where = _where(path, item.location)
    if item.ast_type != ast.ASTType.Literal:
        raise InputError(where, f"unsupported body element: {item}")
    inner = item.atom
    if inner.ast_type == ast.ASTType.SymbolicAtom:
        if item.sign == ast.Sign.DoubleNegation:
            raise InputError(where, f"double negation is not supported: {item}")
        return Literal(_atom(inner.symbol, path), item.sign == ast.Sign.NoSign)
    if inner.ast_type == ast.ASTType.Comparison:
        if item.sign != ast.Sign.NoSign or len(inner.guards) != 1:
            raise InputError(where, f"only simple comparisons (X != Y) are supported: {item}")
        guard = inner.guards[0]
        return Comparison(_OPS[guard.comparison], _term(inner.term, path), _term(guard.term, path))
    raise InputError(where, f"unsupported body element: {item}")


def _atom(node: ast.AST, path: str) -> Atom:
    term = as_atom(_term(node, path))
    if term is None:
        raise InputError(_where(path, node.location), f"expected an atom, got {node}")
    return term


def _term(node: ast.AST, path: str) -> Term:
    kind = node.ast_type
    if kind == ast.ASTType.Variable:
        return Var(node.name)
    if kind == ast.ASTType.SymbolicTerm:
        sym = node.symbol
        if sym.type == clingo.SymbolType.Number:
            return Const(sym.number)
        if sym.type == clingo.SymbolType.String:
            return Const(sym.string, string=True)
        if sym.type == clingo.SymbolType.Function and not sym.arguments and not sym.negative and sym.name:
            return Const(sym.name)
        raise InputError(_where(path, node.location), f"unsupported term: {node}")
    if kind == ast.ASTType.Function:
        if node.external:
            raise InputError(_where(path, node.location), f"external functions (@f) are not supported: {node}")
        return Atom(node.name, tuple(_term(a, path) for a in node.arguments))
    if kind == ast.ASTType.UnaryOperation and node.operator_type == ast.UnaryOperator.Minus:
        inner = _term(node.argument, path)
        if isinstance(inner, Const) and isinstance(inner.value, int):
            return Const(-inner.value)
    raise InputError(_where(path, node.location), f"unsupported term (arithmetic, intervals and pools are not): {node}")


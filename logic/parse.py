"""Reading ASP text into hilp values with clingo's own parser (``clingo.ast``).

Only the constructs the rule-file contract gives a meaning are accepted: normal rules and facts
whose literals are atoms, ``not`` atoms and comparisons, in named ``#program`` parts. Anything else
(choice rules, aggregates, constraints, ``#const``, ``#show``) is refused with its file:line:column.
``#include`` is refused before clingo's parser sees the text, because the parser would open the
file; ``#script`` is refused unless the caller allows scripts.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from typing import Callable, Optional

import clingo
import clingo.ast as ast

from . import limits
from .errors import HilpError, InputError, UnsafeInputError, Where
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


# clingo's lexical rules (libgringo's nongroundlexer): the scanner below follows them so that
# what it sees as code, comment or string is what clingo's lexer sees.
_BLOCK = re.compile(r"\*%|%\*|%")  # inside %* ... *%: close, open a nested one, or a line comment
_STRING = re.compile(r'"(?:[^\\"\n]|\\"|\\\\|\\n)*"')
_KEYWORD = re.compile(r"#[A-Za-z0-9_]*")
_NAME = re.compile(r"[_']*[A-Za-z]['A-Za-z0-9_]*")
_NUMBER = re.compile(r"0x[0-9A-Fa-f]+|0o[1-7]+|0b[01]+|0|[1-9][0-9]*")
_PLAIN = re.compile(r"[a-z][A-Za-z0-9_]*(?:\([a-z0-9_, -]*\))?\Z")  # a log atom needing no scan


def _place(text: str, i: int, path: str) -> Where:
    line = text.count("\n", 0, i) + 1
    return Where(path, line, i - (text.rfind("\n", 0, i) + 1) + 1)


def _end_of_line(text: str, i: int) -> int:
    end = text.find("\n", i)
    return len(text) if end < 0 else end


def _skip_block_comment(text: str, i: int) -> int:
    """The index just after the ``%* ... *%`` comment opening at ``i``; clingo nests them."""
    depth, j = 1, i + 2
    while depth:
        m = _BLOCK.search(text, j)
        if m is None:
            return len(text)  # unterminated: clingo reports it at the end of the input
        token = m.group()
        if token == "*%":
            depth -= 1
            j = m.end()
        elif token == "%*":
            depth += 1
            j = m.end()
        else:
            j = _end_of_line(text, m.end())
    return j


def scan(text: str, path: str, *, allow_scripts: bool = False) -> None:
    """Refuse, before clingo sees ``text``, what it must not see: ``#include`` and ``#script``
    (unless allowed), NUL bytes, a byte-order mark, non-ASCII outside comments and strings,
    numbers outside clingo's 32-bit range and nesting deeper than the ``depth`` limit.

    The scanner reads comments (``%`` to the end of the line, ``#!`` likewise, ``%* *%`` nested),
    strings and names by clingo's own lexical rules; errors name path:line:column.
    """
    bad = text.find("\0")
    if bad >= 0:
        raise InputError(_place(text, bad, path), "a NUL byte (this is not a text file)")
    if text.startswith("\ufeff"):
        raise InputError(Where(path, 1, 1), "a byte-order mark (U+FEFF): save the file as UTF-8 without one")
    max_depth = limits.current().depth
    depth, i, n = 0, 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "%":
            i = _skip_block_comment(text, i) if text.startswith("%*", i) else _end_of_line(text, i)
        elif ch == '"':
            m = _STRING.match(text, i)
            i = m.end() if m else i + 1  # a lone quote is a lexical error clingo reports
        elif ch == "#":
            if text.startswith("#!", i):
                i = _end_of_line(text, i)
                continue
            word = _KEYWORD.match(text, i).group()
            if word in ("#include", "#script") and not allow_scripts:
                what = "it reads other files" if word == "#include" else "it would run code"
                raise UnsafeInputError(_place(text, i, path), f"{word} is refused: {what} (pass --allow-scripts to allow it)")
            if word == "#script":
                end = text.find("#end", i)
                i = n if end < 0 else end + 4
            else:
                i += len(word)
        elif ch.isascii() and ch.isalpha() or ch in "_'":
            m = _NAME.match(text, i)
            i = m.end() if m else i + 1
        elif "0" <= ch <= "9":
            m = _NUMBER.match(text, i)
            token = m.group()
            value = int(token[2:], {"x": 16, "o": 8, "b": 2}[token[1]]) if len(token) > 1 and token[1] in "xob" else int(token)
            if value > limits.INT_MAX:
                raise InputError(_place(text, i, path), f"the number {token} is outside clingo's range [{limits.INT_MIN}, {limits.INT_MAX}]")
            i = m.end()
        elif ch in "([{":
            depth += 1
            if depth > max_depth:
                limits.check("depth", depth, _place(text, i, path), "the nesting of parentheses")
            i += 1
        elif ch in ")]}":
            depth = max(0, depth - 1)
            i += 1
        elif not ch.isascii():
            raise InputError(_place(text, i, path), f"non-ASCII character {ch!r} outside a comment or string")
        else:
            i += 1


@functools.lru_cache(maxsize=1 << 16)
def _scan_atom_text(text: str, depth: int) -> Optional[InputError]:  # depth: the limit scan applies, part of the key
    try:
        scan(text, "")
    except InputError as err:
        return err
    return None


def check_atom_text(text: str, where: Where | str) -> None:
    """:func:`scan` for one atom (a log atom, ``--subgoal``), cached: logs repeat their atoms."""
    if len(text) < 200 and _PLAIN.match(text) and not re.search(r"\d{10}", text):
        return
    err = _scan_atom_text(text, limits.current().depth)
    if err is not None:
        w = where if isinstance(where, Where) else Where(where)
        raise InputError(w, f"in atom {text[:80]!r}: {err.message}" + (f" (column {err.where.column})" if err.where.column else ""))


def parse_statements(text: str, path: str, *, allow_scripts: bool = False, on_statement: Optional[Callable[[ast.AST], None]] = None) -> list[ast.AST]:
    """clingo's parse of ``text`` as a list of statements (or, with ``on_statement``, each handed
    to it as clingo reads it, so that a refusal stops the parse there); syntax errors name path:line:col.

    :func:`scan` runs first, so clingo never opens an ``#include``d file unless scripts are
    allowed; as a second guard, a statement whose location is not the text itself is refused.
    More statements than the ``statements`` limit stop the parse.
    """
    scan(text, path, allow_scripts=allow_scripts)
    messages: list[str] = []
    statements: list[ast.AST] = []
    cap = limits.current().statements
    count = [0]

    refused: list[HilpError] = []

    def take(stm: ast.AST) -> None:
        try:
            check(stm)
        except HilpError as err:  # clingo re-raises a callback's error as type(err)(err): carry ours past it
            refused.append(err)
            raise _Stop() from None

    def check(stm: ast.AST) -> None:
        if not allow_scripts and stm.location.begin.filename != "<string>":
            raise UnsafeInputError(Where(path), f"a statement read from {stm.location.begin.filename}: #include is refused (pass --allow-scripts to allow it)")
        count[0] += stm.ast_type != _COMMENT
        if count[0] > cap:
            limits.check("statements", count[0], _where(path, stm.location), "the number of statements", at_least=True)
        (on_statement or statements.append)(stm)

    try:
        ast.parse_string(text, take, logger=lambda _code, msg: messages.append(msg), message_limit=1)
    except _Stop:
        raise refused[0] from None
    except RuntimeError:
        raise _clingo_error(messages, path, text) from None
    return statements


class _Stop(Exception):
    """Ends clingo's parse from inside the statement callback."""


def _clingo_error(messages: list[str], path: str, text: str = "") -> InputError:
    """clingo's first message (``<string>:L:C-C2: error: ...``) as an error at path:L:C; an
    unexpected token that starts a line after a line ending without a period is reported as the
    missing period, at the end of that line."""
    if not messages:
        return InputError(path, "syntax error")
    head, _, rest = messages[0].strip().partition(": error: ")
    m = re.match(r"<string>:(\d+):(\d+)", head)
    where = Where(path, int(m.group(1)), int(m.group(2))) if m else Where(path)
    message = " ".join(rest.split()) or messages[0].strip()
    if message.startswith("syntax error, unexpected") and where.column is not None:
        end = _line_without_period(text, where)
        if end is not None:
            return InputError(Where(path, *end), f"syntax error: missing '.' at the end of this rule (clingo: {message} at {where.line}:{where.column})")
    return InputError(where, message)


def _line_without_period(text: str, where: Where) -> Optional[tuple]:
    """(line, column just after its last code character) of the code line before ``where``, when
    that line is an earlier one and does not end with a period; None otherwise."""
    lines = text.splitlines()
    if not 1 <= where.line <= len(lines):
        return None
    before = lines[: where.line - 1] + [lines[where.line - 1][: where.column - 1]]
    for n in range(len(before) - 1, -1, -1):
        code = before[n].split("%", 1)[0].rstrip()
        if code:
            if n + 1 == where.line or code.endswith("."):
                return None
            return n + 1, len(code) + 1
    return None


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
        if kind in (ast.ASTType.ShowSignature, ast.ASTType.ShowTerm):
            return  # for clingo's own output when a person runs the file; no part of hilp's reading
        if kind == ast.ASTType.Rule:
            clause = rule_to_clause(stm, path)
            result.parts.setdefault(current[0], []).append(clause)
            return
        raise InputError(_where(path, stm.location), f"unsupported statement in a rule file: {stm}")

    parse_statements(text, path, allow_scripts=allow_scripts, on_statement=on_statement)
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


"""The one place where hilp calls clingo's solving API (``clingo.Control``) and reads its symbols.

Parsing rule files with ``clingo.ast`` lives in :mod:`hilp.logic.parse`; everything that grounds
and solves goes through :func:`solve`. Symbols are copied out of the model inside the callback.
"""

from __future__ import annotations

import functools
import logging
from typing import Iterable, Sequence

import clingo

from .errors import InputError, Where
from .terms import Atom, Const, Term

log = logging.getLogger(__name__)


def symbol_to_atom(sym: clingo.Symbol) -> Atom:
    """A function symbol as a hilp atom (a model's atom, a parsed log atom)."""
    return Atom(sym.name, tuple(symbol_to_term(a) for a in sym.arguments))


def symbol_to_term(sym: clingo.Symbol) -> Term:
    """A clingo symbol in argument position: a zero-arity name is a :class:`Const`."""
    t = sym.type
    if t == clingo.SymbolType.Number:
        return Const(sym.number)
    if t == clingo.SymbolType.String:
        return Const(sym.string, string=True)
    if t == clingo.SymbolType.Function and not sym.negative:
        if not sym.arguments and sym.name:
            return Const(sym.name)
        return symbol_to_atom(sym)
    raise ValueError(f"unsupported clingo symbol {sym}")  # #inf / #sup never occur in our programs


def parse_atom(text: str, where: Where | str = "<input>") -> Atom:
    """A ground atom from any spelling clingo's term parser accepts (``edge(1, 2, a)``).

    Successful parses are cached by text: logs repeat the same atoms on every line.
    """
    found = _parsed(text)
    return found if found is not None else _parse_atom(text, where)


@functools.lru_cache(maxsize=1 << 16)
def _parsed(text: str):
    try:
        return _parse_atom(text, "<input>")
    except InputError:
        return None


def _parse_atom(text: str, where: Where | str) -> Atom:
    messages: list[str] = []
    try:
        sym = clingo.parse_term(text.strip(), logger=lambda _code, msg: messages.append(msg))
    except (RuntimeError, TypeError):
        detail = messages[0].split("error:", 1)[-1].strip() if messages else "cannot parse"
        raise InputError(where, f"not a ground atom: {text!r} ({detail})") from None
    if sym.type != clingo.SymbolType.Function or not sym.name or sym.negative:
        raise InputError(where, f"not an atom: {text!r}")
    return symbol_to_atom(sym)


class _Logger:
    """Collects clingo's warnings and errors so that they can be reported with our file names."""

    def __init__(self) -> None:
        self.errors: list[str] = []

    def __call__(self, code: clingo.MessageCode, message: str) -> None:
        if "error" in message:
            self.errors.append(message.strip())
        else:
            log.debug("clingo: %s", message.strip())


def solve(
    sources: Sequence[tuple[str, str]],
    parts: Iterable[str],
    *,
    origin: str = "<program>",
    shown: bool = False,
    scripts: bool = False,
    none_if_unsat: bool = False,
):
    """Ground ``parts`` of the program made of ``sources`` (``(part, text)`` pairs); the first model.

    The programs hilp simulates with are stratified, so there is exactly one answer set; planning
    programs have many, and the first found (deterministic for a given program) is returned. An
    unsatisfiable program yields ``[]``, or None with ``none_if_unsat``. With ``shown``, only the
    atoms and terms the program's ``#show`` statements select. ``scripts`` enables clingo's Python
    scripting: only for rule files the user allowed to run code.
    """
    if scripts:
        _enable_python()
    logger = _Logger()
    ctl = clingo.Control(["--warn=none"], logger=logger, message_limit=5)
    try:
        for part, text in sources:
            ctl.add(part, [], text)
        ctl.ground([(p, []) for p in parts])
    except RuntimeError as err:
        detail = "; ".join(logger.errors) or str(err).split("error:", 1)[-1].strip() or "clingo could not ground the program"
        raise InputError(origin, detail) from None
    symbols: list[clingo.Symbol] = []
    found = []

    def on_model(model: clingo.Model) -> bool:
        symbols.extend(model.symbols(shown=True) if shown else model.symbols(atoms=True))
        found.append(True)
        return False  # the first model is the answer

    ctl.solve(on_model=on_model)
    if none_if_unsat and not found:
        return None
    return symbols


def solve_atoms(sources: Sequence[tuple[str, str]], parts: Iterable[str], **kwargs) -> list[Atom]:
    """:func:`solve`, with the model's atoms as hilp values."""
    return [symbol_to_atom(s) for s in solve(sources, parts, **kwargs)]


_python_enabled = False


def _enable_python() -> None:
    global _python_enabled
    if not _python_enabled:
        import clingo.script

        clingo.script.enable_python()
        _python_enabled = True

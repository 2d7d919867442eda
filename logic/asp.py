"""The one place where hilp calls clingo's solving API (``clingo.Control``) and reads its symbols.

Parsing rule files with ``clingo.ast`` lives in :mod:`hilp.logic.parse`; everything that grounds
and solves goes through :func:`solve` (or :func:`solve_arguments`, which reads a large model's
symbols as clingo's own values). Symbols are copied out of the model inside the callback.
"""

from __future__ import annotations

import functools
import logging
from typing import Iterable, Sequence

import clingo

try:  # clingo's C API through its cffi module: a model's symbols read without a Python object each
    from clingo._internal import _ffi, _lib
    from clingo.symbol import Symbol as _Symbol
except ImportError:  # pragma: no cover - every clingo 5.7/5.8 wheel has them; the public path is tested
    _ffi = _lib = _Symbol = None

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
    ctl = _grounded(sources, parts, origin, scripts)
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


def _grounded(sources: Sequence[tuple[str, str]], parts: Iterable[str], origin: str, scripts: bool = False) -> clingo.Control:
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
    return ctl


def solve_arguments(sources: Sequence[tuple[str, str]], parts: Iterable[str], arity: int, *, origin: str = "<program>", fast: bool = True) -> list[list]:
    """Ground and solve like :func:`solve`; the arguments of the first model's shown symbols, as
    ``arity`` columns of *handles* (column ``k``, row ``i``: argument ``k`` of shown symbol ``i``).

    Every shown symbol must be a function of ``arity`` arguments. A handle is clingo's own value of
    the symbol (an int, read through clingo's C API: a large model costs no Python object per
    symbol) or, with ``fast`` off or where that API is missing, a ``clingo.Symbol``;
    :func:`handle_number` and :func:`handle_atom` read either. Equal symbols have equal handles.
    An unsatisfiable program gives empty columns.
    """
    return _read_arguments(_grounded(sources, parts, origin), arity, fast)


class Session:
    """A multi-shot clingo control: a base program grounded once, then queries, each a new
    program part grounded over what is there and solved once (:meth:`query`).

    A query's rules carry the external ``hilp_q<k>``, set true for its solve and released after
    it, so a query derives nothing in any later one; its head predicates must be new to the
    session (clingo refuses an atom defined in an earlier step). Released rules still hold a
    little of clingo's memory, so an owner starts a new session after some queries.
    """

    def __init__(self, base: str, origin: str = "<program>"):
        self.origin = origin
        self.queries = 0
        self._adds = 0
        self._logger = _Logger()
        self._ctl = clingo.Control(["--warn=none"], logger=self._logger, message_limit=5)
        self.add(base)

    def add(self, text: str) -> None:
        """Ground more base facts or rules (seen by every later query)."""
        self._adds += 1
        self._ground(f"hilp_b{self._adds}", text)

    def external(self) -> str:
        """The name of the external the next query's rule bodies must hold."""
        return f"hilp_q{self.queries}"

    def query(self, text: str, arity: int, fast: bool = True) -> list[list]:
        """Ground ``text`` (rules whose bodies hold :meth:`external`) and read the shown symbols of
        the model as :func:`solve_arguments` does; the query's rules are released after it."""
        on = clingo.Function(self.external())
        self.queries += 1
        self._ground(f"hilp_p{self.queries}", f"#external {on}.\n{text}")
        self._ctl.assign_external(on, True)
        try:
            return _read_arguments(self._ctl, arity, fast)
        finally:
            self._ctl.release_external(on)

    def _ground(self, part: str, text: str) -> None:
        try:
            self._ctl.add(part, [], text)
            self._ctl.ground([(part, [])])
        except RuntimeError as err:
            detail = "; ".join(self._logger.errors) or str(err).split("error:", 1)[-1].strip() or "clingo could not ground the program"
            raise InputError(self.origin, detail) from None


def _read_arguments(ctl: clingo.Control, arity: int, fast: bool) -> list[list]:
    columns: list[list] = [[] for _ in range(arity)]

    def read_public(model: clingo.Model) -> bool:
        for sym in model.symbols(shown=True):
            args = sym.arguments
            if len(args) != arity:
                raise ValueError(f"shown symbol {sym} has not {arity} arguments")
            for col, a in zip(columns, args):
                col.append(a)
        return False

    def read_fast(model: clingo.Model) -> bool:
        rep, shown = model._rep, _lib.clingo_show_type_shown
        size = _ffi.new("size_t*")
        _check(_lib.clingo_model_symbols_size(rep, shown, size))
        n = size[0]
        symbols = _ffi.new("clingo_symbol_t[]", max(n, 1))
        _check(_lib.clingo_model_symbols(rep, shown, symbols, n))
        args, count, arguments = _ffi.new("clingo_symbol_t**"), _ffi.new("size_t*"), _lib.clingo_symbol_arguments
        appends = [col.append for col in columns]
        for i in range(n):
            _check(arguments(symbols[i], args, count))
            if count[0] != arity:
                raise ValueError(f"shown symbol {_Symbol(symbols[i])} has not {arity} arguments")
            row = args[0]
            for k, append in enumerate(appends):
                append(row[k])
        return False

    ctl.solve(on_model=read_fast if fast and _lib is not None else read_public)
    return columns


def _check(ok: bool) -> None:
    if not ok:
        raise RuntimeError(_ffi.string(_lib.clingo_error_message()).decode() if _lib.clingo_error_message() else "clingo error")


def handle_number(h) -> int:
    """The integer a handle of :func:`solve_arguments` stands for."""
    if isinstance(h, int):
        p = _ffi.new("int*")
        _check(_lib.clingo_symbol_number(h, p))
        return p[0]
    return h.number


def handle_atom(h) -> Atom:
    """The hilp atom a handle of :func:`solve_arguments` stands for."""
    return symbol_to_atom(_Symbol(h) if isinstance(h, int) else h)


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

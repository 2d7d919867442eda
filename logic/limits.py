"""Bounds on what one run of hilp may take from its inputs: one mechanism, one set of names.

Inputs come from other people (docs/untrusted-input.md). Each bound has a default that no honest
input meets; a run that meets one stops with :class:`LimitError`, which names the bound and the flag
that raises it (``--limit NAME=N`` on every command). The bounds are process-wide: the command line
sets them once (:func:`configure`), library code reads them with :func:`current`.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, fields, replace
from typing import Iterable, Iterator

from .errors import HilpError, LimitError, Where

INT_MIN, INT_MAX = -(2**31), 2**31 - 1  # clingo's numbers are 32-bit; larger ones would wrap


@dataclass(frozen=True)
class Limits:
    """Every bound, with its default; the field comments are the ``--limit`` help."""

    max_body: int = 6  # most body literals a signature's max_body may ask for
    max_vars: int = 6  # most variables a signature's max_vars may ask for
    rule_vars: int = 8  # most distinct variables in one rule of a loaded rule file
    rule_body: int = 10  # most body literals in one rule of a loaded rule file
    horizon: int = 100  # most steps `hilp plan --horizon` may search
    depth: int = 64  # deepest nesting of parentheses in any ASP text or atom
    text_bytes: int = 16 * 2**20  # largest rule file, signature, facts file, map, layout or checkpoint.json
    statements: int = 50_000  # most statements in one rule file, signature or facts text
    line_bytes: int = 2**20  # longest line of a transition log
    atoms: int = 100_000  # most atoms in one state of a log or a --state
    memory_mb: int = 8192  # address space of a command that grounds, in MiB (0: no limit)
    seconds: int = 900  # wall-clock time of a command that grounds (0: no limit)
    search_clauses: int = 200_000  # most candidate clauses `hilp induce` grounds for one target's widened search


_current = Limits()
NAMES = tuple(f.name for f in fields(Limits))


def current() -> Limits:
    return _current


def configure(limits: Limits) -> None:
    global _current
    _current = limits


@contextmanager
def configured(**changes: int) -> Iterator[Limits]:
    """The bounds with ``changes`` for the duration of a block (tests use this)."""
    old = _current
    configure(replace(old, **changes))
    try:
        yield _current
    finally:
        configure(old)


def from_flags(specs: Iterable[str], base: Limits = Limits()) -> Limits:
    """``--limit NAME=N`` values applied to ``base``; unknown names and bad numbers are errors."""
    changes: dict[str, int] = {}
    for spec in specs:
        name, sep, value = spec.partition("=")
        name = name.strip().replace("-", "_")
        if not sep or name not in NAMES:
            raise HilpError(f"--limit takes NAME=N with NAME one of {', '.join(NAMES)}, got {spec!r}")
        try:
            number = int(value)
        except ValueError:
            raise HilpError(f"--limit {name} takes a whole number, got {value!r}") from None
        if number < 0 or number > 2**62:
            raise HilpError(f"--limit {name} takes a number in [0, 2**62], got {value!r}")
        changes[name] = number
    return replace(base, **changes)


def check(name: str, value: int, where: Where | str, what: str, *, at_least: bool = False) -> None:
    """An error if ``value`` exceeds the bound ``name``; ``what`` says what was measured, and
    ``at_least`` that ``value`` is only a lower bound (reading stopped there)."""
    bound = getattr(_current, name)
    if value > bound:
        measured = f"{what} is at least {value}" if at_least else f"{what} is {value}"
        raise LimitError(where, f"{measured}, over the limit {name}={bound} (raise it with --limit {name}={'N' if at_least else value})")

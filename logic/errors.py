"""The project's own exceptions: a user mistake names its place (file:line:column) and what is wrong."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional


class HilpError(Exception):
    """A user-facing error; the CLI prints ``str(err)`` as one line and exits with code 2."""


@dataclass
class Where:
    """A place in an input file; unknown parts are left out when printed."""

    path: str = "<input>"
    line: Optional[int] = None
    column: Optional[int] = None

    def __str__(self) -> str:
        text = str(self.path)
        if self.line is not None:
            text += f":{self.line}"
            if self.column is not None:
                text += f":{self.column}"
        return text


class InputError(HilpError):
    """Malformed input: a rule file, signature, log line, map or layout."""

    def __init__(self, where: Where | str, message: str):
        self.where = where if isinstance(where, Where) else Where(where)
        self.message = message
        super().__init__(f"{self.where}: {message}")


class UnsafeInputError(InputError):
    """A rule file asks clingo to run code (``#script``) or read files (``#include``)."""


class LimitError(InputError):
    """An input asks for more than a bound of :mod:`hilp.logic.limits` allows; the message names the bound."""


class OutputError(HilpError):
    """An output path cannot be written safely (it is an input, a link, a folder, not writable...)."""

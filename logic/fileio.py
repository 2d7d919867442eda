"""Writing files so that a crash or an error never leaves a half-written one behind."""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, TextIO, Union

from . import limits
from .errors import InputError, Where


@contextmanager
def atomic_open(path: Union[str, Path], mode: str = "w") -> Iterator[TextIO]:
    """Open a temporary file beside ``path``; rename it into place only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    binary = "b" in mode
    try:
        with os.fdopen(fd, mode, **({} if binary else {"encoding": "utf-8", "newline": "\n"})) as handle:
            yield handle
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_text(path: Union[str, Path], text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_open(path) as handle:
        handle.write(text)


def decode(data: bytes, path: str, first_line: int = 1) -> str:
    """``data`` as UTF-8; invalid bytes are an error naming path:line:column."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        before = data[: err.start]
        line = first_line + before.count(b"\n")
        column = err.start - (before.rfind(b"\n") + 1) + 1
        raise InputError(Where(path, line, column), f"not UTF-8 text (byte 0x{data[err.start]:02x})") from None


def read_text(path: Union[str, Path], what: str) -> str:
    """A whole text input (rule file, signature, facts, map, layout), at most ``text_bytes`` long."""
    path = Path(path)
    cap = limits.current().text_bytes
    try:
        with path.open("rb") as handle:
            data = handle.read(cap + 1)
    except OSError as err:
        raise InputError(str(path), f"cannot read {what}: {err.strerror}") from None
    if len(data) > cap:
        limits.check("text_bytes", len(data), str(path), f"the size of this {what} in bytes (at least)")
    return decode(data, str(path))

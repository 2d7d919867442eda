"""Writing files so that a crash or an error never leaves a half-written one behind."""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterable, Iterator, TextIO, Union

from . import limits
from .errors import InputError, OutputError, Where


@contextmanager
def atomic_open(path: Union[str, Path], mode: str = "w") -> Iterator[TextIO]:
    """Open a temporary file beside ``path``; rename it into place only if the block succeeds."""
    path = Path(path)
    _refuse_special(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    binary = "b" in mode
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; a file hilp writes gets the usual mode
        with os.fdopen(fd, mode, **({} if binary else {"encoding": "utf-8", "newline": "\n"})) as handle:
            yield handle
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _refuse_special(path: Path) -> None:
    """A link or a file that is not regular (a folder, a FIFO, a device) is never replaced."""
    if path.is_symlink():
        raise OutputError(f"{path}: is a symbolic link; hilp does not write through links (name the file itself)")
    if path.exists() and not path.is_file():
        kind = "a folder" if path.is_dir() else "not a regular file"
        raise OutputError(f"{path}: is {kind}; hilp writes only regular files")


def check_output(path: Union[str, Path], inputs: Iterable[Union[str, Path, None]] = ()) -> Path:
    """Everything that would stop writing ``path`` later, found before the work starts: it is one
    of the ``inputs`` (after resolving links and ``..``), a link, a folder or other non-regular
    file, a name too long, under a file, or in a folder hilp may not write."""
    path = Path(path)
    if not path.name or path.name in (".", ".."):
        raise OutputError(f"{path}: names a folder; give a file name")
    if len(os.fsencode(path.name)) > _name_max(path.parent):
        raise OutputError(f"{path}: the file name is {len(os.fsencode(path.name))} bytes long; the file system allows {_name_max(path.parent)}")
    _refuse_special(path)
    target = path.resolve()
    for given in inputs:
        if given is None:
            continue
        source = Path(given)
        if source.resolve() == target or (path.exists() and source.exists() and os.path.samefile(source, path)):
            raise OutputError(f"{path}: is also an input ({given}); hilp never writes over what it reads")
    _check_folder(path.parent)
    return path


def check_output_folder(folder: Union[str, Path]) -> Path:
    """A folder hilp will create or write into: not a file, not under a file, writable."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: is a file, not a folder")
    _check_folder(folder)
    return folder


def _check_folder(folder: Path) -> None:
    here = folder if str(folder) else Path(".")
    while not here.exists():
        if here.is_symlink():
            raise OutputError(f"{here}: is a broken symbolic link")
        if here.parent == here:
            break
        here = here.parent
    if not here.is_dir():
        raise OutputError(f"{folder}: lies under {here}, which is a file, not a folder")
    if not os.access(here, os.W_OK | os.X_OK):
        raise OutputError(f"{folder}: hilp may not write in {here} (read-only or no permission)")


def _name_max(folder: Path) -> int:
    here = folder if str(folder) else Path(".")
    while not here.exists() and here.parent != here:
        here = here.parent
    try:
        return os.pathconf(here, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        return 255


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


def read_text(path: Union[str, Path], what: str, bound: str = "text_bytes") -> str:
    """A whole text input (rule file, signature, facts, map, layout), at most ``bound`` bytes long."""
    path = Path(path)
    cap = getattr(limits.current(), bound)
    try:
        with path.open("rb") as handle:
            data = handle.read(cap + 1)
    except OSError as err:
        raise InputError(str(path), f"cannot read {what}: {err.strerror}") from None
    if len(data) > cap:
        limits.check(bound, len(data), str(path), f"the size of this {what} in bytes", at_least=True)
    return decode(data, str(path))

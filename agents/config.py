"""Settings dataclasses as command-line options: a field's trailing ``# comment`` is its ``--help``.

CleanRL's scripts keep one dataclass of settings whose field comments document them; here every
component has its own frozen dataclass (:class:`~hilp.agents.options.OptionConfig`, ...), and
:func:`add_config_arguments` turns one into an argparse group, reading the comments from the
class's source with :mod:`ast` (no second copy of the documentation to drift).
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import textwrap
from functools import lru_cache


@lru_cache(maxsize=None)
def field_comments(cls) -> dict:
    """``{field: comment}`` for the fields of a dataclass whose line ends in ``# comment``; a
    field a subclass redeclares without a comment keeps its base class's."""
    out = {}
    for base in reversed(cls.__mro__[1:]):
        if dataclasses.is_dataclass(base):
            out.update(field_comments(base))
    try:
        source = textwrap.dedent(inspect.getsource(cls))
    except (OSError, TypeError):
        return out
    lines = source.splitlines()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            line = lines[node.lineno - 1]
            if "#" in line:
                out[node.target.id] = line.split("#", 1)[1].strip()
    return out


def scalar_fields(cls) -> list:
    return [f for f in dataclasses.fields(cls) if f.type in ("int", "float", "str", "bool", int, float, str, bool)]


def nested_fields(cls) -> list:
    """Fields holding another settings dataclass (``ppo: PPOConfig = field(default_factory=PPOConfig)``)."""
    return [f for f in dataclasses.fields(cls) if f.default_factory is not dataclasses.MISSING and dataclasses.is_dataclass(f.default_factory)]


def add_config_arguments(parser: argparse.ArgumentParser, cls, prefix: str = "", title: str = "") -> None:
    """One ``--prefix-field`` option per scalar field of ``cls``, defaulting to None (= the dataclass
    default); a nested settings dataclass adds a group of its own, ``--prefix-field-subfield``,
    titled by the nested field's comment."""
    group = parser.add_argument_group(title or cls.__name__)
    comments = field_comments(cls)
    for f in scalar_fields(cls):
        kind = {"int": int, "float": float, "str": str, "bool": bool}.get(f.type, f.type) if isinstance(f.type, str) else f.type
        flag = "--" + (prefix + "-" if prefix else "") + f.name.replace("_", "-")
        help_text = f"{comments.get(f.name, f.name)} (default {f.default})"
        if kind is bool:
            group.add_argument(flag, dest=_dest(prefix, f.name), type=_boolean, default=None, metavar="BOOL", help=help_text)
        else:
            group.add_argument(flag, dest=_dest(prefix, f.name), type=kind, default=None, metavar=f.name.upper().split("_")[0], help=help_text)
    for f in nested_fields(cls):
        add_config_arguments(parser, f.default_factory, _join(prefix, f.name), comments.get(f.name, f"{title}: {f.name}"))


def _boolean(text: str) -> bool:
    low = text.lower()
    if low in ("1", "true", "yes", "on"):
        return True
    if low in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")


def _join(prefix: str, name: str) -> str:
    return (prefix + "-" if prefix else "") + name.replace("_", "-")


def _dest(prefix: str, name: str) -> str:
    return f"cfg_{prefix.replace('-', '_')}_{name}" if prefix else f"cfg__{name}"


def config_from_arguments(args: argparse.Namespace, cls, prefix: str = "", **nested):
    """An instance of ``cls`` with the options given on the command line, the defaults elsewhere;
    nested settings dataclasses not passed in ``nested`` are read the same way."""
    values = {}
    for f in scalar_fields(cls):
        v = getattr(args, _dest(prefix, f.name), None)
        if v is not None:
            values[f.name] = v
    for f in nested_fields(cls):
        if f.name not in nested:
            values[f.name] = config_from_arguments(args, f.default_factory, _join(prefix, f.name))
    return cls(**values, **nested)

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
    """``{field: comment}`` for the fields of a dataclass whose line ends in ``# comment``."""
    try:
        source = textwrap.dedent(inspect.getsource(cls))
    except (OSError, TypeError):
        return {}
    lines = source.splitlines()
    out = {}
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            line = lines[node.lineno - 1]
            if "#" in line:
                out[node.target.id] = line.split("#", 1)[1].strip()
    return out


def scalar_fields(cls) -> list:
    return [f for f in dataclasses.fields(cls) if f.type in ("int", "float", "str", "bool", int, float, str, bool)]


def add_config_arguments(parser: argparse.ArgumentParser, cls, prefix: str = "", title: str = "") -> None:
    """One ``--prefix-field`` option per scalar field of ``cls``, defaulting to None (= the dataclass default)."""
    group = parser.add_argument_group(title or cls.__name__)
    comments = field_comments(cls)
    for f in scalar_fields(cls):
        kind = {"int": int, "float": float, "str": str, "bool": bool}.get(f.type, f.type) if isinstance(f.type, str) else f.type
        flag = "--" + (prefix + "-" if prefix else "") + f.name.replace("_", "-")
        help_text = f"{comments.get(f.name, f.name)} (default {f.default})"
        if kind is bool:
            group.add_argument(flag, dest=_dest(prefix, f.name), type=lambda s: s.lower() in ("1", "true", "yes"), default=None, metavar="BOOL", help=help_text)
        else:
            group.add_argument(flag, dest=_dest(prefix, f.name), type=kind, default=None, metavar=f.name.upper().split("_")[0], help=help_text)


def _dest(prefix: str, name: str) -> str:
    return f"cfg_{prefix}_{name}" if prefix else f"cfg__{name}"


def config_from_arguments(args: argparse.Namespace, cls, prefix: str = "", **nested):
    """An instance of ``cls`` with the options given on the command line, the defaults elsewhere."""
    values = {}
    for f in scalar_fields(cls):
        v = getattr(args, _dest(prefix, f.name), None)
        if v is not None:
            values[f.name] = v
    return cls(**values, **nested)

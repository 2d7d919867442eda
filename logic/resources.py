"""Shipped files under ``rules/`` (package ``hilp.rules``), found with :mod:`importlib.resources`.

Never relative to the working directory: an installed wheel has no source tree.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from .errors import InputError


def shipped(domain: str, *parts: str) -> Path:
    """Path of a shipped file, e.g. ``shipped(domain, "reference.lp")`` or ``shipped(domain, "maps", "train.txt")``.

    The package is installed as plain files (not zipped), so the traversable is a real path.
    """
    node = resources.files("hilp.rules").joinpath(domain, *parts)
    if not node.is_file() and not node.is_dir():
        raise InputError(f"{domain}/{'/'.join(parts)}", "no such shipped file in hilp.rules")
    return Path(str(node))


def domains() -> list[str]:
    """Names of the shipped domains (folders of ``hilp.rules`` holding a ``signature.lp``)."""
    root = resources.files("hilp.rules")
    return sorted(p.name for p in root.iterdir() if p.is_dir() and p.joinpath("signature.lp").is_file())

"""Sweep configurations (``hilp sweep CONFIG.toml``): a grid of ``hilp train`` runs, read into cells.

A configuration is a TOML file::

    description = "what the sweep measures"

    [train]                  # hilp train settings every cell shares: the flag names without "--"
    env = "room"
    episodes = 150
    room-budget = 12         # any hilp train flag; dashes or underscores

    [grid]                   # lists: one cell per combination of their values
    world = ["train", "test1", "test2"]
    agent = ["ilp", "hdqn", "sdrl"]
    seed = [0, 1, 2, 3, 4]

    [[variant]]              # optional: named settings, crossed with the grid
    name = "ilp+rules"       # the name the report compares (default: the agent)
    agent = "ilp"
    rules = { sweep = "room", world = "train", name = "ilp" }   # that cell's rules.lp, same seed

``from`` (``hilp train --from``) and ``rules`` take a path, formatted with the cell's values
(``"runs/room/room-train/ilp/seed-{seed}"``; relative paths are relative to the configuration's
folder), or a reference to a cell of another sweep: ``{ sweep = DIR, KEY = VALUE, ... }`` picks the
one cell of the sweep in DIR (relative to the parent of this sweep's ``--out``) whose values match
and whose seed is this cell's; it must have finished. ``world``, ``rules`` and ``from`` paths that
exist relative to the configuration's folder are made absolute.

Each cell is a ``hilp train`` run in ``OUT/<env>-<world>/<name>[/<key>=<value>...]/seed-<seed>``,
the keys being the grid's other varied settings. Nothing here runs anything (:mod:`.sweep` does).
"""

from __future__ import annotations

import argparse
import itertools
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from hilp.logic.errors import HilpError, InputError, Where

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

RESERVED = ("out", "resume", "no-progress", "limit", "help")  # the sweep sets these itself
FIRST = ("env", "world", "agent", "seed", "episodes")  # argv order: these first, the rest sorted
PATHS = ("world", "rules", "from")
TOP = ("description", "train", "grid", "variant")


@dataclass(frozen=True)
class Cell:
    """One run of the sweep: where it goes, what the report groups it by, and its ``hilp train`` argv."""

    dir: str  # relative to the sweep's --out
    name: str  # the variant's name, or the agent
    env: str
    world: str
    seed: int
    episodes: int
    extra: tuple  # ((key, value), ...): the grid's other varied settings, in folder order
    settings: dict = field(hash=False)  # every hilp train setting of the cell, dashed keys

    @property
    def group(self) -> str:
        """What the report compares: the name and the extra settings."""
        return " ".join([self.name, *(f"{k}={v}" for k, v in self.extra)])

    def argv(self) -> list:
        """``hilp train`` arguments, without ``--out`` (the sweep adds it)."""
        keys = [k for k in FIRST if k in self.settings] + sorted(k for k in self.settings if k not in FIRST)
        out = []
        for k in keys:
            out += [f"--{k}", _text(self.settings[k])]
        return out

    def to_json(self) -> dict:
        return {"dir": self.dir, "name": self.name, "group": self.group, "env": self.env, "world": self.world,
                "seed": self.seed, "episodes": self.episodes, "extra": [list(e) for e in self.extra],
                "settings": self.settings, "argv": self.argv()}


@dataclass(frozen=True)
class Sweep:
    path: str
    description: str
    cells: tuple

    def to_json(self) -> dict:
        return {"config": self.path, "description": self.description, "cells": [c.to_json() for c in self.cells]}


def _text(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


def _line_of(text: str, key: str) -> Optional[int]:
    """The first line that sets ``key`` (TOML gives no positions for values)."""
    pattern = re.compile(r"^\s*(\[+\s*)?" + re.escape(key) + r"\s*(=|\]|\.)")
    for n, line in enumerate(text.splitlines(), 1):
        if pattern.match(line):
            return n
    return None


def _norm(key: str) -> str:
    return key.replace("_", "-")


class _Raising(argparse.ArgumentParser):
    def error(self, message):  # argparse would print usage and exit
        raise HilpError(message)


_PARSERS: dict = {}  # registered domain names -> parser


def train_parser() -> argparse.ArgumentParser:
    """``hilp train``'s own parser (every flag it takes, those of every registered domain included;
    built again when a domain has been installed since)."""
    from . import domain

    key = tuple(domain.names())
    if key not in _PARSERS:
        from hilp.commands import train

        p = _Raising(prog="hilp train", add_help=False, allow_abbrev=False)
        train.add_arguments(p)
        _PARSERS[key] = p
    return _PARSERS[key]


def _flags() -> dict:
    """{flag name without dashes: argparse action} of hilp train."""
    out = {}
    for action in train_parser()._actions:
        for s in action.option_strings:
            if s.startswith("--"):
                out[s[2:]] = action
    return out


def load(path, out: Optional[str] = None, overrides: Optional[dict] = None, strict: bool = True) -> Sweep:
    """The sweep of configuration file ``path`` (``out``: the sweep's output folder, for references
    to sibling sweeps; ``overrides``: settings given on the command line, ``--set KEY=VALUE``).
    ``strict`` False leaves a reference that cannot be resolved yet as a placeholder (to list cells)."""
    from hilp.logic.fileio import read_text

    path = Path(path)
    text = read_text(path, "sweep configuration")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(err))
        where = Where(str(path), int(m.group(1)), int(m.group(2))) if m else Where(str(path), max(1, len(text.splitlines())))
        raise InputError(where, f"not a TOML file: {re.split(r' [(]at (line|end)', str(err))[0]}") from None
    return _resolve(data, text, path, out, overrides or {}, strict)


def _resolve(data: dict, text: str, path: Path, out: Optional[str], overrides: dict, strict: bool) -> Sweep:
    def err(key: str, message: str) -> InputError:
        return InputError(Where(str(path), _line_of(text, key)), message)

    for k in data:
        if k not in TOP:
            raise err(k, f"unknown key {k!r}; a sweep has {', '.join(TOP)} (hilp train settings go under [train])")
    train = data.get("train", {})
    grid = data.get("grid", {})
    variants = data.get("variant", [])
    if not isinstance(train, dict):
        raise err("train", "[train] must be a table of hilp train settings")
    if not isinstance(grid, dict):
        raise err("grid", "[grid] must be a table of lists")
    if not isinstance(variants, list) or not all(isinstance(v, dict) for v in variants):
        raise err("variant", "variants are [[variant]] tables")
    flags = _flags()

    def check(key: str, value, table: str) -> str:
        k = _norm(key)
        if k in RESERVED or k not in flags:
            hint = "the sweep sets it" if k in RESERVED else "not a hilp train setting (hilp train --help lists them)"
            raise err(key, f"[{table}] {key!r}: {hint}")
        if not isinstance(value, (str, int, float, bool)) and not (k in ("from", "rules") and isinstance(value, dict)):
            raise err(key, f"[{table}] {key!r}: a setting is a string, number or boolean, got {type(value).__name__}")
        return k

    base = {check(k, v, "train"): v for k, v in train.items()}
    for k, v in overrides.items():
        base[check(k, v, "--set")] = v
    axes = {}
    for k, values in grid.items():
        if not isinstance(values, list) or not values:
            raise err(k, f"[grid] {k!r}: a grid axis is a non-empty list of values")
        for v in values:
            check(k, v, "grid")
        if len(set(map(_text, values))) != len(values):
            raise err(k, f"[grid] {k!r}: a value is listed twice")
        axes[_norm(k)] = values
    named = []
    for i, v in enumerate(variants):
        name = v.get("name")
        settings = {check(k, x, "variant"): x for k, x in v.items() if k != "name"}
        for k in settings:
            if k in axes:
                raise err(k, f"[[variant]] {name or i + 1}: {k!r} is also a grid axis; set it in one place")
        if name is not None and not isinstance(name, str):
            raise err("name", "a variant's name is a string")
        named.append((name or _text(settings.get("agent", base.get("agent", "ilp"))), settings))
    if len({n for n, _ in named}) != len(named):
        raise err("variant", "two variants have the same name")
    if not named:
        named = [(None, {})]
    varied = [k for k in axes if k not in ("env", "world", "seed") and not (k == "agent" and not variants)]
    cells, dirs = [], {}
    for vname, vset in named:
        for combo in itertools.product(*axes.values()):
            s = dict(base)
            s.update(vset)
            s.update(zip(axes, combo))
            cell = _cell(s, vname, varied, path, out, err, strict)
            if cell.dir in dirs and dirs[cell.dir] != cell.settings:
                raise err("grid", f"two cells would share the folder {cell.dir} (worlds with the same file name?)")
            dirs[cell.dir] = cell.settings
            cells.append(cell)
    if not cells:
        raise err("grid", "the sweep has no cell")
    return Sweep(str(path), str(data.get("description", "")), tuple(cells))


def _cell(s: dict, vname: Optional[str], varied: list, path: Path, out: Optional[str], err, strict: bool) -> Cell:
    from . import domain

    s.setdefault("env", "room")
    s.setdefault("agent", "ilp")
    s.setdefault("seed", 0)
    s.setdefault("episodes", 100)
    cls = domain.domain_class(str(s["env"]))
    s.setdefault("world", cls.default_world)
    values = {k: _text(v) for k, v in s.items() if not isinstance(v, dict)}
    for k in PATHS:
        v = s.get(k)
        if isinstance(v, dict):
            try:
                s[k] = _reference(k, v, values, path, out, err)
            except InputError:
                if strict:
                    raise
                s[k] = "<" + " ".join(f"{a}={b}" for a, b in v.items()) + f" seed={values['seed']}>"
        elif isinstance(v, str):
            try:
                v = v.format(**values)
            except (KeyError, IndexError, ValueError) as e:
                raise err(k, f"{k!r}: {v!r} names {e} that the cell has no value for") from None
            local = path.parent / v
            s[k] = str(local.resolve()) if not Path(v).is_absolute() and local.exists() else v
    for k in ("seed", "episodes"):
        if isinstance(s[k], bool) or not isinstance(s[k], int):
            raise err(k, f"{k!r} must be a whole number, got {s[k]!r}")
    extra = tuple((k, _text(s[k])) for k in varied if k in s)
    world = str(s["world"])
    stem = Path(world).stem if ("/" in world or Path(world).suffix) else world
    name = vname or _text(s["agent"])
    parts = [_safe(f"{s['env']}-{stem}"), _safe(name), *(_safe(f"{k}={v}") for k, v in extra), f"seed-{s['seed']}"]
    settings = {k: s[k] for k in s}
    try:
        train_parser().parse_args(Cell("", name, "", "", 0, 0, (), settings).argv() + ["--out", "x"])
    except HilpError as e:
        raise err(next(iter(settings)), f"cell {'/'.join(parts)}: hilp train refuses its settings: {e}") from None
    return Cell("/".join(parts), name, str(s["env"]), world, int(s["seed"]), int(s["episodes"]), extra, settings)


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9._=+-]", "_", text)


def _reference(key: str, ref: dict, values: dict, path: Path, out: Optional[str], err) -> str:
    """The run folder (``from``) or rules file (``rules``) of the cell of another sweep ``ref`` names."""
    if not isinstance(ref.get("sweep"), str):
        raise err(key, f"{key!r}: a reference to another sweep's cell names it: {{ sweep = DIR, name = ..., world = ... }}")
    base = Path(out).parent if out is not None else Path(".")
    folder = (Path(ref["sweep"]) if Path(ref["sweep"]).is_absolute() else base / ref["sweep"]).resolve()
    index = folder / "sweep.json"
    if not index.is_file():
        raise err(key, f"{key!r}: {index} does not exist; run that sweep first (hilp sweep CONFIG --out {folder})")
    cells = json.loads(index.read_text(encoding="utf-8"))["cells"]
    want = {k: _text(v) for k, v in ref.items() if k != "sweep"}
    want.setdefault("seed", values["seed"])
    found = [c for c in cells if all(_text(c.get(k, c["settings"].get(k, ""))) == v for k, v in want.items())]
    if len(found) != 1:
        raise err(key, f"{key!r}: {len(found)} cells of {index} match {want}; a reference must pick exactly one")
    run = folder / found[0]["dir"]
    if not finished(run, found[0]["episodes"]):
        raise err(key, f"{key!r}: {run} has not finished; complete that sweep first (hilp sweep ... --out {folder})")
    return str((run / "rules.lp") if key == "rules" else run)


def progress_of(run: Path) -> int:
    """Real episodes a run folder's checkpoint holds (0 when it has none yet)."""
    ck = Path(run) / "checkpoint.json"
    if not ck.is_file():
        return 0
    try:
        with ck.open(encoding="utf-8") as h:
            return int(json.load(h)["agent"]["real_episodes"])
    except (ValueError, KeyError, TypeError, OSError):
        return 0


def finished(run: Path, episodes: int) -> bool:
    """The run has played its episodes, or its checkpoint says it stopped before them (``--stop-at``,
    ``--max-env-steps``)."""
    if progress_of(run) >= episodes:
        return True
    try:
        with (Path(run) / "checkpoint.json").open(encoding="utf-8") as h:
            return json.load(h).get("stopped") is True
    except (ValueError, AttributeError, OSError):
        return False

"""Layouts of the robot-navigation task: which circles, which ordering constraints, how big an arena.

A layout is a JSON file (``rules/robot_nav/layouts/*.json`` ship three; ``README.md`` there
documents the keys). It fixes *what* is in the world; where the circles and the robot lie is drawn
at every reset (:mod:`hilp.envs.robot_nav.placement`). Circles are numbered 1..N in file order.

Bad layouts raise :class:`hilp.logic.errors.InputError` naming the file and the key at fault.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Union

from hilp.logic.errors import InputError, Where
from hilp.logic.fileio import read_text
from hilp.logic.resources import shipped

# The colours of the domain's signature (rules/robot_nav/signature.lp), in channel order.
COLOURS = ("red", "yellow", "grey", "black", "green", "blue")
BUILT_IN = ("train", "test1", "test2")

_KEYS = ("name", "arena", "circles", "after", "circle_radius", "min_spacing")


@dataclass(frozen=True)
class Layout:
    """What one episode's world holds; positions are drawn per episode.

    ``after[c]`` lists the colours that must all have been visited before a circle of colour ``c``
    counts as visited (the paper: yellow after red, black after grey).
    """

    name: str
    width: float
    height: float
    circles: tuple  # colour of circle i+1
    after: Mapping = field(default_factory=dict)  # colour -> tuple of colours
    circle_radius: float = 0.3
    min_spacing: float = 1.5

    @property
    def colours(self) -> tuple:
        """The colours present, in channel order."""
        return tuple(c for c in COLOURS if c in self.circles)

    def counts(self, colour: str, visited: frozenset) -> bool:
        """Whether entering a circle of ``colour`` is a visit, given the colours visited so far."""
        return all(c in visited for c in self.after.get(colour, ()))


def load_layout(source: Union[str, Path, Layout]) -> Layout:
    """A built-in layout by name (``train``, ``test1``, ``test2``), a JSON file, or a Layout as is."""
    if isinstance(source, Layout):
        return source
    text = str(source)
    if text in BUILT_IN:
        return layout_from_file(shipped("robot_nav", "layouts", f"{text}.json"))
    path = Path(text)
    if path.suffix != ".json" and not path.exists():
        raise InputError(text, f"no such layout: give a built-in name ({', '.join(BUILT_IN)}) or a JSON file")
    return layout_from_file(path)


def layout_from_file(path: Union[str, Path]) -> Layout:
    path = Path(path)
    text = read_text(path, "layout")
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as err:
        raise InputError(Where(str(path), err.lineno, err.colno), f"not valid JSON: {err.msg}") from None
    except RecursionError:
        raise InputError(str(path), "not valid JSON: nested too deeply") from None
    return layout_from_json(obj, str(path), default_name=path.stem)


def layout_from_json(obj: object, path: str = "<layout>", default_name: str = "custom") -> Layout:
    """Validate a parsed layout; every message names ``path`` and the key at fault."""

    def fail(key: str, message: str):
        raise InputError(path, f"key {key!r}: {message}")

    if not isinstance(obj, dict):
        raise InputError(path, "a layout is a JSON object")
    for key in obj:
        if key not in _KEYS:
            fail(key, f"unknown key; the keys are {', '.join(_KEYS)}")
    for key in ("arena", "circles"):
        if key not in obj:
            raise InputError(path, f"missing key {key!r}")

    name = obj.get("name", default_name)
    if not isinstance(name, str) or not name:
        fail("name", f"must be a non-empty string, got {name!r}")

    arena = obj["arena"]
    if not (isinstance(arena, list) and len(arena) == 2 and all(_is_number(v) for v in arena)):
        fail("arena", f"must be [width, height] in metres, got {arena!r}")
    width, height = float(arena[0]), float(arena[1])
    if not (3.0 <= width <= 100.0 and 3.0 <= height <= 100.0):
        fail("arena", f"width and height must lie in [3, 100] metres, got {arena!r}")

    circles = obj["circles"]
    if not isinstance(circles, list) or not circles:
        fail("circles", "must be a non-empty list of colour names, one per circle")
    if len(circles) > 16:
        fail("circles", f"at most 16 circles, got {len(circles)}")
    for i, colour in enumerate(circles):
        if colour not in COLOURS:
            fail(f"circles[{i}]", f"unknown colour {colour!r}; the colours are {', '.join(COLOURS)}")

    after = obj.get("after", {})
    if not isinstance(after, dict):
        fail("after", f"must map a colour to the list of colours visited before it, got {after!r}")
    checked = {}
    for colour, before in after.items():
        if colour not in COLOURS:
            fail(f"after.{colour}", f"unknown colour; the colours are {', '.join(COLOURS)}")
        if not isinstance(before, list) or not all(isinstance(b, str) for b in before):
            fail(f"after.{colour}", f"must be a list of colour names, got {before!r}")
        for b in before:
            if b not in circles:
                fail(f"after.{colour}", f"colour {b!r} has no circle in this layout, so {colour} could never count")
            if b == colour:
                fail(f"after.{colour}", "a colour cannot come after itself")
        checked[colour] = tuple(before)
    _check_acyclic(checked, path)

    radius = obj.get("circle_radius", 0.3)
    if not _is_number(radius) or not 0.1 <= radius <= 1.0:
        fail("circle_radius", f"must be a number in [0.1, 1.0] metres, got {radius!r}")
    spacing = obj.get("min_spacing", 1.5)
    if not _is_number(spacing) or not 5 * radius <= spacing <= min(width, height):
        fail("min_spacing", f"must be a number in [5 * circle_radius, arena side] = [{5 * radius:g}, {min(width, height):g}], got {spacing!r}")

    return Layout(name, width, height, tuple(circles), checked, float(radius), float(spacing))


def _check_acyclic(after: dict, path: str) -> None:
    """An ordering cycle (red after yellow after red) would make both colours unvisitable."""
    state: dict = {}

    def visit(c: str, trail: tuple) -> None:
        if state.get(c) == "done":
            return
        if state.get(c) == "open":
            raise InputError(path, f"key 'after': the ordering constraints form a cycle: {' -> '.join(trail + (c,))}")
        state[c] = "open"
        for b in after.get(c, ()):
            visit(b, trail + (c,))
        state[c] = "done"

    for colour in after:
        visit(colour, ())


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)

"""The symbolic side of the robot-navigation world: atoms of ``rules/robot_nav/signature.lp``.

A symbolic state holds

- ``achieve_obj(X)``: the circle last visited (``start`` before any visit);
- ``is_<colour>(X)`` for every circle of the layout (the world is fully observed);
- ``connect(X,Y)`` for *every* ordered pair, X in ``start``, 1..N and Y a circle, whose planned route
  the oracle drives in fewer than T_s steps (:mod:`hilp.envs.robot_nav.routes`). All pairs are
  listed, not only those from the current place: they are properties, constant in an episode;
- ``visited_<colour>`` for each colour some circle of which has been visited.
"""

from __future__ import annotations

from typing import Iterable, Union

from hilp.logic.terms import Atom, atom

START = "start"
SUBGOAL = "achieve_obj"


def place_name(place: int) -> Union[int, str]:
    """Circle ids are 1..N; 0 is the start."""
    return START if place == 0 else place


def subgoal(place: int) -> Atom:
    return atom(SUBGOAL, place_name(place))


def properties(colours: tuple, connected: Iterable[tuple]) -> frozenset:
    """Colour and connect atoms; ``colours[i]`` is circle i+1's colour, pairs use "start" or ids."""
    out = {atom(f"is_{colour}", i + 1) for i, colour in enumerate(colours)}
    out.update(atom("connect", x, y) for x, y in connected)
    return frozenset(out)


def events(visited_colours: Iterable[str]) -> frozenset:
    return frozenset(atom(f"visited_{c}") for c in visited_colours)


def goal(colours: tuple) -> tuple:
    """The episode's goal, symbolically: one ``visited_<colour>`` per colour present (all must hold)."""
    return tuple(atom(f"visited_{c}") for c in dict.fromkeys(colours))


def target_of(sub: Union[Atom, int, str], n: int) -> int:
    """The circle id an ``achieve_obj(Y)`` subgoal (or a bare id) names; ValueError when none."""
    if isinstance(sub, Atom):
        if sub.pred != SUBGOAL or sub.arity != 1:
            raise ValueError(f"not a subgoal of this domain: {sub}")
        sub = sub.args[0].value
    if isinstance(sub, str) and sub.isdigit():
        sub = int(sub)
    if not isinstance(sub, int) or isinstance(sub, bool) or not 1 <= sub <= n:
        raise ValueError(f"no circle {sub!r}: circles are 1..{n}")
    return sub

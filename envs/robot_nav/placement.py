"""Where an episode's circles and robot lie: drawn at every reset from the env's ``np_random``.

Circles keep ``min_spacing`` between centres and ``WALL_GAP`` from the walls; the robot starts
``START_GAP`` from every circle centre. So that ``connect`` is never a close call, no planned route
may need within ``BAND`` (15%) of the option budget T_s: circles are placed one by one, each
candidate rejected when a straight route to an earlier place lies in the band, and the finished
layout is checked with the full planner (detours included) and drawn again if any route does.
A placement is also drawn again when its task cannot be done (:func:`solvable`): no order of
``connect``-ed drives from the start visits every colour with the layout's ordering constraints
kept. Without this check about a third of ``train``'s placements could not be solved (a start
connected only to the black circle, which counts after grey: 130 of 200 solvable), so no agent
could pass about 65 % success. With a T_s too small for the arena none may be: then the first
placement clear of the band is used and a warning logged.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from hilp.logic.errors import InputError

from .layout import Layout
from .routes import START_STEPS, STEP_LENGTH, Planner

WALL_GAP = 1.0  # circle centre to wall, metres
START_GAP = 1.0  # robot start to circle centre, metres
START_WALL_GAP = 0.5
BAND = 0.15
CANDIDATES = 64
MAX_DRAWS = 500
SOLVABLE_DRAWS = 50  # placements clear of the band drawn at most for one whose task can be done
_warned: set = set()
log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Placement:
    """One episode's geometry and the ``connect`` estimates derived from it."""

    centres: np.ndarray  # (N, 2)
    start: np.ndarray  # (2,)
    heading: float
    planner: Planner
    steps: dict  # (source, target) -> estimated oracle steps; sources "start" and 1..N

    def connected(self, budget: int) -> frozenset:
        """The (source, target) pairs whose route takes fewer than ``budget`` steps."""
        return frozenset(pair for pair, n in self.steps.items() if n < budget)


def in_band(steps: float, budget: int) -> bool:
    return (1 - BAND) * budget <= steps <= (1 + BAND) * budget


def place(layout: Layout, rng: np.random.Generator, budget: int) -> Placement:
    """Draw a placement for ``layout``: the first clear of the band whose task can be done, within
    ``SOLVABLE_DRAWS`` clear draws; else the first clear one (a budget too small for the arena
    leaves none solvable: logged once). An :class:`InputError` (the layout's fault) if the arena
    cannot hold one clear of the band."""
    first, clear = None, 0
    for _ in range(MAX_DRAWS):
        drawn = _draw(layout, rng, budget)
        if drawn is None:
            continue
        start, centres = drawn
        planner = Planner(centres, layout.circle_radius, layout.width, layout.height)
        steps = planner.connect_steps(start)
        if any(in_band(n, budget) for n in steps.values()):
            continue
        heading = float(rng.uniform(-math.pi, math.pi))
        found = Placement(centres, start, heading, planner, steps)
        if solvable(layout, set(found.connected(budget))):
            return found
        first = first or found
        clear += 1
        if clear >= SOLVABLE_DRAWS:
            break
    if first is not None:
        if (layout.name, budget) not in _warned:
            _warned.add((layout.name, budget))
            log.warning("layout %r with T_s = %d: no placement in %d draws lets every colour be visited; episodes may be unsolvable", layout.name, budget, clear)
        return first
    raise InputError(
        f"layout {layout.name!r}",
        f"no placement of {len(layout.circles)} circles in a {layout.width:g} x {layout.height:g} arena "
        f"after {MAX_DRAWS} draws; enlarge the arena or lower min_spacing",
    )


def solvable(layout: Layout, connected: set) -> bool:
    """Whether drives along ``connected`` (source, target) pairs, sources ``"start"`` and 1..N, can
    visit every colour of the layout, each circle counting only once the colours it comes after
    are visited (:meth:`Layout.counts`). A drive to a circle that does not count leaves the state
    as it was, so only counting visits move the search: over (where the robot is, colours visited)."""
    goal = frozenset(layout.circles)
    start = ("start", frozenset())
    seen, todo = {start}, [start]
    while todo:
        at, visited = todo.pop()
        if visited == goal:
            return True
        for source, target in connected:
            colour = layout.circles[target - 1]
            if source == at and layout.counts(colour, visited):
                nxt = (target, visited | {colour})
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
    return False


def _draw(layout: Layout, rng: np.random.Generator, budget: int):
    """Sequential rejection sampling; None when some circle found no candidate."""
    lo = np.array([START_WALL_GAP, START_WALL_GAP])
    hi = np.array([layout.width, layout.height]) - START_WALL_GAP
    start = rng.uniform(lo, hi)
    lo = np.array([WALL_GAP, WALL_GAP])
    hi = np.array([layout.width, layout.height]) - WALL_GAP
    if np.any(hi <= lo):
        return None
    placed: list = []
    low, high = (1 - BAND) * budget, (1 + BAND) * budget
    for _ in layout.circles:
        cand = rng.uniform(lo, hi, size=(CANDIDATES, 2))
        ok = np.linalg.norm(cand - start, axis=1) >= START_GAP
        ok &= _straight_steps(cand, start, layout.circle_radius, low, high)
        for c in placed:
            d = np.linalg.norm(cand - c, axis=1)
            ok &= d >= layout.min_spacing
            ok &= _straight_steps(cand, c, layout.circle_radius, low, high)
        hits = np.flatnonzero(ok)
        if len(hits) == 0:
            return None
        placed.append(cand[hits[0]])
    return start, np.array(placed)


def _straight_steps(cand: np.ndarray, other: np.ndarray, radius: float, low: float, high: float) -> np.ndarray:
    """Candidates whose straight-line step estimate to ``other`` stays out of the band."""
    steps = START_STEPS + np.maximum(np.linalg.norm(cand - other, axis=1) - radius, 0.0) / STEP_LENGTH
    return (steps < low) | (steps > high)

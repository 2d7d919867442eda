"""Planned routes between places of the arena, and how many steps the oracle needs for them.

The oracle controller (:mod:`hilp.envs.robot_nav.oracle`) drives along the shortest route that keeps
its centre out of every circle but the target (so that it makes no side visits): circles other than
the source and the target are obstacles inflated by a clearance, approximated by circumscribed
octagons, and the route is the shortest path over their visibility graph. The same route, turned
into a step count by a calibrated speed model of the oracle, decides ``connect(X,Y)``: labels and
physics agree because both come from this one deterministic plan.

Everything here is a pure function of positions, so a layout's ``connect`` facts never depend on
the robot's heading or on chance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SIDES = 8
# Speed model of the oracle, fitted on its runs in the physics (see tests/envs/test_robot_nav_oracle.py):
# steps = START_STEPS + (length - circle radius) / STEP_LENGTH + turning / TURN_PER_STEP.
START_STEPS = 17.0
STEP_LENGTH = 0.0248  # metres per step at cruise speed (0.5 m/s at dt = 0.05 s, less corner cutting)
TURN_PER_STEP = 0.45  # radians of waypoint turning per extra step


@dataclass(frozen=True)
class Route:
    """A planned route: waypoints from the source to the target centre, its length and turning."""

    waypoints: np.ndarray  # (k, 2), the first is the source, the last the target centre
    length: float
    turning: float  # summed absolute heading change at interior waypoints, radians

    def steps(self, circle_radius: float) -> float:
        """The oracle's estimated steps to enter the target circle along this route."""
        if not math.isfinite(self.length):
            return math.inf
        return START_STEPS + max(self.length - circle_radius, 0.0) / STEP_LENGTH + self.turning / TURN_PER_STEP


class Planner:
    """Shortest obstacle-avoiding routes among a layout's circles inside a rectangular arena.

    ``clearance`` is how far beyond a circle's rim the robot centre keeps; ``wall_margin`` how far
    from the walls route corners may lie.
    """

    def __init__(self, centres: np.ndarray, radius: float, width: float, height: float, clearance: float = 0.25, wall_margin: float = 0.3):
        self.centres = np.asarray(centres, dtype=float).reshape(-1, 2)
        self.n = len(self.centres)
        self.keep_out = radius + clearance
        self.radius = radius
        corner = self.keep_out / math.cos(math.pi / SIDES) + 1e-3
        angles = 2 * math.pi * (np.arange(SIDES) + 0.5) / SIDES
        ring = corner * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        verts = (self.centres[:, None, :] + ring[None, :, :]).reshape(-1, 2)
        owner = np.repeat(np.arange(self.n), SIDES)
        inside = (verts[:, 0] >= wall_margin) & (verts[:, 0] <= width - wall_margin)
        inside &= (verts[:, 1] >= wall_margin) & (verts[:, 1] <= height - wall_margin)
        if self.n:
            gap = np.linalg.norm(verts[:, None, :] - self.centres[None, :, :], axis=2)
            gap[np.arange(len(verts)), owner] = np.inf
            inside &= gap.min(axis=1) >= self.keep_out
        # Graph nodes: the circle centres (as targets), then the usable octagon corners.
        self.nodes = np.concatenate([self.centres, verts[inside]], axis=0)
        self._blocked = self._blocked_by(self.nodes, self.nodes)  # (V, V, n)
        self._lengths = np.linalg.norm(self.nodes[:, None, :] - self.nodes[None, :, :], axis=2)

    def _blocked_by(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``out[i, j, m]``: the segment a[i]-b[j] passes within keep_out of circle m's centre."""
        if self.n == 0:
            return np.zeros((len(a), len(b), 0), dtype=bool)
        d = b[None, :, :] - a[:, None, :]  # (A, B, 2)
        f = self.centres[None, None, :, :] - a[:, None, None, :]  # (A, 1, n, 2)
        dd = (d * d).sum(-1)[..., None]  # (A, B, 1)
        t = np.clip((f * d[:, :, None, :]).sum(-1) / np.maximum(dd, 1e-12), 0.0, 1.0)
        closest = a[:, None, None, :] + t[..., None] * d[:, :, None, :]
        gap = np.linalg.norm(closest - self.centres[None, None, :, :], axis=-1)
        return gap < self.keep_out - 1e-6

    def route(self, source: np.ndarray, target: int, exclude: tuple = ()) -> Route:
        """The shortest route from point ``source`` into circle ``target`` (0-based), avoiding the others.

        Circles in ``exclude`` (the one the robot is in) and the target itself are no obstacles.
        """
        source = np.asarray(source, dtype=float)
        return self._route(source, self._blocked_by(source[None, :], self.nodes)[0], target, exclude)

    def _route(self, source: np.ndarray, blocked_row: np.ndarray, target: int, exclude: tuple) -> Route:
        obstacle = np.ones(self.n, dtype=bool)
        obstacle[list(exclude) + [target]] = False
        from_source = ~blocked_row[:, obstacle].any(-1)
        if from_source[target]:  # the straight line is clear: nothing is shorter
            points = np.stack([source, self.centres[target]])
            return Route(points, float(np.linalg.norm(points[1] - points[0])), 0.0)
        free_nodes = ~self._blocked[:, :, obstacle].any(-1)
        weights = np.where(free_nodes, self._lengths, np.inf)
        first = np.where(from_source, np.linalg.norm(self.nodes - source, axis=1), np.inf)
        dist, prev = _dijkstra(weights, first)
        if not math.isfinite(dist[target]):
            return Route(np.stack([source]), math.inf, 0.0)
        path = [target]
        while prev[path[-1]] >= 0:
            path.append(prev[path[-1]])
        points = np.concatenate([source[None, :], self.nodes[path[::-1]]], axis=0)
        return Route(points, float(dist[target]), _turning(points))

    def connect_steps(self, start: np.ndarray) -> dict:
        """Estimated oracle steps for every (source, target) pair: sources ``"start"`` and 1..n."""
        out = {}
        for j in range(self.n):
            out[("start", j + 1)] = self.route(start, j).steps(self.radius)
            for i in range(j):
                # Routes between circle centres are symmetric: the same path backwards.
                # Circle centres are graph nodes 0..n-1: their blocking rows are already known.
                route = self._route(self.centres[i], self._blocked[i], j, (i,))
                out[(i + 1, j + 1)] = out[(j + 1, i + 1)] = route.steps(self.radius)
        return out


def _dijkstra(weights: np.ndarray, first: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Dense Dijkstra from a virtual source whose edge to node i costs ``first[i]``."""
    v = len(first)
    dist = first.copy()
    prev = np.full(v, -1)
    done = np.zeros(v, dtype=bool)
    for _ in range(v):
        pending = np.where(done, np.inf, dist)
        k = int(np.argmin(pending))
        if not math.isfinite(pending[k]):
            break
        done[k] = True
        through = dist[k] + weights[k]
        better = (through < dist) & ~done
        dist[better] = through[better]
        prev[better] = k
    return dist, prev


def _turning(points: np.ndarray) -> float:
    """Summed absolute heading change at the interior points of a polyline."""
    if len(points) < 3:
        return 0.0
    seg = np.diff(points, axis=0)
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    change = np.angle(np.exp(1j * np.diff(heading)))
    return float(np.abs(change).sum())

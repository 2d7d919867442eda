"""The oracle low-level controller: drives to a target circle along the planned route.

It plans once, when the option starts, from wherever the robot is: the shortest route of
:class:`hilp.envs.robot_nav.routes.Planner` around every circle except the target and the one the
robot stands in, so its runs make no side visits. Then it follows the waypoints, turning toward the
next one and driving forward as far as the heading allows. It is deterministic: from the same saved
world it does the same thing, which is what lets ``connect`` (computed from the same route) agree
with the physics.

The robot-navigation domain (:mod:`hilp.agents.domains.robot_nav`) wraps it as the oracle policy of
``hilp record``.
"""

from __future__ import annotations

import math

import numpy as np

REACHED = 0.3  # metres: a corner of the route counts as passed within this distance
_STOP = np.zeros(2, dtype=np.float32)


class Oracle:
    """Route-following controller; one instance serves one env, option after option."""

    deterministic = True

    def __init__(self):
        self._waypoints = np.zeros((0, 2))
        self._next = 0

    def start(self, env, target: int) -> None:
        """Plan the route from the robot's position into circle ``target`` (1-based)."""
        planner = env.placement.planner
        here = np.array([env.body.x, env.body.y])
        gaps = np.linalg.norm(planner.centres - here, axis=1)
        standing_in = tuple(int(i) for i in np.flatnonzero(gaps < planner.keep_out) if i != target - 1)
        route = planner.route(here, target - 1, exclude=standing_in)
        self._waypoints = route.waypoints[1:] if math.isfinite(route.length) else np.zeros((0, 2))
        self._next = 0

    def act(self, env, target: int) -> np.ndarray:
        if self._next >= len(self._waypoints):
            return _STOP  # no route: stand still rather than cut through other circles
        body = env.body
        x, y = body.x, body.y
        last = len(self._waypoints) - 1
        while self._next < last:
            wx, wy = self._waypoints[self._next]
            if math.hypot(wx - x, wy - y) > REACHED:
                break
            self._next += 1
        wx, wy = self._waypoints[self._next]
        error = math.atan2(wy - y, wx - x) - body.angle
        error = (error + math.pi) % (2 * math.pi) - math.pi
        per_step = env.params.turn_rate * env.params.dt
        turn = max(-1.0, min(1.0, error / per_step))
        forward = max(0.0, math.cos(error)) ** 4 if abs(error) < math.pi / 2 else 0.0
        return np.array([forward, turn], dtype=np.float32)

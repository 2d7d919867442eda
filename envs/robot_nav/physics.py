"""The robot's body and the walls, simulated with pymunk (>= 7).

A Point robot as in Safety Gym: a round body driven by forward/backward acceleration and a turn
rate, on a plane walled by four static segments. Ground friction is modelled on the body-frame
velocity once per control step (a drag along the heading, so the robot coasts to a stop, and a
strong grip across it, as wheels have); pymunk then integrates the motion in fixed sub-steps and
resolves contacts with the walls. The circles are goal zones, not bodies: nothing collides with them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk


@dataclass(frozen=True)
class RobotParams:
    """Physical constants of the robot and the simulation clock."""

    dt: float = 0.05  # seconds per environment step
    substeps: int = 2  # pymunk steps per environment step
    radius: float = 0.15  # metres
    mass: float = 1.0  # kg
    accel: float = 1.0  # m/s^2 at full forward action
    drag: float = 2.0  # 1/s, along the heading: top speed accel/drag = 0.5 m/s
    grip: float = 0.2  # fraction of sideways velocity kept per step
    turn_rate: float = 2.5  # rad/s at full steering action


class Body:
    """The simulated robot and walls; positions in metres, the arena is [0, width] x [0, height].

    State lives in pymunk; :meth:`snapshot` and :meth:`restore` save and reset it exactly.
    """

    def __init__(self, width: float, height: float, params: RobotParams = RobotParams()):
        self.params = params
        self.width, self.height = width, height
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.collision_slop = 0.002  # pymunk's default (0.1) assumes pixels; we work in metres
        self.body = pymunk.Body(params.mass, math.inf)
        shape = pymunk.Circle(self.body, params.radius)
        shape.friction = 0.0
        shape.elasticity = 0.0
        self.space.add(self.body, shape)
        corners = [(0.0, 0.0), (width, 0.0), (width, height), (0.0, height)]
        for a, b in zip(corners, corners[1:] + corners[:1]):
            wall = pymunk.Segment(self.space.static_body, a, b, 0.0)
            wall.friction = 0.0
            wall.elasticity = 0.0
            self.space.add(wall)
        self._h = params.dt / params.substeps
        self._keep = 1.0 - params.drag * params.dt
        self.x = self.y = self.angle = 0.0
        self.vx = self.vy = self.omega = 0.0

    def place(self, x: float, y: float, angle: float) -> None:
        """Put the robot at rest at (x, y) facing ``angle``."""
        self._set(x, y, angle, 0.0, 0.0, 0.0)

    def step(self, forward: float, turn: float) -> None:
        """Advance one environment step under actions already clipped to [-1, 1]."""
        p = self.params
        c, s = math.cos(self.angle), math.sin(self.angle)
        along = (self.vx * c + self.vy * s) * self._keep + p.accel * forward * p.dt
        across = (-self.vx * s + self.vy * c) * p.grip
        body = self.body
        body.velocity = (along * c - across * s, along * s + across * c)
        body.angular_velocity = p.turn_rate * turn
        h = self._h
        for _ in range(p.substeps):
            self.space.step(h)
        pos, vel = body.position, body.velocity
        self.x, self.y = pos.x, pos.y
        self.vx, self.vy = vel.x, vel.y
        self.angle = _wrap(body.angle)
        self.omega = body.angular_velocity

    def snapshot(self) -> tuple:
        return (self.x, self.y, self.angle, self.vx, self.vy, self.omega)

    def restore(self, snap: tuple) -> None:
        self._set(*snap)

    def _set(self, x, y, angle, vx, vy, omega) -> None:
        body = self.body
        body.position = (x, y)
        body.angle = angle
        body.velocity = (vx, vy)
        body.angular_velocity = omega
        self.space.reindex_shapes_for_body(body)
        self.x, self.y, self.angle = x, y, angle
        self.vx, self.vy, self.omega = vx, vy, omega

    def __getstate__(self) -> dict:
        return {"width": self.width, "height": self.height, "params": self.params, "snap": self.snapshot()}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["width"], state["height"], state["params"])
        self.restore(state["snap"])


def _wrap(angle: float) -> float:
    """An angle in [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi

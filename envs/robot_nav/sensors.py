"""The robot's sensors, as Safety Gym's Point robot has them, computed analytically with numpy.

Observation vector (float32), in this order (:data:`OBS_SLICES` names the parts):

- ``lidar_<colour>`` for each of the six colours of the domain (absent colours read 0): ``BINS``
  bins over 360 degrees counter-clockwise from the heading; a bin reads ``exp(-GAIN * d)`` for the
  nearest circle centre of that colour whose bearing falls in it (Safety Gym's pseudo-lidar).
- ``lidar_wall``: ``BINS`` rays (at the bin centres) to the arena walls, ``exp(-GAIN * d)``.
- ``accelerometer`` (2, m/s^2) and ``velocimeter`` (2, m/s) in the body frame, ``gyro`` (1,
  rad/s), ``magnetometer`` (2: the arena's +x axis seen in the body frame).

A ray cast per bin through pymunk would cost ~3 microseconds each; the closed forms here keep a
whole observation near 10.
"""

from __future__ import annotations

import math

import numpy as np

from .layout import COLOURS

BINS = 16
GAIN = 0.5
_BIN = 2 * math.pi / BINS
_RAY = (np.arange(BINS) + 0.5) * _BIN


def _slices() -> dict:
    out, at = {}, 0
    for name, size in [(f"lidar_{c}", BINS) for c in COLOURS] + [("lidar_wall", BINS), ("accelerometer", 2), ("velocimeter", 2), ("gyro", 1), ("magnetometer", 2)]:
        out[name] = slice(at, at + size)
        at += size
    return out


OBS_SLICES = _slices()
OBS_SIZE = max(s.stop for s in OBS_SLICES.values())
LIDAR_SIZE = BINS * (len(COLOURS) + 1)


class Sensors:
    """Reads the world for one layout; :meth:`set_circles` at each reset.

    Positions are complex numbers inside: rotating into the body frame is one multiplication.
    """

    def __init__(self, circle_colours: tuple, width: float, height: float):
        self.width, self.height = width, height
        self._channel = np.array([COLOURS.index(c) * BINS for c in circle_colours], dtype=np.intp)
        self._rays = np.exp(1j * _RAY)
        self._centres = np.zeros(len(circle_colours), dtype=complex)

    def set_circles(self, centres: np.ndarray) -> None:
        self._centres = np.asarray(centres[:, 0], dtype=float) + 1j * np.asarray(centres[:, 1], dtype=float)

    def distances(self, x: float, y: float) -> np.ndarray:
        """Distance from (x, y) to every circle centre."""
        return np.abs(self._centres - complex(x, y))

    def observe(self, x: float, y: float, angle: float, body_vel: tuple, body_acc: tuple, omega: float) -> np.ndarray:
        out = np.zeros(OBS_SIZE, dtype=np.float32)
        c, s = math.cos(angle), math.sin(angle)
        rel = (self._centres - complex(x, y)) * complex(c, -s)  # circle centres in the body frame
        dist = np.abs(rel)
        bearing = np.angle(rel) * (1 / _BIN) + BINS  # in bins, [BINS/2, 3 BINS/2]: truncation floors
        slot = self._channel + bearing.astype(np.intp) % BINS
        np.maximum.at(out, slot, np.exp(-GAIN * dist))  # the nearest circle of a bin wins
        out[LIDAR_SIZE - BINS : LIDAR_SIZE] = self._wall_lidar(x, y, complex(c, s))
        out[LIDAR_SIZE : LIDAR_SIZE + 7] = (body_acc[0], body_acc[1], body_vel[0], body_vel[1], omega, c, -s)
        return out

    def _wall_lidar(self, x: float, y: float, heading: complex) -> np.ndarray:
        u = self._rays * heading  # ray directions in the arena frame
        ux, uy = u.real, u.imag  # never exactly 0 in practice; a 0 gives inf, which min() drops
        tx = ((ux > 0) * self.width - x) / ux
        ty = ((uy > 0) * self.height - y) / uy
        return np.exp(-GAIN * np.minimum(tx, ty))

"""Pictures of the robot-navigation world, drawn with numpy into RGB arrays.

:func:`draw` is the env's ``rgb_array`` frame: the walled arena, the circles (numbered by id; a
white ring once their colour is visited), the robot with its heading, and the colour lidar as rays
(one per lit bin, in the bin's direction) whose length grows with the reading. :func:`render_png` is ``hilp render --env robot_nav``.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Union

import numpy as np

from hilp.logic.fileio import atomic_open

from .layout import COLOURS
from .sensors import BINS, OBS_SLICES

RGB = {
    "red": (220, 45, 45),
    "yellow": (235, 195, 30),
    "grey": (150, 150, 150),
    "black": (25, 25, 25),
    "green": (40, 165, 65),
    "blue": (45, 95, 220),
}
FLOOR, WALL, ROBOT = (242, 240, 232), (70, 60, 50), (40, 110, 160)
PIXELS_PER_METRE = 40
BORDER = 8
LIDAR_BASE, LIDAR_REACH = 0.4, 2.5  # metres drawn for a reading of 0+ and per unit of reading

# A 3x5 bitmap font for circle ids.
_DIGITS = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111", "3": "111001111001111",
    "4": "101101111001001", "5": "111100111001111", "6": "111100111101111", "7": "111001001001001",
    "8": "111101111101111", "9": "111101111001111",
}


class Canvas:
    """An RGB image over the arena: world coordinates in metres, y up."""

    def __init__(self, width: float, height: float, scale: int = PIXELS_PER_METRE):
        self.scale = scale
        self.w = int(round(width * scale)) + 2 * BORDER
        self.h = int(round(height * scale)) + 2 * BORDER
        self.img = np.empty((self.h, self.w, 3), dtype=np.uint8)
        self.img[:] = WALL
        self.img[BORDER : self.h - BORDER, BORDER : self.w - BORDER] = FLOOR

    def to_px(self, x: float, y: float) -> tuple:
        return BORDER + x * self.scale, self.h - BORDER - y * self.scale

    def disc(self, x: float, y: float, r: float, colour: tuple, ring: float = 0.0) -> None:
        """A filled disc; with ``ring`` > 0 only an annulus that thick (metres)."""
        px, py = self.to_px(x, y)
        rp = r * self.scale
        x0, x1 = max(int(px - rp) - 1, 0), min(int(px + rp) + 2, self.w)
        y0, y1 = max(int(py - rp) - 1, 0), min(int(py + rp) + 2, self.h)
        if x0 >= x1 or y0 >= y1:
            return
        yy, xx = np.mgrid[y0:y1, x0:x1]
        d = np.hypot(xx + 0.5 - px, yy + 0.5 - py)
        mask = d <= rp
        if ring > 0:
            mask &= d >= rp - ring * self.scale
        self.img[y0:y1, x0:x1][mask] = colour

    def line(self, x0: float, y0: float, x1: float, y1: float, colour: tuple, width: int = 2) -> None:
        (a, b), (c, d) = self.to_px(x0, y0), self.to_px(x1, y1)
        n = int(max(abs(c - a), abs(d - b)) * 2) + 2
        xs = np.linspace(a, c, n).astype(int)
        ys = np.linspace(b, d, n).astype(int)
        for dx in range(width):
            for dy in range(width):
                u = np.clip(xs + dx - width // 2, 0, self.w - 1)
                v = np.clip(ys + dy - width // 2, 0, self.h - 1)
                self.img[v, u] = colour

    def text(self, x: float, y: float, label: str, colour: tuple, size: int = 3) -> None:
        """Digits centred on (x, y), each pixel of the 3x5 font ``size`` pixels wide."""
        px, py = self.to_px(x, y)
        total = len(label) * 4 * size - size
        left, top = int(px - total / 2), int(py - 2.5 * size)
        for k, ch in enumerate(label):
            glyph = np.array([int(b) for b in _DIGITS[ch]], dtype=bool).reshape(5, 3)
            block = np.kron(glyph, np.ones((size, size), dtype=bool))
            gx = left + k * 4 * size
            sub = self.img[top : top + block.shape[0], gx : gx + block.shape[1]]
            sub[block[: sub.shape[0], : sub.shape[1]]] = colour


def draw(env) -> np.ndarray:
    """The current frame of a reset :class:`~hilp.envs.robot_nav.env.RobotNavEnv`."""
    env = env.unwrapped
    lay, body = env.layout, env.body
    canvas = Canvas(lay.width, lay.height)
    if env.placement is None:
        return canvas.img
    sx, sy = env.placement.start
    canvas.disc(float(sx), float(sy), 0.12, (200, 200, 200), ring=0.03)
    for i, ((cx, cy), colour) in enumerate(zip(env.placement.centres, lay.circles)):
        canvas.disc(cx, cy, lay.circle_radius, RGB[colour])
        if colour in env.visited_colours:
            canvas.disc(cx, cy, lay.circle_radius * 0.8, (255, 255, 255), ring=0.04)
        ink = (255, 255, 255) if colour in ("black", "blue", "red", "green", "grey") else (0, 0, 0)
        canvas.text(cx, cy, str(i + 1), ink, size=2)
    obs = env._get_obs()
    for colour in COLOURS:
        readings = obs[OBS_SLICES[f"lidar_{colour}"]]
        for k in np.flatnonzero(readings > 0):
            a = body.angle + (k + 0.5) * 2 * math.pi / BINS
            reach = LIDAR_BASE + LIDAR_REACH * float(readings[k])
            canvas.line(body.x, body.y, body.x + reach * math.cos(a), body.y + reach * math.sin(a), RGB[colour], width=2)
    r = env.params.radius
    canvas.disc(body.x, body.y, r, ROBOT)
    hx, hy = body.x + 1.6 * r * math.cos(body.angle), body.y + 1.6 * r * math.sin(body.angle)
    canvas.line(body.x, body.y, hx, hy, (255, 255, 255), width=3)
    return canvas.img


def png_bytes(img: np.ndarray) -> bytes:
    from matplotlib import image  # needs no GUI backend

    buffer = io.BytesIO()
    image.imsave(buffer, img, format="png")
    return buffer.getvalue()


def render_png(source, out_path: Union[str, Path], seed: int = 0) -> None:
    """Draw layout ``source`` (a name or a JSON path) reset with ``seed`` to a PNG, atomically."""
    from .env import RobotNavEnv

    env = RobotNavEnv(source, render_mode="rgb_array")
    env.reset(seed=seed)
    data = png_bytes(env.render())
    with atomic_open(out_path, "wb") as handle:
        handle.write(data)

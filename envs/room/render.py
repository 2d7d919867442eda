"""Pictures of room maps: numpy RGB arrays for ``render()``, text for ``ansi``, PNG files for ``hilp render``."""

from __future__ import annotations

from pathlib import Path
from typing import Union

import numpy as np

from hilp.logic.fileio import atomic_open

from .constants import KEY_CHARS, LOCK_CHARS, PITCH, START, TARGET, WALL
from .layout import Layout
from .maps import RoomMap, load_map

RGB = {
    "red": (220, 50, 47),
    "green": (46, 160, 67),
    "blue": (38, 110, 220),
    "yellow": (235, 195, 20),
    "purple": (140, 70, 190),
    "orange": (245, 130, 20),
}
COLOR_OF_CHAR = dict(zip(KEY_CHARS + LOCK_CHARS, list(RGB.values()) * 2))
FLOOR_RGB = (246, 244, 236)
WALL_RGB = (72, 74, 86)
CORRIDOR_RGB = (226, 214, 186)
INK = (20, 20, 20)


def _disc(tile: int, radius: float) -> np.ndarray:
    yy, xx = np.mgrid[0:tile, 0:tile] + 0.5
    return (yy - tile / 2) ** 2 + (xx - tile / 2) ** 2 <= (radius * tile) ** 2


def _inset(tile: int, margin: float) -> np.ndarray:
    m = max(1, int(round(margin * tile)))
    mask = np.zeros((tile, tile), dtype=bool)
    mask[m : tile - m, m : tile - m] = True
    return mask


def _checker(tile: int) -> np.ndarray:
    """A chequered flag, the target's mark."""
    k = max(1, tile // 4)
    yy, xx = np.mgrid[0:tile, 0:tile]
    return ((yy // k + xx // k) % 2 == 0) & _inset(tile, 0.12)


def map_rgb(room_map: RoomMap, tile: int = 8) -> np.ndarray:
    """The whole map as an (H·tile, W·tile, 3) uint8 image: walls, corridors, locks, keys, start, target."""
    h, w = room_map.height, room_map.width
    img = np.empty((h * tile, w * tile, 3), dtype=np.uint8)
    disc, inset, hole = _disc(tile, 0.3), _inset(tile, 0.12), _disc(tile, 0.12)
    for r, line in enumerate(room_map.grid):
        for c, ch in enumerate(line):
            cell = img[r * tile : (r + 1) * tile, c * tile : (c + 1) * tile]
            on_wall_line = r % PITCH == 0 or c % PITCH == 0
            if ch == WALL:
                cell[:] = WALL_RGB
                continue
            cell[:] = CORRIDOR_RGB if on_wall_line else FLOOR_RGB
            if ch in LOCK_CHARS:
                cell[inset] = COLOR_OF_CHAR[ch]
                cell[hole] = INK
            elif ch in KEY_CHARS:
                cell[disc] = COLOR_OF_CHAR[ch]
            elif ch == START:
                cell[inset] = INK
                cell[_inset(tile, 0.3)] = FLOOR_RGB
            elif ch == TARGET:
                cell[_checker(tile)] = INK
    return img


def env_rgb(env, tile: int = 8) -> np.ndarray:
    """The environment's frame: the map, rooms not yet visited dimmed, the robot as a black disc."""
    lay: Layout = env.layout
    img = map_rgb(env.map, tile).astype(np.float32)
    visited = env.visited_rooms
    for room in range(1, lay.n_rooms + 1):
        if room not in visited:
            r0, c0 = lay.origin[room]
            block = img[(r0 + 1) * tile : (r0 + PITCH) * tile, (c0 + 1) * tile : (c0 + PITCH) * tile]
            block[:] = block * 0.55 + 40
    r, c = env.cell
    cell = img[r * tile : (r + 1) * tile, c * tile : (c + 1) * tile]
    cell[_disc(tile, 0.38)] = INK
    return img.astype(np.uint8)


def env_ansi(env) -> str:
    """The map as text with the robot as ``@``, and a status line."""
    rows = [list(line) for line in env.map.grid]
    r, c = env.cell
    rows[r][c] = "@"
    status = f"room {env.room}  key {env.held_key or '-'}  goal {env.goal}"
    return "\n".join("".join(row) for row in rows) + "\n" + status + "\n"


def render_png(source: Union[str, Path, RoomMap], out_path: Union[str, Path], seed: int = 0, tile: int = 24) -> None:
    """Draw a map to a PNG file (written atomically), rooms numbered; ``seed`` is unused (maps are fixed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = load_map(source)
    img = map_rgb(m, tile)
    dpi = 100
    fig = plt.figure(figsize=(img.shape[1] / dpi, (img.shape[0] + 2 * tile) / dpi), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, img.shape[0] / (img.shape[0] + 2 * tile)))
    ax.imshow(img, interpolation="nearest")
    ax.set_axis_off()
    for room in range(1, m.n_rooms + 1):
        r0, c0 = m.room_origin(room)
        ax.text((c0 + 1) * tile + 2, (r0 + 1) * tile + 2, str(room), fontsize=tile * 0.3, color=(0.45, 0.45, 0.45), va="top", ha="left")
    fig.text(0.5, 1 - 0.5 * tile / (img.shape[0] + 2 * tile), f"room map '{m.name}' ({m.room_rows}×{m.room_cols} rooms)",
             ha="center", va="center", fontsize=tile * 0.42)
    with atomic_open(out_path, "wb") as handle:
        fig.savefig(handle, format="png", dpi=dpi)
    plt.close(fig)

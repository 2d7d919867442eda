"""Names shared by the room environment: map characters, colours, actions and the observation layout."""

from __future__ import annotations

COLORS = ("red", "green", "blue", "yellow", "purple", "orange")
"""Key and lock colours, as the constants of the atoms (``lock(1,2,red)``); their index is the colour id."""

KEY_CHARS = "rgbypo"
LOCK_CHARS = "RGBYPO"
WALL, FLOOR, START, TARGET = "#", ".", "S", "T"
MAP_CHARS = WALL + FLOOR + START + TARGET + KEY_CHARS + LOCK_CHARS

NO_COLOR = -1
"""Colour id of 'no key held', 'no lock on this cell' and 'no key in this room'."""

# Actions, clockwise from up: (row, column) offsets.
UP, RIGHT, DOWN, LEFT = 0, 1, 2, 3
ACTION_NAMES = ("up", "right", "down", "left")
MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))

ROOM_SIZE = 3
"""Free cells along each side of a room; rooms repeat every ROOM_SIZE + 1 cells."""
PITCH = ROOM_SIZE + 1
VIEW = ROOM_SIZE + 2
"""The robot sees its room's VIEW×VIEW block: the 3×3 room and the walls around it."""

# Observation layout: VIEW×VIEW planes, flattened row-major, then the held key one-hot.
PLANE_WALL = 0
PLANE_CORRIDOR = 1
PLANE_LOCK = 2  # + colour id, one plane per colour
PLANE_KEY = PLANE_LOCK + len(COLORS)  # + colour id
PLANE_ROBOT = PLANE_KEY + len(COLORS)
N_PLANES = PLANE_ROBOT + 1
PLANE_CELLS = VIEW * VIEW
HELD_OFFSET = N_PLANES * PLANE_CELLS
OBS_SIZE = HELD_OFFSET + len(COLORS)

REWARD_STEP = -1.0
REWARD_TARGET = 100.0

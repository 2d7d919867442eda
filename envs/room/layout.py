"""A map compiled into flat lookup tables, so that a low-level step is a few list lookups.

Cells are numbered ``row * width + col``. Every table is a plain Python list (scalar indexing of a
list is several times faster than of a numpy array) except the per-room static observations.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np

from hilp.logic.terms import Atom, atom

from .constants import (
    COLORS,
    HELD_OFFSET,
    KEY_CHARS,
    LOCK_CHARS,
    MOVES,
    NO_COLOR,
    OBS_SIZE,
    PLANE_CELLS,
    PLANE_CORRIDOR,
    PLANE_KEY,
    PLANE_LOCK,
    PLANE_ROBOT,
    PLANE_WALL,
    VIEW,
    WALL,
)
from .maps import RoomMap


@dataclass(frozen=True)
class Passage:
    """A corridor seen from one of its rooms: where it leads, its cell, and its lock colour id."""

    to: int
    cell: int
    color: int  # NO_COLOR for an open corridor
    entry: int  # the cell just inside ``to``


class Layout:
    """Lookup tables for one map: moves, rooms, locks, keys, observations and atoms."""

    def __init__(self, room_map: RoomMap):
        m = self.map = room_map
        self.width, self.height = m.width, m.height
        n = self.width * self.height
        self.start = m.start[0] * self.width + m.start[1]
        self.start_room, self.target_room = m.start_room, m.target_room
        self.n_rooms = m.n_rooms
        self.room_of = [m.room_at(*divmod(p, self.width)) for p in range(n)]
        self.lock_of = [NO_COLOR] * n
        self.wall = [m.grid[r][c] == WALL for r in range(self.height) for c in range(self.width)]
        for r, line in enumerate(m.grid):
            for c, ch in enumerate(line):
                if ch in LOCK_CHARS:
                    self.lock_of[r * self.width + c] = LOCK_CHARS.index(ch)
        self.dest = self._moves()
        self.key_of_room = [NO_COLOR] * (self.n_rooms + 1)
        for room, color in m.keys.items():
            self.key_of_room[room] = COLORS.index(color)
        self.passages = self._passages()
        self.origin = [(0, 0)] + [m.room_origin(room) for room in range(1, self.n_rooms + 1)]
        self.static_obs = [np.zeros(OBS_SIZE, dtype=np.int8)] + [self._static_obs(room) for room in range(1, self.n_rooms + 1)]
        self._atoms()

    def _moves(self) -> list:
        """``dest[4 * cell + action]``: the cell a move leads to, ignoring locks; a wall leaves it in place."""
        dest = []
        for p in range(self.width * self.height):
            r, c = divmod(p, self.width)
            for dr, dc in MOVES:
                q = (r + dr) * self.width + (c + dc)
                inside = 0 <= r + dr < self.height and 0 <= c + dc < self.width
                dest.append(q if inside and not self.wall[p] and not self.wall[q] else p)
        return dest

    def _passages(self) -> list:
        """``passages[room]``: the corridors leaving each room, as :class:`Passage`."""
        out = [[] for _ in range(self.n_rooms + 1)]
        for cor in self.map.corridors:
            r, c = cor.cell
            p = r * self.width + c
            color = COLORS.index(cor.color) if cor.color else NO_COLOR
            sides = [p - self.width, p + self.width] if r % 4 == 0 else [p - 1, p + 1]
            by_room = {self.room_of[q]: q for q in sides}
            out[cor.a].append(Passage(cor.b, p, color, by_room[cor.b]))
            out[cor.b].append(Passage(cor.a, p, color, by_room[cor.a]))
        return out

    def local(self, room: int, cell: int) -> int:
        """Index of ``cell`` in the room's VIEW×VIEW block (the cell must lie in the block)."""
        r, c = divmod(cell, self.width)
        r0, c0 = self.origin[room]
        return (r - r0) * VIEW + (c - c0)

    def _static_obs(self, room: int) -> np.ndarray:
        """The observation of a room without robot and held key: walls, corridors, locks, key."""
        obs = np.zeros(OBS_SIZE, dtype=np.int8)
        r0, c0 = self.origin[room]
        for dr in range(VIEW):
            for dc in range(VIEW):
                r, c = r0 + dr, c0 + dc
                ch = self.map.grid[r][c]
                i = dr * VIEW + dc
                on_wall_line = dr in (0, VIEW - 1) or dc in (0, VIEW - 1)
                if ch == WALL:
                    obs[PLANE_WALL * PLANE_CELLS + i] = 1
                elif ch in LOCK_CHARS:
                    obs[(PLANE_LOCK + LOCK_CHARS.index(ch)) * PLANE_CELLS + i] = 1
                elif on_wall_line:
                    obs[PLANE_CORRIDOR * PLANE_CELLS + i] = 1
                elif ch in KEY_CHARS:
                    obs[(PLANE_KEY + KEY_CHARS.index(ch)) * PLANE_CELLS + i] = 1
        return obs

    def robot_index(self, room: int, cell: int) -> int:
        return PLANE_ROBOT * PLANE_CELLS + self.local(room, cell)

    @staticmethod
    def held_index(color: int) -> int:
        return HELD_OFFSET + color

    def _atoms(self) -> None:
        """Atoms precomputed once, so labelling a state is a union of ready-made sets."""
        rooms = range(self.n_rooms + 1)
        self.reach_atom = [atom("reach_room", x) if x else None for x in rooms]
        self.visited_atom = [atom("visited", x) if x else None for x in rooms]
        self.has_key_atom = [atom("has_key_color", c) for c in COLORS]
        self.room_atoms: list = [frozenset()]
        for x in range(1, self.n_rooms + 1):
            known: set[Atom] = set()
            for ps in self.passages[x]:
                if ps.color == NO_COLOR:
                    known |= {atom("connect", x, ps.to), atom("connect", ps.to, x)}
                else:
                    c = COLORS[ps.color]
                    known |= {atom("lock", x, ps.to, c), atom("lock", ps.to, x, c)}
            if self.key_of_room[x] != NO_COLOR:
                known.add(atom("room_has_key_color", x, COLORS[self.key_of_room[x]]))
            self.room_atoms.append(frozenset(known))

    def label(self, room: int, visited: int, held: int) -> frozenset:
        """L(s): the symbolic state for the robot in ``room``, ``visited`` a bit mask of rooms, holding ``held``.

        Properties are those observed so far: the corridors, locks and key of every visited room.
        """
        out = {self.reach_atom[room]}
        x = 1
        bits = visited >> 1
        while bits:
            if bits & 1:
                out.add(self.visited_atom[x])
                out |= self.room_atoms[x]
            bits >>= 1
            x += 1
        if held != NO_COLOR:
            out.add(self.has_key_atom[held])
        return frozenset(out)


def goal_room(subgoal: Union[Atom, int]) -> int:
    """The room of a ``reach_room(Y)`` atom (or the room number itself)."""
    if isinstance(subgoal, Atom):
        if subgoal.pred != "reach_room" or subgoal.arity != 1 or not isinstance(subgoal.args[0].value, int):
            raise ValueError(f"a room subgoal is reach_room(Y) with Y a room number, got {subgoal}")
        return subgoal.args[0].value
    return int(subgoal)

"""Room map files: reading, validating and naming them.

A map is plain text, one character per cell (see ``docs/room.md`` and ``rules/room/maps/README.md``):
``#`` wall, ``.`` floor (a ``.`` in a wall line between two rooms is a corridor), ``S`` start,
``T`` target, ``r g b y p o`` a key, ``R G B Y P O`` a lock on a corridor. Lines starting with ``;``
are comments and blank lines are skipped; both still count for line numbers in messages. A map of
R×C rooms is (4R+1)×(4C+1) cells; rooms are numbered row-major from 1.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Union

from hilp.logic.errors import InputError, Where
from hilp.logic.fileio import read_text
from hilp.logic.resources import shipped

from .constants import COLORS, FLOOR, KEY_CHARS, LOCK_CHARS, MAP_CHARS, PITCH, START, TARGET, WALL

BUILTIN_MAPS = ("train", "test1", "test2")
MAX_ROOMS_PER_SIDE = 24  # a larger lattice makes observations, tables and pictures too large to be meant


@dataclass(frozen=True)
class Corridor:
    """A gap in the wall between rooms ``a < b``, at ``cell`` (row, column), with a lock of ``color`` or none."""

    a: int
    b: int
    cell: tuple
    color: Optional[str] = None


@dataclass(frozen=True, eq=False)
class RoomMap:
    """A validated map: the grid, the room lattice, corridors, keys, start and target."""

    name: str
    grid: tuple  # of str, one per row
    room_rows: int
    room_cols: int
    start: tuple  # (row, column)
    target: tuple
    keys: dict  # room -> colour name
    corridors: tuple  # of Corridor, in reading order

    @property
    def height(self) -> int:
        return len(self.grid)

    @property
    def width(self) -> int:
        return len(self.grid[0])

    @property
    def n_rooms(self) -> int:
        return self.room_rows * self.room_cols

    def room_at(self, row: int, col: int) -> int:
        """The room holding cell (row, col); 0 for a cell on a wall line."""
        if row % PITCH == 0 or col % PITCH == 0:
            return 0
        return (row // PITCH) * self.room_cols + col // PITCH + 1

    @property
    def start_room(self) -> int:
        return self.room_at(*self.start)

    @property
    def target_room(self) -> int:
        return self.room_at(*self.target)

    def room_origin(self, room: int) -> tuple:
        """(row, column) of the top-left wall corner of the room's 5×5 block."""
        i, j = divmod(room - 1, self.room_cols)
        return (i * PITCH, j * PITCH)

    def lattice_neighbours(self, room: int) -> list:
        """Rooms beside ``room`` in the lattice, whether or not a corridor joins them."""
        i, j = divmod(room - 1, self.room_cols)
        out = []
        for di, dj in ((-1, 0), (0, 1), (1, 0), (0, -1)):
            ni, nj = i + di, j + dj
            if 0 <= ni < self.room_rows and 0 <= nj < self.room_cols:
                out.append(ni * self.room_cols + nj + 1)
        return out

    def text(self) -> str:
        return "\n".join(self.grid) + "\n"


def load_map(source: Union[str, Path, RoomMap]) -> RoomMap:
    """A built-in map by name (``train``, ``test1``, ``test2``), a map file by path, or a RoomMap as it is."""
    if isinstance(source, RoomMap):
        return source
    text_source = str(source)
    if text_source in BUILTIN_MAPS:
        path = shipped("room", "maps", f"{text_source}.txt")
    else:
        path = Path(text_source)
        if not path.is_file():
            names = ", ".join(BUILTIN_MAPS)
            raise InputError(text_source, f"no such map file, and not a built-in map ({names})")
    text = read_text(path, "map")
    name = text_source if text_source in BUILTIN_MAPS else path.stem
    return parse_map(text, origin=text_source if text_source in BUILTIN_MAPS else str(path), name=name)


def parse_map(text: str, origin: str = "<map>", name: str = "map") -> RoomMap:
    """Read and validate a map; every error names ``origin:line:column``."""
    lines = _grid_lines(text, origin)
    grid = tuple(t for _, t in lines)
    numbers = tuple(n for n, _ in lines)

    def where(row: int, col: Optional[int] = None) -> Where:
        return Where(origin, numbers[row], None if col is None else col + 1)

    height, width = len(grid), len(grid[0])
    if (height - 1) % PITCH or (width - 1) % PITCH or height < PITCH + 1 or width < PITCH + 1:
        raise InputError(
            where(height - 1),
            f"the map is {height} rows by {width} columns; a map of R×C rooms is (4R+1)×(4C+1), e.g. 17×17 for 4×4 rooms",
        )
    room_rows, room_cols = (height - 1) // PITCH, (width - 1) // PITCH
    if max(room_rows, room_cols) > MAX_ROOMS_PER_SIDE:
        raise InputError(where(height - 1), f"the map has {room_rows}×{room_cols} rooms; at most {MAX_ROOMS_PER_SIDE} a side")
    probe = RoomMap(name, grid, room_rows, room_cols, (1, 1), (1, 1), {}, ())
    found: dict = {}
    keys: dict = {}
    key_at: dict = {}
    segments: dict = {}
    for row, line in enumerate(grid):
        for col, ch in enumerate(line):
            _check_cell(probe, row, col, ch, where)
            if ch in (START, TARGET):
                if ch in found:
                    r0, c0 = found[ch]
                    raise InputError(where(row, col), f"a second {ch!r} (the first is at {where(r0, c0)}); a map has one")
                found[ch] = (row, col)
            elif ch in KEY_CHARS:
                room = probe.room_at(row, col)
                if room in keys:
                    raise InputError(where(row, col), f"room {room} holds a second key (the first is at {where(*key_at[room])}); at most one key per room")
                keys[room] = COLORS[KEY_CHARS.index(ch)]
                key_at[room] = (row, col)
            elif (ch == FLOOR or ch in LOCK_CHARS) and (row % PITCH == 0 or col % PITCH == 0):
                a, b = _rooms_across(probe, row, col)
                if (a, b) in segments:
                    first = segments[(a, b)].cell
                    raise InputError(where(row, col), f"a second corridor between rooms {a} and {b} (the first is at {where(*first)}); at most one per pair")
                color = COLORS[LOCK_CHARS.index(ch)] if ch in LOCK_CHARS else None
                segments[(a, b)] = Corridor(a, b, (row, col), color)
    for ch, what in ((START, "start"), (TARGET, "target")):
        if ch not in found:
            raise InputError(Where(origin), f"the map has no {what} {ch!r}")
    start, target = found[START], found[TARGET]
    m = RoomMap(name, grid, room_rows, room_cols, start, target, keys, tuple(segments.values()))
    if m.start_room == m.target_room:
        raise InputError(where(*target), f"the target lies in the start room {m.start_room}; put it in another room")
    if m.target_room not in _reachable(m):
        raise InputError(where(*target), f"the target room {m.target_room} cannot be reached from the start room {m.start_room}, even with every key")
    if m.target_room not in _reachable(m, keys_found=True):
        raise InputError(where(*target), f"the target room {m.target_room} lies behind locks whose keys no reachable room holds")
    return m


def _grid_lines(text: str, origin: str) -> list:
    """(line number, text) of the map's rows: comments and blank lines skipped, widths checked."""
    lines = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.rstrip()
        if not line or line.startswith(";"):
            continue
        lines.append((number, line))
    if not lines:
        raise InputError(Where(origin), "the map has no rows")
    first_number, first = lines[0]
    for number, line in lines:
        for col, ch in enumerate(line):
            if ch not in MAP_CHARS:
                allowed = " ".join(MAP_CHARS)
                raise InputError(Where(origin, number, col + 1), f"unknown character {ch!r}; a map cell is one of {allowed}")
        if len(line) != len(first):
            raise InputError(
                Where(origin, number, min(len(line), len(first)) + 1),
                f"the row is {len(line)} characters long but line {first_number} is {len(first)}; every row has the same length",
            )
    return lines


def _check_cell(m: RoomMap, row: int, col: int, ch: str, where) -> None:
    """One cell against the lattice: border, wall corners, wall lines and room interiors."""
    on_row_line, on_col_line = row % PITCH == 0, col % PITCH == 0
    border = row in (0, m.height - 1) or col in (0, m.width - 1)
    if border and ch != WALL:
        raise InputError(where(row, col), f"the outer border must be wall {WALL!r}, got {ch!r}")
    if on_row_line and on_col_line and ch != WALL:
        raise InputError(where(row, col), f"a wall corner (where wall lines cross) must be {WALL!r}, got {ch!r}")
    if on_row_line or on_col_line:
        if ch in (START, TARGET) or ch in KEY_CHARS:
            what = {START: "the start 'S'", TARGET: "the target 'T'"}.get(ch, f"key {ch!r}")
            raise InputError(where(row, col), f"{what} must lie inside a room, not on a wall line")
        return
    if ch in LOCK_CHARS:
        raise InputError(where(row, col), f"lock {ch!r} is not on a corridor; locks sit in the wall between two rooms")
    if ch == WALL:
        raise InputError(where(row, col), f"wall {WALL!r} inside room {m.room_at(row, col)}; rooms are 3×3 free cells")


def _rooms_across(m: RoomMap, row: int, col: int) -> tuple:
    """The two rooms a wall-line cell (not a corner) lies between, smaller first."""
    if row % PITCH == 0:
        return (m.room_at(row - 1, col), m.room_at(row + 1, col))
    return (m.room_at(row, col - 1), m.room_at(row, col + 1))


def _reachable(m: RoomMap, keys_found: bool = False) -> set:
    """Rooms reachable from the start room through every corridor: with every lock open, or (with
    ``keys_found``) through the locks whose colour of key lies in a room reached so far."""
    adjacent: dict = {}
    for c in m.corridors:
        adjacent.setdefault(c.a, []).append((c.b, c.color))
        adjacent.setdefault(c.b, []).append((c.a, c.color))
    seen, todo, waiting = {m.start_room}, deque([m.start_room]), []
    colours = set()
    while todo:
        room = todo.popleft()
        if room in m.keys and m.keys[room] not in colours:
            colours.add(m.keys[room])
            todo.extend(waiting)  # a new colour: the rooms held up by locks try again
            waiting = []
        for other, color in adjacent.get(room, ()):
            if other in seen:
                continue
            if keys_found and color is not None and color not in colours:
                waiting.append(room)  # look again once a key turns up
                continue
            seen.add(other)
            todo.append(other)
    return seen

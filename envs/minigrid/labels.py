"""What the agent has seen of a MiniGrid world, and its labelling L(s) as atoms.

:class:`Memory` keeps the cells the agent has seen so far (MiniGrid's own visibility mask, walls
and shut doors occluding) and names the objects in them the first time they are seen:
``<type>_<colour>`` (``key_yellow``, ``door_red``), then ``<type>_<colour>_2`` and so on for a second
one of the same kind; the goal square is ``goal``. A name is stored on the object itself
(``hilp_name``), so it follows a key that is carried and dropped, and it survives a deep copy of the
world. Cells that were seen are read from the live grid: in these tasks only the agent changes a
cell, and it sees the cells it changes.

Rooms are the 4-connected regions of cells that are neither wall nor door, numbered in row-major
order of their first cell (``room1``, ...): the map's walls and doors fix them once per episode,
and a room is named in the state only once one of its cells has been seen. A room is also a place
to reach (``reach(room2)``: stand on one of its cells; the domain then looks around there), since
from a doorway the agent sees only ahead and part of the room beyond may stay unseen; once every
cell of a room has been seen the room is ``explored``.

The labelling (:func:`label`) is docs/minigrid.md's signature: types, colours, rooms, door states
and what the agent carries, as observed; ``connect(X,Y)`` and ``lock(X,Y)``, read off the seen
cells the agent can walk (:func:`walkable`); and ``reach(P)``, the place the agent is at.
"""

from __future__ import annotations

from collections import deque
from functools import lru_cache
from typing import Iterator, Optional

import numpy as np
from minigrid.core.constants import OBJECT_TO_IDX

from hilp.logic.terms import atom

PORTABLE = ("key", "ball", "box")  # what the agent can pick up
TARGETS = PORTABLE + ("door", "goal")  # what a subgoal may name
START = "start"  # the agent's place before it has reached anything
ROOM = "room"  # a room's name is ROOM + its number; a place to reach as objects are
KINDS = TARGETS + (ROOM,)  # what a subgoal's target may be
_NAMEABLE = np.isin(np.arange(256), [OBJECT_TO_IDX[t] for t in TARGETS])  # by MiniGrid's object index: what a subgoal may name
_STEPS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # MiniGrid's directions: right, down, left, up


def rooms_of(grid) -> np.ndarray:
    """Room number of every cell (0: a wall or a door), regions numbered in row-major order."""
    w, h = grid.width, grid.height
    room = np.zeros((w, h), dtype=np.int32)
    n = 0
    for j in range(h):
        for i in range(w):
            if room[i, j] or _separates(grid.get(i, j)):
                continue
            n += 1
            room[i, j] = n
            todo = [(i, j)]
            while todo:
                x, y = todo.pop()
                for dx, dy in _STEPS:
                    a, b = x + dx, y + dy
                    if 0 <= a < w and 0 <= b < h and not room[a, b] and not _separates(grid.get(a, b)):
                        room[a, b] = n
                        todo.append((a, b))
    return room


def _separates(cell) -> bool:
    return cell is not None and cell.type in ("wall", "door")


def visible_cells(u, image: Optional[np.ndarray] = None) -> Iterator[tuple]:
    """World coordinates of the cells in the agent's view that MiniGrid's visibility mask shows.

    ``image``, the image of the observation MiniGrid has just made, saves computing the view again
    (most of a MiniGrid step's cost): MiniGrid encodes exactly the cells outside the mask as 0
    ("unseen"), so the mask is ``image[..., 0] != 0``."""
    if image is None:
        _, vis = u.gen_obs_grid()
    else:
        vis = image[:, :, 0] != 0
    xs, ys, _ = _view_to_world(u, vis)
    return zip(xs.tolist(), ys.tolist())


def _view_to_world(u, vis: np.ndarray) -> tuple:
    """(xs, ys, keep): world coordinates of the view cells where ``vis`` holds, those inside the grid,
    and the mask over ``vis``'s true cells (in ``np.nonzero`` order) that kept them."""
    dx, dy = _view_offsets(u.agent_view_size)[int(u.agent_dir)]
    ax, ay = u.agent_pos
    xs, ys = dx[vis] + ax, dy[vis] + ay
    keep = (xs >= 0) & (xs < u.grid.width) & (ys >= 0) & (ys < u.grid.height)
    return xs[keep], ys[keep], keep


@lru_cache(maxsize=None)
def _view_offsets(size: int) -> tuple:
    """Per MiniGrid direction, the world offset from the agent of each cell of its view (x and y arrays)."""
    vx, vy = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    out = []
    for (dx, dy) in _STEPS:  # MiniGrid's dir_vec; right_vec is (-dy, dx)
        rx, ry = -dy, dx
        tx, ty = dx * (size - 1) - rx * (size // 2), dy * (size - 1) - ry * (size // 2)
        out.append((tx + vx * rx - vy * dx, ty + vx * ry - vy * dy))
    return tuple(out)


class Memory:
    """The seen cells and the object names of one episode (see the module docstring)."""

    def __init__(self, u):
        self.seen = np.zeros((u.grid.width, u.grid.height), dtype=bool)
        self.rooms = rooms_of(u.grid)
        self.counts: dict = {}
        self._objects: Optional[tuple] = None  # objects(), with what it was computed at, while it holds
        self._names = 0  # objects named so far
        self._grown = 0  # observe() calls that saw a cell for the first time
        self.start = tuple(int(v) for v in u.agent_pos)
        self.target = self._name_target(u)
        self.observe(u)

    def copy(self) -> "Memory":
        m = Memory.__new__(Memory)
        m.seen, m.rooms, m.counts, m.start, m.target = self.seen.copy(), self.rooms, dict(self.counts), self.start, self.target
        m._objects, m._names, m._grown = None, self._names, self._grown
        return m

    def _name_target(self, u) -> Optional[str]:
        """Name the mission's object now, seen or not, so that the goal can name it from the start
        (the mission says which object it is; nothing else about it is labelled until it is seen)."""
        kind = target_name(u)
        if kind is None:
            return None
        found = getattr(u, "obj", None)
        if found is None or (found.type, found.color) != kind:
            found = next((o for o in u.grid.grid if o is not None and (o.type, o.color) == kind), None)
        return None if found is None else self.name(found)

    def observe(self, u, image: Optional[np.ndarray] = None) -> None:
        """Mark what the agent sees now, naming objects seen for the first time; called after every
        step of the world. ``image``, that step's observation image, saves computing the view again
        (:func:`visible_cells`), and its object layer says which cells can hold an object to name."""
        if image is None:
            image = u.gen_obs()["image"]
        kinds = image[:, :, 0]
        vis = kinds != 0
        xs, ys, keep = _view_to_world(u, vis)
        if not self.seen[xs, ys].all():
            self.seen[xs, ys] = True
            self._grown += 1
        nameable = _NAMEABLE[kinds[vis][keep]]
        for x, y in zip(xs[nameable].tolist(), ys[nameable].tolist()):
            obj = u.grid.get(x, y)
            if obj is not None and obj.type in TARGETS and getattr(obj, "hilp_name", None) is None:
                self.name(obj)
        if u.carrying is not None and getattr(u.carrying, "hilp_name", None) is None:
            self.name(u.carrying)

    def name(self, obj) -> str:
        base = "goal" if obj.type == "goal" else f"{obj.type}_{obj.color}"
        k = self.counts[base] = self.counts.get(base, 0) + 1
        self._names += 1
        obj.hilp_name = base if k == 1 else f"{base}_{k}"
        return obj.hilp_name

    def objects(self, u) -> dict:
        """name -> (object, position or None when carried) of every named object in a seen cell.

        Kept between calls while it still holds: no object named and no cell seen since, the same
        one carried, and each object still in its cell (a check of a few cells, where the first call
        scans every seen cell). Do not change the dict."""
        held = self._objects
        if held is not None and held[0] == (self._names, self._grown) and held[1] is u.carrying and all(
                pos is None or u.grid.get(*pos) is obj for obj, pos in held[2].values()):
            return held[2]
        out = {}
        self._objects = ((self._names, self._grown), u.carrying, out)
        for x, y in zip(*np.nonzero(self.seen)):
            obj = u.grid.get(int(x), int(y))
            if obj is not None and getattr(obj, "hilp_name", None) is not None:
                out[obj.hilp_name] = (obj, (int(x), int(y)))
        if u.carrying is not None:
            out[u.carrying.hilp_name] = (u.carrying, None)
        return out

    def room_number(self, name: str) -> int:
        """N of ``roomN`` when that room exists and has a seen cell, else 0."""
        if not name.startswith(ROOM) or not name[len(ROOM):].isdigit():
            return 0
        r = int(name[len(ROOM):])
        return r if 0 < r <= int(self.rooms.max()) and self.seen[self.rooms == r].any() else 0

    def room_names(self, cells) -> list:
        """``roomN`` of the rooms among ``cells`` (door cells give their neighbours) that have a seen cell."""
        out = set()
        for x, y in cells:
            r = int(self.rooms[x, y])
            if r and self.seen[self.rooms == r].any():
                out.add(f"room{r}")
        return sorted(out)


def walkable(u, memory: Memory) -> np.ndarray:
    """Cells the agent may walk on as far as it knows: seen, and empty, an open door, the goal or a floor tile."""
    w, h = u.grid.width, u.grid.height
    free = np.zeros((w, h), dtype=bool)
    for x, y in zip(*np.nonzero(memory.seen)):
        cell = u.grid.get(int(x), int(y))
        free[x, y] = cell is None or (cell.can_overlap() and cell.type != "lava")
    ax, ay = u.agent_pos
    free[ax, ay] = True
    return free


def room_cells(memory: Memory, free: np.ndarray, room: int) -> set:
    """The walkable seen cells of room number ``room``: where the agent stands once it has reached it."""
    return {(int(x), int(y)) for x, y in zip(*np.nonzero((memory.rooms == room) & free))}


def neighbours(pos: tuple, w: int, h: int) -> list:
    x, y = pos
    return [(x + dx, y + dy) for dx, dy in _STEPS if 0 <= x + dx < w and 0 <= y + dy < h]


def regions(free: np.ndarray) -> np.ndarray:
    """4-connected regions of the walkable cells (0 elsewhere)."""
    w, h = free.shape
    out = np.zeros((w, h), dtype=np.int32)
    n = 0
    for i, j in zip(*np.nonzero(free)):
        if out[i, j]:
            continue
        n += 1
        out[i, j] = n
        todo = deque([(int(i), int(j))])
        while todo:
            p = todo.popleft()
            for a, b in neighbours(p, w, h):
                if free[a, b] and not out[a, b]:
                    out[a, b] = n
                    todo.append((a, b))
    return out


def stand_cells(obj, pos: tuple, free: np.ndarray) -> list:
    """Where the agent stands once it has reached ``obj`` at ``pos``, or stands to reach it: on a
    walkable door or goal cell itself, else on a walkable neighbour (facing it)."""
    w, h = free.shape
    if obj.type == "goal" or (obj.type == "door" and obj.is_open):
        return [pos]
    return [p for p in neighbours(pos, w, h) if free[p]]


def label(u, memory: Memory, place: str) -> frozenset:
    """L(s): the atoms of the signature (rules/minigrid/signature.lp) for what the agent has seen."""
    objs = memory.objects(u)
    free = walkable(u, memory)
    region = regions(free)
    agent = tuple(int(v) for v in u.agent_pos)
    out = {atom("reach", place)}
    for name, (obj, pos) in objs.items():
        out.add(atom(f"is_{obj.type}", name))
        out.add(atom("color", name, obj.color))
        if pos is None:
            out.add(atom("carrying", name))
        elif obj.type == "door":
            out.add(atom("locked" if obj.is_locked else "open" if obj.is_open else "closed", name))
        cells = [agent] if pos is None else neighbours(pos, *free.shape) if obj.type == "door" else [pos]
        out.update(atom("in_room", name, r) for r in memory.room_names(cells))
    out.update(atom("in_room", START, r) for r in memory.room_names([memory.start]))
    keys = [(n, o) for n, (o, _) in objs.items() if o.type == "key"]
    for name, (obj, pos) in objs.items():
        if obj.type == "door" and obj.is_locked:
            out.update(atom("opens", k, name) for k, key in keys if key.color == obj.color)
    # Where each place leaves the agent, as regions of the walkable cells.
    places = {place: {int(region[agent])}}
    for name, (obj, pos) in objs.items():
        if name != place and pos is not None:
            places[name] = _regions_near([pos] if obj.type in ("door", "goal") else stand_cells(obj, pos, free), free, region)
    if place != START:
        places[START] = _regions_near([memory.start], free, region)
    # Rooms: where each seen room's walkable seen cells lie; a room is reached on any of them.
    rooms = {}
    for r in np.unique(memory.rooms[memory.seen & free]).tolist():
        if r:
            rooms[f"{ROOM}{r}"] = (int(r), {int(region[c]) for c in room_cells(memory, free, r)} - {0})
    for name, (r, at) in rooms.items():
        if name != place:
            places[name] = at
    for r in np.unique(memory.rooms[memory.seen]).tolist():
        if r and memory.seen[memory.rooms == r].all():
            out.add(atom("explored", f"{ROOM}{r}"))
    for name, (obj, pos) in objs.items():
        if pos is None or obj.type not in TARGETS:
            continue
        reach = {int(region[c]) for c in stand_cells(obj, pos, free)} - {0}
        kind = "lock" if obj.type == "door" and obj.is_locked else "connect"
        for src, at in places.items():
            # (an agent already standing in an open door or on the goal does not reach it again)
            if src != name and at & reach and not (src == place and pos == agent):
                out.add(atom(kind, src, name))
    for name, (r, reach) in rooms.items():
        for src, at in places.items():
            # (an agent standing in a room does not reach it again)
            if src != name and at & reach and not (src == place and int(memory.rooms[agent]) == r):
                out.add(atom("connect", src, name))
    return frozenset(out)


def _regions_near(cells: list, free: np.ndarray, region: np.ndarray) -> set:
    """Regions of the walkable ``cells``, and of the walkable neighbours of those that are not
    (a shut door is walkable once the agent has opened it and stands in it)."""
    out = set()
    for c in cells:
        out.update({int(region[c])} if free[c] else {int(region[q]) for q in neighbours(c, *free.shape) if free[q]})
    return out - {0}


def target_name(u) -> Optional[tuple]:
    """The mission's target as (type, colour): the goal square, or the object to pick up."""
    words = u.mission.split()
    if "goal" in words:
        return ("goal", "green")
    if words[:2] == ["pick", "up"] and len(words) >= 5 and words[4] in PORTABLE:
        return (words[4], words[3])
    return None

"""The oracle low level of the MiniGrid domain: a shortest path over the seen grid, in MiniGrid's actions.

:func:`plan` turns a subgoal ``reach(Y)`` into primitive actions from the agent's pose: walk the
shortest path over the cells the agent has seen and can walk (:func:`~.labels.walkable`) to where
it stands to reach Y, then act on Y — step onto the goal square; face a door, ``toggle`` it unless it
is open, step into it; face a key, ball or box and ``pickup``, first ``drop`` ping what it carries on
a free cell beside it (one not in front of a door where there is one); for a room, walk to the
nearest of its cells (the domain looks around there). It plans nothing (None) where
the labelling says the subgoal cannot hold: Y unseen or carried, no walkable way to it, a locked
door without a key of its colour in hand.
"""

from __future__ import annotations

from collections import deque
from typing import Optional

import numpy as np

from .labels import neighbours, room_cells, stand_cells, walkable

LEFT, RIGHT, FORWARD, PICKUP, DROP, TOGGLE, DONE = range(7)
_DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))


def shortest_path(free: np.ndarray, start: tuple, goals: set) -> Optional[list]:
    """Cells from ``start`` (excluded) to the nearest of ``goals`` over walkable cells; None if none."""
    if start in goals:
        return []
    w, h = free.shape
    came = {start: None}
    todo = deque([start])
    while todo:
        p = todo.popleft()
        for q in neighbours(p, w, h):
            if q in came or not free[q]:
                continue
            came[q] = p
            if q in goals:
                path = [q]
                while came[path[-1]] != start:
                    path.append(came[path[-1]])
                return path[::-1]
            todo.append(q)
    return None


def turn(d: int, to: int) -> list:
    """The turns from direction ``d`` to ``to``."""
    k = (to - d) % 4
    return [] if k == 0 else [RIGHT] if k == 1 else [RIGHT, RIGHT] if k == 2 else [LEFT]


def facing(a: tuple, b: tuple) -> int:
    return _DIRS.index((b[0] - a[0], b[1] - a[1]))


def walk(pos: tuple, d: int, path: list) -> tuple:
    """Actions along ``path`` from ``pos`` facing ``d``; returns (actions, last cell, direction)."""
    acts = []
    for q in path:
        to = facing(pos, q)
        acts += turn(d, to) + [FORWARD]
        pos, d = q, to
    return acts, pos, d


def plan(u, memory, name: str) -> Optional[list]:
    """MiniGrid actions that reach ``name`` from the agent's pose, or None (the module docstring)."""
    room = memory.room_number(name)
    if room:
        free = walkable(u, memory)
        agent = tuple(int(v) for v in u.agent_pos)
        if memory.rooms[agent] == room:
            return None  # already there
        path = shortest_path(free, agent, room_cells(memory, free, room))
        return None if path is None else walk(agent, int(u.agent_dir), path)[0]
    found = memory.objects(u).get(name)
    if found is None or found[1] is None:
        return None
    obj, pos = found
    free = walkable(u, memory)
    agent, d = tuple(int(v) for v in u.agent_pos), int(u.agent_dir)
    if obj.type == "door" and obj.is_locked and not (u.carrying is not None and u.carrying.type == "key" and u.carrying.color == obj.color):
        return None
    stands = set(stand_cells(obj, pos, free))
    path = shortest_path(free, agent, stands)
    if path is None:
        return None
    acts, at, d = walk(agent, d, path)
    if at == pos:  # the goal square or an open door: standing on it is reaching it
        return acts
    if obj.type == "door":
        return acts + turn(d, facing(at, pos)) + [TOGGLE, FORWARD]
    if u.carrying is not None:
        spot = drop_spot(u, memory, at, pos)
        if spot is None:
            return None
        to = facing(at, spot)
        acts += turn(d, to) + [DROP]
        d = to
    return acts + turn(d, facing(at, pos)) + [PICKUP]


def drop_spot(u, memory, at: tuple, avoid: tuple) -> Optional[tuple]:
    """An empty seen cell beside ``at`` to drop the carried object on, other than ``avoid``; one
    not in front of a door first, so that the drop blocks no door."""
    w, h = memory.seen.shape
    empty = [q for q in neighbours(at, w, h) if q != avoid and memory.seen[q] and u.grid.get(*q) is None]

    def by_door(q: tuple) -> bool:
        return any(c is not None and c.type == "door" for c in (u.grid.get(*p) for p in neighbours(q, w, h)))

    empty.sort(key=by_door)
    return empty[0] if empty else None

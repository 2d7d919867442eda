"""The oracle low-level policy: shortest paths over what the robot knows so far.

It plans in two levels. Over rooms: a networkx shortest path from the current room to the goal
room in the graph of known corridors (those of visited rooms) that the robot can pass with the key
it holds. Within the room: the shortest cell path to the first corridor of that route and through
it. An option ends on leaving the room, so only the first corridor matters; when the goal room is
adjacent and its corridor passable, that corridor is the route. Where no known route exists the
oracle gives up (returns None), which ends the trial as a failure.
"""

from __future__ import annotations

from collections import deque
from typing import Optional

import networkx as nx

from .constants import MOVES, NO_COLOR
from .layout import Layout, Passage


class OraclePolicy:
    """``OraclePolicy(env)(obs, goal) -> action | None``, reading the robot's knowledge from ``env`` (``goal`` a room)."""

    def __init__(self, env):
        self.env = env.unwrapped
        self.layout: Layout = self.env.layout
        self._routes: dict = {}
        self._tables: dict = {}

    def __call__(self, obs, goal: int) -> Optional[int]:
        u = self.env
        s = u.get_state()
        passage = self.next_passage(s.room, goal, s.visited, s.held)
        if passage is None:
            return None
        return self._table(s.room, passage).get(s.cell)

    def next_passage(self, here: int, goal: int, visited: int, held: int) -> Optional[Passage]:
        """The corridor out of ``here`` on a shortest known route to ``goal``, or None."""
        key = (here, goal, visited, held)
        if key not in self._routes:
            self._routes[key] = self._plan(here, goal, visited, held)
        return self._routes[key]

    def _plan(self, here: int, goal: int, visited: int, held: int) -> Optional[Passage]:
        if goal == here:
            return None
        graph = nx.Graph()
        lay = self.layout
        for x in range(1, lay.n_rooms + 1):
            if visited >> x & 1:
                graph.add_node(x)
                for ps in lay.passages[x]:
                    if ps.color == NO_COLOR or ps.color == held:
                        graph.add_edge(x, ps.to)
        if goal not in graph or here not in graph:
            return None
        try:
            route = nx.shortest_path(graph, here, goal)
        except nx.NetworkXNoPath:
            return None
        return next(ps for ps in lay.passages[here] if ps.to == route[1])

    def _table(self, here: int, passage: Passage) -> dict:
        """cell -> action along a shortest path from anywhere in ``here``'s block through ``passage``."""
        key = (here, passage.cell)
        if key not in self._tables:
            self._tables[key] = self._distance_table(here, passage)
        return self._tables[key]

    def _distance_table(self, here: int, passage: Passage) -> dict:
        lay = self.layout
        cells = {p for p in range(len(lay.room_of)) if lay.room_of[p] == here}
        cells |= {ps.cell for ps in lay.passages[here]}
        cells.add(passage.entry)
        dist = {passage.entry: 0}
        todo = deque([passage.entry])
        while todo:
            q = todo.popleft()
            if q != passage.entry and q != passage.cell and lay.room_of[q] != here:
                continue
            for a in range(len(MOVES)):
                p = lay.dest[4 * q + a]
                # Moves are symmetric: q is one step from p whenever p is one step from q.
                if p in cells and p not in dist:
                    dist[p] = dist[q] + 1
                    todo.append(p)
        table = {}
        for p in cells:
            if p == passage.entry or p not in dist:
                continue
            table[p] = min((a for a in range(len(MOVES)) if dist.get(lay.dest[4 * p + a], 1 << 30) == dist[p] - 1), default=None)
        return table

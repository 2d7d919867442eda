"""The random high-level explorer behind ``hilp record --env room``.

Each high-level step draws a subgoal ``reach_room(Y)`` and runs it with the oracle low level
(:mod:`.subtask`, :mod:`.oracle`). Subgoals are drawn mostly near what is known, so that a log
holds both successes and failures:

- with probability ``P_LATTICE`` a lattice neighbour of the current room (a corridor may or may
  not join them, and a lock may bar it);
- with ``P_KNOWN`` a room known so far: visited, or behind a corridor of a visited room (the
  oracle walks towards it, and the option fails unless it is next door);
- otherwise any room of the map.

An episode ends on reaching the target room or after ``max_subgoals`` high-level steps.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Callable, Iterator, Optional, Union

import numpy as np

from hilp.logic.transitions import Transition

from .env import RoomEnv
from .maps import RoomMap
from .oracle import OraclePolicy
from .subtask import DEFAULT_BUDGET, run_subtask

P_LATTICE = 0.6
P_KNOWN = 0.25
MAX_SUBGOALS = 100


def choose_subgoal(env: RoomEnv, rng: np.random.Generator) -> int:
    """A subgoal room drawn by the explorer's mix (see the module docstring)."""
    u = env.unwrapped
    lay = u.layout
    draw = rng.random()
    if draw < P_LATTICE:
        pool = u.map.lattice_neighbours(u.room)
    elif draw < P_LATTICE + P_KNOWN:
        visited = u.visited_rooms
        pool = sorted(visited | {ps.to for x in visited for ps in lay.passages[x]})
    else:
        pool = list(range(1, lay.n_rooms + 1))
    return int(pool[int(rng.integers(len(pool)))])


def record(
    source: Union[str, Path, RoomMap],
    episodes: int = 20,
    seed: int = 0,
    noise: float = 0.0,
    on_episode: Optional[Callable[[], None]] = None,
    *,
    trials: int = 1,
    max_subgoals: int = MAX_SUBGOALS,
    budget: int = DEFAULT_BUDGET,
) -> Iterator[Transition]:
    """Transitions of ``episodes`` explorer episodes on a map (a built-in name, a path or a RoomMap); seeded.

    Each transition carries ``episode``, ``reward``, ``steps`` and ``env="room:<map name>"``;
    ``on_episode()`` is called after each episode. The map is loaded (and validated) before the
    first transition is asked for, so a bad map fails at once.
    """
    env = RoomEnv(map=source)
    return _episodes(env, episodes, seed, noise, on_episode, trials, max_subgoals, budget)


def _episodes(env, episodes, seed, noise, on_episode, trials, max_subgoals, budget) -> Iterator[Transition]:
    rng = np.random.default_rng(seed)
    oracle = OraclePolicy(env)
    name = f"room:{env.map.name}"
    for episode in range(episodes):
        env.reset(seed=int(rng.integers(2**31)))
        for _ in range(max_subgoals):
            room = choose_subgoal(env, rng)
            t = run_subtask(env, room, oracle, trials=trials, budget=budget, noise=noise, rng=rng)
            yield replace(t, episode=episode, env=name)
            if env.terminated:
                break
        if on_episode is not None:
            on_episode()

"""The room domain: ``hilp/Room-v0`` as the rest of hilp sees it (:class:`hilp.agents.domain.Domain`).

A world is a room map (``train``, ``test1``, ``test2`` or a map file, ``docs/room.md``). Subgoals
are ``reach_room(Y)``; a trial ends when the robot leaves its room — successful iff it entered Y,
so a subgoal is one corridor away, as the paper's ``Connect`` rule has it.

The option is one goal-conditioned DQN shared by every subgoal (:mod:`hilp.agents.options`), the
target's relative position as input: the robot plane of the observation (where in its room's 5×5
view the robot stands) followed by seven goal features — the one-hot of the direction (up, right,
down, left) of the subgoal room from the current room on the room lattice, all zero when Y is not a
lattice neighbour; and, read off the observation's corridor and lock planes, the robot's offset
(rows, columns, in quarter-views) to the opening on the wall facing Y, with a flag saying whether
the view shows one. Corridors and locks are both openings to it: whether the held key opens a lock
is the high level's business, and its rules'. (With the full 381-long observation as input the
option took two to three times the steps to cross corridors reliably and had to learn every lock
afresh, since the lock and key planes made each room look new; figures in ``docs/train.md``.)

The option's initiation set is the states whose input shows an opening toward its subgoal: where
the subgoal room is not a lattice neighbour or the wall facing it shows no opening, it does not
start (a failed trial of no step), since walking into a wall for the whole budget would only cost
environment steps. The oracle of ``hilp record`` (:mod:`hilp.envs.room.oracle`) always starts.

Hindsight (``hindsight``): a learning trial that leaves the room into another neighbouring room
than its subgoal is stored again, relabelled with that room as the goal (Andrychowicz et al. 2017).
The high level ignores ``visited`` events (see :mod:`hilp.agents.high_level`).
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Optional

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers the environments)
from hilp.envs.room.constants import COLORS, PLANE_CELLS, PLANE_CORRIDOR, PLANE_LOCK, PLANE_ROBOT, VIEW
from hilp.envs.room.layout import goal_room
from hilp.envs.room.maps import BUILTIN_MAPS
from hilp.logic.errors import InputError
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, atom

from ..domain import Step, SubgoalOffer, TrialLog

N_GOAL_FEATURES = 7
_DIRS = ((-1, 0), (0, 1), (1, 0), (0, -1))
N_ACTIONS = 4
_CORRIDOR = slice(PLANE_CORRIDOR * PLANE_CELLS, (PLANE_CORRIDOR + 1) * PLANE_CELLS)
_LOCKS = np.arange(PLANE_LOCK * PLANE_CELLS, (PLANE_LOCK + len(COLORS)) * PLANE_CELLS).reshape(len(COLORS), PLANE_CELLS)
_ROBOT = slice(PLANE_ROBOT * PLANE_CELLS, (PLANE_ROBOT + 1) * PLANE_CELLS)
# The option's input: the robot plane, then the goal features.
_IN_ROBOT = slice(0, PLANE_CELLS)
_GOAL = PLANE_CELLS
N_INPUTS = _GOAL + N_GOAL_FEATURES
# Cells of the view's edge facing each direction (up, right, down, left), row-major indices.
_EDGES = (
    np.arange(VIEW),
    np.arange(VIEW) * VIEW + VIEW - 1,
    (VIEW - 1) * VIEW + np.arange(VIEW),
    np.arange(VIEW) * VIEW,
)
# The random explorer of hilp record: a lattice neighbour with P_LATTICE, a known room with P_KNOWN.
P_LATTICE = 0.6
P_KNOWN = 0.25


@dataclass(frozen=True)
class RoomSettings:
    budget: int = 12  # low-level steps one trial of the option may take (crossing a room and its corridor takes at most 6)
    hindsight: bool = True  # store trials that end in another neighbouring room again, relabelled with that room as the goal


def has_opening(x: np.ndarray) -> bool:
    """The option's initiation set: its input shows an opening in the wall facing the subgoal room."""
    return bool(x[_GOAL + 6])


class RoomOracle:
    """The oracle low level (:class:`hilp.envs.room.oracle.OraclePolicy`) as a :class:`Policy`."""

    reads_input = False

    def __init__(self, env):
        from hilp.envs.room.oracle import OraclePolicy

        self.oracle = OraclePolicy(env)
        self.room = 0

    def begin(self, subgoal: Atom, x) -> bool:
        self.room = goal_room(subgoal)
        return True

    def act(self, x, rng, explore: bool, epsilon):
        return self.oracle(None, self.room)


class RoomDomain:
    """The room environment as the hierarchy sees it (see the module docstring)."""

    name = "room"
    env_id = "hilp/Room-v0"
    Settings = RoomSettings
    worlds = BUILTIN_MAPS
    default_world = "train"
    world_help = f"room map: a built-in name ({', '.join(BUILTIN_MAPS)}) or a map file (docs/room.md)"
    ignore = ("visited",)
    fixed_world = True  # one map: what was seen in one episode holds in the next
    record_budget = 100  # hilp record: the oracle's steps per trial
    doubted_trials = 0  # K trials for every attempt: a failed one costs at most K × 12 steps
    record_subgoals = 100  # hilp record: attempts per episode at most

    def __init__(self, world: str = "train", settings: Optional[RoomSettings] = None):
        self.settings = settings or RoomSettings()
        self.env = gym.make(self.env_id, **self.env_kwargs(world, self.settings))
        self.u = self.env.unwrapped
        self.world = self.u.map.name
        self.signature = Signature.from_file(self.rules_dir() / "signature.lp")
        self.budget = int(self.settings.budget)
        self._offer = SubgoalOffer(self.signature)
        lay = self.u.layout
        cols = (lay.width - 1) // 4
        self._pos = [(0, 0)] + [divmod(x - 1, cols) for x in range(1, lay.n_rooms + 1)]
        self._start = self._target = 0
        self._direction = -1
        self._obs: Optional[np.ndarray] = None
        self._seen: Optional[list] = None

    @classmethod
    def rules_dir(cls) -> Path:
        return Path(str(resources.files("hilp.rules").joinpath("room")))

    @classmethod
    def env_kwargs(cls, world: str, settings: Optional[RoomSettings] = None) -> dict:
        return {"map": world}

    # -- labelling -------------------------------------------------------------------------------
    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        return self.u.symbolic_state()

    def state(self) -> frozenset:
        return self.u.symbolic_state()

    @property
    def goal(self) -> frozenset:
        return frozenset((self.u.goal,))

    @property
    def truncated(self) -> bool:
        return False  # no episode limit of its own: T_max high-level steps bound an episode

    @property
    def solved(self) -> bool:
        return self.u.terminated

    def subgoals(self, state: frozenset, known: frozenset = frozenset()) -> list:
        """``reach_room`` of the rooms named in the state (and in ``known`` extra facts); cached."""
        return self._offer(state, known)

    def save(self):
        return self.u.get_state()

    def restore(self, saved) -> None:
        self.u.set_state(saved)

    # -- one trial -------------------------------------------------------------------------------
    def direction(self, here: int, goal: int) -> int:
        """Index into up, right, down, left of ``goal`` seen from ``here`` on the lattice, or -1."""
        (r0, c0), (r1, c1) = self._pos[here], self._pos[goal]
        d = (r1 - r0, c1 - c0)
        return _DIRS.index(d) if d in _DIRS else -1

    def begin(self, subgoal: Atom) -> None:
        u = self.u
        self._start, self._target = u.room, goal_room(subgoal)
        self._direction = self.direction(self._start, self._target)
        self._obs = u.observation()
        self._seen = [self._obs] if self.settings.hindsight else None

    def option_input(self, subgoal: Atom) -> np.ndarray:
        return self.net_input(self._obs, self._direction)

    def step(self, action) -> Step:
        u = self.u
        obs, r, _, _, _ = u.step(action)
        self._obs = obs
        if self._seen is not None:
            self._seen.append(obs)
        return Step(r, u.room != self._start, u.room == self._target)

    def net_input(self, obs: np.ndarray, direction: int) -> np.ndarray:
        """The option network's input: the robot's place in the observation and the goal features."""
        x = np.zeros(N_INPUTS, dtype=np.float32)
        x[_IN_ROBOT] = obs[_ROBOT]
        if direction >= 0:
            x[_GOAL + direction] = 1.0
            robot = np.flatnonzero(obs[_ROBOT])
            edge = _EDGES[direction]
            opening = np.flatnonzero((obs[_CORRIDOR][edge] != 0) | (obs[_LOCKS][:, edge] != 0).any(axis=0))
            if len(robot) and len(opening):
                (rr, rc), (orow, ocol) = divmod(int(robot[0]), VIEW), divmod(int(edge[opening[0]]), VIEW)
                x[_GOAL + 4] = (orow - rr) / 4.0
                x[_GOAL + 5] = (ocol - rc) / 4.0
                x[_GOAL + 6] = 1.0
        return x

    def relabel(self, option, trial: TrialLog) -> None:
        """Hindsight: a trial that left into another room is stored again with that room as its goal."""
        room = self.u.room
        if self._seen is None or room == self._start:
            return
        direction = self.direction(self._start, room)
        if direction < 0:
            return
        xs = [self.net_input(o, direction) for o in self._seen]
        last = len(trial.actions) - 1
        for i, a in enumerate(trial.actions):
            option.remember(xs[i], a, option.eta if i == last else -1.0, xs[i + 1], i == last)

    # -- the low level ---------------------------------------------------------------------------
    def oracle(self) -> RoomOracle:
        return RoomOracle(self.env)

    def make_option(self, config, seed: int):
        """The shared goal-conditioned DQN option over this domain's input, started where it shows an opening."""
        from hilp.agents.options import DQNOption

        return DQNOption(N_INPUTS, N_ACTIONS, config, seed, initiation=has_opening)

    def pretrain(self, option, steps: int, seed: int, progress=None) -> int:
        if steps:
            raise InputError("--pretrain", "the room domain has no option pre-training")
        return 0

    # -- hilp record and hilp render -------------------------------------------------------------
    def explore(self, rng: np.random.Generator) -> Atom:
        """A subgoal drawn near what is known, so that a log holds both successes and failures: with
        P_LATTICE a lattice neighbour (a corridor may or may not join them, and a lock may bar it);
        with P_KNOWN a room known so far (visited, or behind a corridor of a visited room: the oracle
        walks towards it and fails unless it is next door); otherwise any room of the map."""
        u = self.u
        lay = u.layout
        draw = rng.random()
        if draw < P_LATTICE:
            pool = u.map.lattice_neighbours(u.room)
        elif draw < P_LATTICE + P_KNOWN:
            visited = u.visited_rooms
            pool = sorted(visited | {ps.to for x in visited for ps in lay.passages[x]})
        else:
            pool = list(range(1, lay.n_rooms + 1))
        return atom("reach_room", int(pool[int(rng.integers(len(pool)))]))

    @classmethod
    def render_png(cls, world: str, path: str, seed: int = 0) -> None:
        from hilp.envs.room.render import render_png

        render_png(world, path, seed=seed)

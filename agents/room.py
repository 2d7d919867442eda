"""The subtask solver of the room domain: ``reach_room(Y)`` attempted K times by a learned option.

It follows :func:`hilp.envs.room.subtask.run_subtask` exactly — K trials from one saved world state
(``get_state``/``set_state``), a trial ends when the robot leaves its room (success iff it entered
Y) or at the step budget, the first success is kept, the world is restored when none succeeds — but
drives the learned option itself, so that every low-level step feeds the option's replay with the
intrinsic reward of eq. (1).

The option is goal-conditioned (:mod:`hilp.agents.options`), the target's relative position as
input: the network reads the 381-long observation followed by seven goal features — the one-hot of
the direction (up, right, down, left) of the subgoal room from the current room on the room
lattice, all zero when Y is not a lattice neighbour (a subgoal the option cannot achieve: it ends
in another room or at the budget); and, read off the observation's corridor and lock planes, the
robot's offset (rows, columns, in quarter-views) to the opening on the wall facing Y with a flag
saying whether the view shows one.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers the environments)
from hilp.envs.room.constants import COLORS, OBS_SIZE, PLANE_CELLS, PLANE_CORRIDOR, PLANE_LOCK, PLANE_ROBOT, VIEW
from hilp.envs.room.subtask import goal_room
from hilp.logic.plan import offered_subgoals
from hilp.logic.resources import shipped
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom
from hilp.logic.transitions import Transition

N_GOAL_FEATURES = 7
_DIRS = ((-1, 0), (0, 1), (1, 0), (0, -1))
N_ACTIONS = 4
_CORRIDOR = slice(PLANE_CORRIDOR * PLANE_CELLS, (PLANE_CORRIDOR + 1) * PLANE_CELLS)
_LOCKS = np.arange(PLANE_LOCK * PLANE_CELLS, (PLANE_LOCK + len(COLORS)) * PLANE_CELLS).reshape(len(COLORS), PLANE_CELLS)
_ROBOT = slice(PLANE_ROBOT * PLANE_CELLS, (PLANE_ROBOT + 1) * PLANE_CELLS)
# Cells of the view's edge facing each direction (up, right, down, left), row-major indices.
_EDGES = (
    np.arange(VIEW),
    np.arange(VIEW) * VIEW + VIEW - 1,
    (VIEW - 1) * VIEW + np.arange(VIEW),
    np.arange(VIEW) * VIEW,
)
IGNORE = ("visited",)
"""Event predicates the high-level Q table does not key on (see :mod:`hilp.agents.high_level`)."""


@dataclass(frozen=True)
class Attempt:
    """One subtask attempt: the transition, one bool per trial, the successful trial's return."""

    transition: Transition
    outcomes: tuple
    success_reward: float
    goal_reached: bool


class RoomDomain:
    """The room environment as the hierarchy sees it: symbolic states, subgoals, attempts."""

    name = "room"
    ignore = IGNORE

    def __init__(self, map: str = "train", budget: int = 12):
        self.env = gym.make("hilp/Room-v0", map=map)
        self.u = self.env.unwrapped
        self.map_name = self.u.map.name
        self.signature = Signature.from_file(shipped("room", "signature.lp"))
        self.budget = int(budget)
        lay = self.u.layout
        cols = (lay.width - 1) // 4
        self._pos = [(0, 0)] + [divmod(x - 1, cols) for x in range(1, lay.n_rooms + 1)]
        self.n_inputs = self.u.observation_space.shape[0] + N_GOAL_FEATURES
        self.n_actions = N_ACTIONS

    # -- the high level's view -------------------------------------------------------------------
    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        return self.u.symbolic_state()

    def state(self) -> frozenset:
        return self.u.symbolic_state()

    @property
    def goal(self) -> Atom:
        return self.u.goal

    def offered(self, state: frozenset, known: frozenset = frozenset()) -> list:
        """Subgoals over the rooms named in the state (and in ``known`` extra facts)."""
        return offered_subgoals(state, self.signature, known)

    # -- the low level ---------------------------------------------------------------------------
    def direction(self, here: int, goal: int) -> int:
        """Index into up, right, down, left of ``goal`` seen from ``here`` on the lattice, or -1."""
        (r0, c0), (r1, c1) = self._pos[here], self._pos[goal]
        d = (r1 - r0, c1 - c0)
        return _DIRS.index(d) if d in _DIRS else -1

    def net_input(self, obs: np.ndarray, direction: int) -> np.ndarray:
        """The option network's input: the observation and the goal features."""
        x = np.zeros(self.n_inputs, dtype=np.float32)
        x[:OBS_SIZE] = obs
        if direction >= 0:
            x[OBS_SIZE + direction] = 1.0
            robot = np.flatnonzero(obs[_ROBOT])
            edge = _EDGES[direction]
            opening = np.flatnonzero((obs[_CORRIDOR][edge] != 0) | (obs[_LOCKS][:, edge] != 0).any(axis=0))
            if len(robot) and len(opening):
                (rr, rc), (orow, ocol) = divmod(int(robot[0]), VIEW), divmod(int(edge[opening[0]]), VIEW)
                x[OBS_SIZE + 4] = (orow - rr) / 4.0
                x[OBS_SIZE + 5] = (ocol - rc) / 4.0
                x[OBS_SIZE + 6] = 1.0
        return x

    def attempt(self, subgoal: Atom, option, trials: int, rng: np.random.Generator, eta: float, learn: bool = True, epsilon=None) -> Attempt:
        """Up to ``trials`` trials of the option for ``subgoal`` from the current state."""
        u = self.u
        room = goal_room(subgoal)
        saved = u.get_state()
        state = u.symbolic_state()
        steps, reward, outcomes, success_reward = 0, 0.0, [], 0.0
        for k in range(trials):
            if k:
                u.set_state(saved)
            ok, n, r = self._trial(room, option, rng, eta, learn, None if epsilon is None else epsilon(k, trials))
            steps += n
            reward += r
            outcomes.append(ok)
            if ok:
                success_reward = r
                break
        success = outcomes[-1]
        if success:
            next_state = u.symbolic_state()
        else:
            u.set_state(saved)
            next_state = state
        total = int(reward) if float(reward).is_integer() else reward
        t = Transition(state, subgoal, next_state, success, total, steps, env=f"room:{self.map_name}")
        return Attempt(t, tuple(outcomes), success_reward, bool(success and u.terminated))

    def _trial(self, room: int, option, rng, eta: float, learn: bool, epsilon) -> tuple:
        u = self.u
        start = u.room
        direction = self.direction(start, room)
        x = self.net_input(u.observation(), direction)
        steps, ret = 0, 0.0
        while steps < self.budget:
            a = option.act(x, rng, explore=learn, epsilon=epsilon)
            obs, r, _, _, _ = u.step(a)
            steps += 1
            ret += r
            left = u.room != start
            success = u.room == room
            x2 = self.net_input(obs, direction)
            if learn:
                option.observe(x, a, eta if success else r, x2, 1.0 if left else 0.0, rng)
            if left:
                return success, steps, ret
            x = x2
        return False, steps, ret

"""The subtask solver of the room domain: ``reach_room(Y)`` attempted K times by a learned option.

It follows :func:`hilp.envs.room.subtask.run_subtask` exactly — K trials from one saved world state
(``get_state``/``set_state``), a trial ends when the robot leaves its room (success iff it entered
Y) or at the step budget, the first success is kept, the world is restored when none succeeds — but
drives the learned option itself, so that every low-level step feeds the option's replay with the
intrinsic reward of eq. (1).

The option is goal-conditioned (:mod:`hilp.agents.options`), the target's relative position as
input: the network reads the robot plane of the observation (where in its room's 5×5 view the
robot stands) followed by seven goal features — the one-hot of the direction (up, right, down,
left) of the subgoal room from the current room on the room lattice, all zero when Y is not a
lattice neighbour; and, read off the observation's corridor and lock planes, the robot's offset
(rows, columns, in quarter-views) to the opening on the wall facing Y, with a flag saying whether
the view shows one. Corridors and locks are both openings to it: whether the held key opens a lock
is the high level's business, and its rules'. (With the full 381-long observation as input the
option took two to three times the steps to cross corridors reliably and had to learn every lock
afresh, since the lock and key planes made each room look new; ``benchmarks`` figures in
``docs/train.md``.)

The option gives up at once (a failed trial of no step) when the subgoal room is not a lattice
neighbour or the wall facing it shows no opening (``give_up``): what it sees says that it cannot
get there, and walking into a wall for the whole budget would only cost environment steps. The
lock question (does the held key open it?) is left to the trial, and so to the rules learned from
its outcome.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import hilp.envs  # noqa: F401  (registers the environments)
from hilp.envs.room.constants import COLORS, PLANE_CELLS, PLANE_CORRIDOR, PLANE_LOCK, PLANE_ROBOT, VIEW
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
# The option's input: the robot plane, then the goal features.
_IN_ROBOT = slice(0, PLANE_CELLS)
_GOAL = PLANE_CELLS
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


def give_up(x: np.ndarray) -> bool:
    """True when the option's input says its subgoal cannot be reached from here: no lattice
    direction (not a neighbouring room) or no opening in the view's wall facing it."""
    return not x[_GOAL + 6]


class RoomDomain:
    """The room environment as the hierarchy sees it: symbolic states, subgoals, attempts."""

    name = "room"
    ignore = IGNORE

    def __init__(self, map: str = "train", budget: int = 12, hindsight: bool = True):
        self.env = gym.make("hilp/Room-v0", map=map)
        self.u = self.env.unwrapped
        self.map_name = self.u.map.name
        self.signature = Signature.from_file(shipped("room", "signature.lp"))
        self.budget = int(budget)
        self._offered: dict = {}
        self.hindsight = bool(hindsight)  # relabel trials that end in another neighbouring room
        lay = self.u.layout
        cols = (lay.width - 1) // 4
        self._pos = [(0, 0)] + [divmod(x - 1, cols) for x in range(1, lay.n_rooms + 1)]
        self.n_inputs = _GOAL + N_GOAL_FEATURES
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
        """Subgoals over the rooms named in the state (and in ``known`` extra facts); cached."""
        key = (state, known)
        out = self._offered.get(key)
        if out is None:
            if len(self._offered) > 100000:
                self._offered.clear()
            out = self._offered[key] = offered_subgoals(state, self.signature, known)
        return list(out)

    # -- the low level ---------------------------------------------------------------------------
    def make_option(self, config, seed: int):
        """The shared goal-conditioned DQN option over this domain's network input."""
        from .options import DQNOption

        return DQNOption(self.n_inputs, self.n_actions, config, seed)

    def direction(self, here: int, goal: int) -> int:
        """Index into up, right, down, left of ``goal`` seen from ``here`` on the lattice, or -1."""
        (r0, c0), (r1, c1) = self._pos[here], self._pos[goal]
        d = (r1 - r0, c1 - c0)
        return _DIRS.index(d) if d in _DIRS else -1

    def net_input(self, obs: np.ndarray, direction: int) -> np.ndarray:
        """The option network's input: the robot's place in the observation and the goal features."""
        x = np.zeros(self.n_inputs, dtype=np.float32)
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
        if give_up(x):
            return False, 0, 0.0
        seen = [u.observation()] if learn and self.hindsight else None
        actions = []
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
                if seen is not None:
                    seen.append(obs)
                    actions.append(a)
            if left:
                if seen is not None and not success:
                    self._relabel(option, seen, actions, self.direction(start, u.room), eta)
                return success, steps, ret
            x = x2
        return False, steps, ret

    def _relabel(self, option, seen: list, actions: list, direction: int, eta: float) -> None:
        """Hindsight: the trial's steps again, as if the room it ended in had been the subgoal."""
        if direction < 0:
            return
        xs = [self.net_input(o, direction) for o in seen]
        last = len(actions) - 1
        for i, a in enumerate(actions):
            option.remember(xs[i], a, eta if i == last else -1.0, xs[i + 1], 1.0 if i == last else 0.0)

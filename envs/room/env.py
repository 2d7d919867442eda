"""``hilp/Room-v0``: the paper's key-and-lock room environment (Section 5.1, Appendix C)."""

from __future__ import annotations

from typing import NamedTuple, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hilp.logic.terms import Atom

from .constants import COLORS, NO_COLOR, OBS_SIZE, REWARD_STEP, REWARD_TARGET
from .layout import Layout
from .maps import load_map


class RoomState(NamedTuple):
    """Everything that changes within an episode; :meth:`RoomEnv.set_state` restores it exactly."""

    cell: int
    room: int
    held: int  # colour id, or NO_COLOR
    visited: int  # bit mask: bit x set when room x was visited
    terminated: bool


class RoomEnv(gym.Env):
    """
    ## Description

    A grid of rooms, each 3×3 free cells, separated by one-cell walls. A corridor is a gap in the
    wall between two adjacent rooms; a lock on a corridor lets the robot through only while it
    holds the key of the lock's colour. Keys lie in rooms and are picked up when the robot enters
    the room that holds one; the robot holds one key at a time (picking up a key drops the one
    held, which is gone). A room's key stays where it is, so entering the room again picks it up
    again, and passing a lock does not use the key up. A key in the start room is picked up at
    reset. The task is to reach the target room, given symbolically as ``info["goal"]``, e.g.
    ``"reach_room(16)"``. Maps are text files (``docs/room.md``); built-in maps: ``train``,
    ``test1``, ``test2``.

    The robot sees only its current room (partial observability, as in the paper). Its symbolic
    state L(s), the atoms of ``rules/room/signature.lp`` with properties as observed so far, is
    :meth:`symbolic_state`; :mod:`hilp.agents.domains.room` runs options between such states.

    ## Action Space

    ``Discrete(4)``: 0 up, 1 right, 2 down, 3 left. Moving into a wall, or into a lock without its
    key, leaves the robot where it is.

    ## Observation Space

    ``Box(0, 1, (381,), int8)``, the robot's view of its current room, flattened: 15 planes of the
    room's 5×5 block (the 3×3 room and the walls around it), row-major, then the held key.

    | index | meaning |
    |---|---|
    | 0–24 | wall |
    | 25–49 | open corridor |
    | 50–199 | lock, one plane per colour (red, green, blue, yellow, purple, orange) |
    | 200–349 | key lying in the room, one plane per colour |
    | 350–374 | the robot |
    | 375–380 | the key held, one-hot over the colours (all zero: none) |

    The current room is the last room whose 3×3 interior the robot stood in; on a corridor cell
    the robot is still in it (the corridor lies on the block's edge).

    ``info`` from ``reset`` and ``step``: ``"goal"``, the task's goal atom as text, ``"room"``,
    the current room, and ``"is_success"``, whether the target room has been reached (as robot
    navigation's, and as Stable-Baselines3's success-rate logging reads it).

    ## Rewards

    −1 for every step; +100 more on the step that enters the target room.

    ## Episode End

    Terminated when the robot enters the target room. Truncated by gymnasium's ``TimeLimit`` at
    ``max_episode_steps`` (500 for ``hilp/Room-v0``).

    ## Arguments

    ``gym.make("hilp/Room-v0", map="train", render_mode=None, tile_size=8)``: ``map`` is a built-in
    map name or a path to a map file (validated on load: errors name line:column);
    ``render_mode`` is ``"rgb_array"`` (the whole map, unvisited rooms dimmed, ``tile_size`` pixels
    per cell) or ``"ansi"`` (text).

    ## Version History

    - v0: initial version; ``info["is_success"]`` added later (no change to observations or rewards).
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 8}

    def __init__(self, map: str = "train", render_mode: Optional[str] = None, tile_size: int = 8):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.map = load_map(map)
        self.layout = Layout(self.map)
        self.render_mode = render_mode
        self.tile_size = int(tile_size)
        self.action_space = spaces.Discrete(4)
        self.observation_space = spaces.Box(0, 1, shape=(OBS_SIZE,), dtype=np.int8)
        lay = self.layout
        self._dest, self._lock_of, self._room_of, self._key_of_room = lay.dest, lay.lock_of, lay.room_of, lay.key_of_room
        self._target_room = lay.target_room
        self._goal_text = f"reach_room({lay.target_room})"
        self._set(RoomState(lay.start, lay.start_room, NO_COLOR, 0, False))

    # -- gymnasium API ---------------------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        lay = self.layout
        room = lay.start_room
        self._set(RoomState(lay.start, room, lay.key_of_room[room], 1 << room, False))
        return self._get_obs(), self._get_info()

    def step(self, action):
        a = int(action)
        if not 0 <= a < 4:
            raise ValueError(f"action must be 0, 1, 2 or 3, got {action!r}")
        p = self._cell
        q = self._dest[4 * p + a]
        lock = self._lock_of[q]
        if lock != NO_COLOR and lock != self._held:
            q = p
        self._cell = q
        reward = REWARD_STEP
        terminated = False
        room = self._room_of[q]
        if room and room != self._room:
            self._room = room
            self._visited |= 1 << room
            key = self._key_of_room[room]
            if key != NO_COLOR:
                self._held = key
            if room == self._target_room:
                reward += REWARD_TARGET
                terminated = True
        self._terminated = self._terminated or terminated
        return self._get_obs(), reward, terminated, False, self._get_info()

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' or 'ansi' to the constructor")
            return None
        from .render import env_ansi, env_rgb

        if self.render_mode == "rgb_array":
            return env_rgb(self, self.tile_size)
        if self.render_mode == "ansi":
            return env_ansi(self)
        raise ValueError(f"unknown render_mode {self.render_mode!r}")

    # -- helpers ---------------------------------------------------------------------------------

    def _get_obs(self) -> np.ndarray:
        lay = self.layout
        obs = lay.static_obs[self._room].copy()
        obs[lay.robot_index(self._room, self._cell)] = 1
        if self._held != NO_COLOR:
            obs[lay.held_index(self._held)] = 1
        return obs

    def _get_info(self) -> dict:
        return {"goal": self._goal_text, "room": self._room, "is_success": self._terminated}

    def _set(self, s: RoomState) -> None:
        self._cell, self._room, self._held, self._visited, self._terminated = s

    # -- the symbolic side and the subtask interface ---------------------------------------------

    def get_state(self) -> RoomState:
        """The world's state, for :meth:`set_state` (trials of one subtask start from the same state)."""
        return RoomState(self._cell, self._room, self._held, self._visited, self._terminated)

    def set_state(self, state: RoomState) -> None:
        self._set(RoomState(*state))

    def observation(self) -> np.ndarray:
        """The current observation, as ``reset`` and ``step`` return it."""
        return self._get_obs()

    def symbolic_state(self) -> frozenset:
        """L(s): ``reach_room`` of the current room, ``visited``, ``has_key_color`` and the properties
        (``connect``, ``lock``, ``room_has_key_color``) of every room visited so far, corridors listed
        in both directions."""
        return self.layout.label(self._room, self._visited, self._held)

    @property
    def goal(self) -> Atom:
        """The task's goal atom, ``reach_room(T)`` for the target room T."""
        return self.layout.reach_atom[self._target_room]

    @property
    def room(self) -> int:
        """The robot's current room (1-based, row-major)."""
        return self._room

    @property
    def cell(self) -> tuple:
        """The robot's cell as (row, column)."""
        return divmod(self._cell, self.layout.width)

    @property
    def held_key(self) -> Optional[str]:
        """The colour of the key held, or None."""
        return COLORS[self._held] if self._held != NO_COLOR else None

    @property
    def visited_rooms(self) -> frozenset:
        return frozenset(x for x in range(1, self.layout.n_rooms + 1) if self._visited >> x & 1)

    @property
    def terminated(self) -> bool:
        """Whether the robot has entered the target room (the episode's end)."""
        return self._terminated

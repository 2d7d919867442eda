"""``hilp/MiniGrid-v0``: a registered MiniGrid env with hilp's bookkeeping of what the agent has seen."""

from __future__ import annotations

import copy
from typing import Optional

import gymnasium as gym
import numpy as np

from hilp.logic.errors import InputError

from .labels import START, Memory, label

# Attributes of a MiniGrid env that are not the world: spaces, rendering, the spec.
_NOT_WORLD = frozenset({"action_space", "observation_space", "spec", "window", "clock", "metadata", "render_mode", "_np_random", "_np_random_seed"})


def check_world(world: str) -> None:
    """An :class:`InputError` unless ``world`` is a registered MiniGrid env id (nothing is built)."""
    if not world.startswith("MiniGrid-") or world not in gym.registry:
        known = sorted(k for k in gym.registry if k.startswith("MiniGrid-"))
        raise InputError(world, f"not a registered MiniGrid env id (e.g. {', '.join(known[:3])}, ...; {len(known)} in all)")


def make_inner(world: str):
    """The registered MiniGrid env ``world``, unwrapped; an :class:`InputError` for any other id."""
    check_world(world)
    return gym.make(world).unwrapped


class LabelledMiniGrid(gym.Env):
    """A registered MiniGrid env, stepped as it is, that remembers what its agent has seen.

    ## Description
    The env ``world`` (a MiniGrid id such as ``MiniGrid-DoorKey-8x8-v0``) runs unchanged: the same
    actions, observations, rewards and time limit (MiniGrid's own ``max_steps``, which truncates).
    Beside it, a :class:`~hilp.envs.minigrid.labels.Memory` records the cells the agent has seen and
    names the objects in them, and ``place`` is the last object the agent reached (``start`` until
    then), which the domain sets; :meth:`symbolic_state` is the labelling L(s) of docs/minigrid.md.
    ``image`` is the image of MiniGrid's last observation (what ``gen_obs()`` would give now, saved
    and restored with the world), which the memory and the option's input read instead of computing
    the view again.
    ``reset`` ends with the agent turned once around (four ``left`` steps, counted in MiniGrid's
    ``step_count``), since subgoals can only name what has been seen.

    ## Action Space, Observation Space, Rewards, Episode End
    MiniGrid's: ``Discrete(7)`` (left, right, forward, pickup, drop, toggle, done); a dict of the
    7×7×3 egocentric ``image``, ``direction`` and ``mission``; ``1 - 0.9 * steps / max_steps`` on
    success; terminated on success (or lava), truncated at ``max_steps``.

    ## Arguments
    ``world``: the MiniGrid env id.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, world: str = "MiniGrid-DoorKey-8x8-v0", render_mode: Optional[str] = None):
        self.world = world
        self.inner = make_inner(world)
        self.inner.render_mode = render_mode
        self.render_mode = render_mode
        self.action_space = self.inner.action_space
        self.observation_space = self.inner.observation_space
        self.memory: Optional[Memory] = None
        self.image: Optional[np.ndarray] = None  # the image of MiniGrid's last observation: what gen_obs() gives now
        self.place = START
        self.terminated = self.truncated = False
        self.last_reward = 0.0

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        obs, info = self.inner.reset(seed=seed)
        self.memory = Memory(self.inner)
        for _ in range(4):  # look around once: subgoals name only what has been seen
            obs, *_ = self.inner.step(self.inner.actions.left)
            self.memory.observe(self.inner, obs["image"])
        self.image = obs["image"]
        self.place = START
        self.terminated = self.truncated = False
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.inner.step(action)
        self.image = obs["image"]
        self.memory.observe(self.inner, self.image)
        self.terminated |= terminated
        self.truncated |= truncated
        self.last_reward = float(reward)
        return obs, reward, terminated, truncated, info

    def render(self):
        return self.inner.render()

    def symbolic_state(self) -> frozenset:
        return label(self.inner, self.memory, self.place)

    @property
    def target(self) -> Optional[str]:
        """The name of the mission's object (the goal square or the object to pick up)."""
        return self.memory.target

    # -- the world, saved and restored -------------------------------------------------------------
    def get_state(self):
        world = {k: v for k, v in vars(self.inner).items() if k not in _NOT_WORLD}
        return copy.deepcopy(world), self.memory.copy(), self.place, self.terminated, self.truncated, self.image.copy()

    def set_state(self, saved) -> None:
        world, memory, self.place, self.terminated, self.truncated, image = saved
        vars(self.inner).update(copy.deepcopy(world))
        self.memory = memory.copy()
        self.image = image.copy()

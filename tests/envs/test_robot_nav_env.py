"""RobotNavEnv follows gymnasium's conventions: check_env, seeded determinism, render, pickling."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hilp.envs  # noqa: F401  (registers hilp/RobotNav-v0)
from hilp.envs.robot_nav.env import GOAL_SIZE, RobotNavEnv
from hilp.envs.robot_nav.layout import BUILT_IN
from hilp.envs.robot_nav.sensors import OBS_SIZE, OBS_SLICES

ENV_ID = "hilp/RobotNav-v0"


def rollout(env, seed: int, n: int = 200):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [(obs.copy(), info)]
    for a in rng.uniform(-1, 1, size=(n, 2)).astype(np.float32):
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs.copy(), reward, terminated, truncated, info))
        if terminated or truncated:
            obs, info = env.reset()
    return out


def same(a, b) -> bool:
    return len(a) == len(b) and all(
        all(np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y for x, y in zip(s, t)) for s, t in zip(a, b)
    )


@pytest.mark.parametrize("name", BUILT_IN)
def test_check_env_passes(name):
    check_env(gym.make(ENV_ID, layout=name).unwrapped, skip_render_check=True)


def test_check_env_passes_with_rgb_array_rendering():
    check_env(gym.make(ENV_ID, layout="train", render_mode="rgb_array").unwrapped)


@pytest.mark.parametrize("name", BUILT_IN)
def test_seeded_rollouts_reproduce(name):
    assert same(rollout(gym.make(ENV_ID, layout=name), seed=7), rollout(gym.make(ENV_ID, layout=name), seed=7))


def test_different_seeds_place_the_world_differently():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    first = env.placement.centres.copy()
    env.reset(seed=1)
    assert not np.allclose(first, env.placement.centres)


@pytest.mark.parametrize("name", BUILT_IN)
def test_rgb_array_frame_shows_arena_and_circles(name):
    env = gym.make(ENV_ID, layout=name, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    colours = {tuple(p) for p in frame.reshape(-1, 3)[::7]}
    assert (220, 45, 45) in colours  # a red circle is drawn


def test_render_without_mode_returns_none():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    with pytest.warns(UserWarning):
        assert env.render() is None


def test_unknown_render_mode_is_refused():
    with pytest.raises(ValueError, match="render_mode"):
        RobotNavEnv("train", render_mode="human")


@pytest.mark.parametrize("name", BUILT_IN)
def test_pickled_env_continues_identically(name):
    env = RobotNavEnv(name)
    env.reset(seed=3)
    for _ in range(10):
        env.step(np.array([0.5, 0.2], dtype=np.float32))
    copy = pickle.loads(pickle.dumps(env))
    actions = np.random.default_rng(0).uniform(-1, 1, size=(30, 2)).astype(np.float32)
    for a in actions:
        left, right = env.step(a), copy.step(a)
        assert np.allclose(left[0], right[0], atol=1e-5) and left[1:4] == right[1:4]


def test_flat_env_truncates_at_the_registered_limit():
    env = gym.make(ENV_ID, layout="train")
    assert env.spec.max_episode_steps == 1000
    short = gym.make(ENV_ID, layout="train", max_episode_steps=25)
    short.reset(seed=0)
    for t in range(25):
        _, _, terminated, truncated, _ = short.step(np.zeros(2, dtype=np.float32))
    assert truncated and not terminated


def test_goal_is_given_symbolically():
    env = gym.make(ENV_ID, layout="test2")
    _, info = env.reset(seed=0)
    assert info["goal"] == ("visited_red", "visited_yellow", "visited_grey", "visited_black", "visited_green", "visited_blue")
    _, _, _, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert info["goal"] == tuple(str(a) for a in env.unwrapped.goal)


def test_observation_parts_and_goal_observation():
    env = RobotNavEnv("train")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (OBS_SIZE,) and env.observation_space.contains(obs)
    assert not obs[OBS_SLICES["lidar_green"]].any() and not obs[OBS_SLICES["lidar_blue"]].any()
    assert obs[OBS_SLICES["lidar_red"]].sum() > 0 and obs[OBS_SLICES["lidar_wall"]].min() > 0
    goal = env.goal_observation(1, obs)
    assert goal.shape == (OBS_SIZE + GOAL_SIZE,) and env.goal_observation_space.contains(goal)
    cx, cy = env.placement.centres[0]
    assert np.isclose(goal[-1] * env.diagonal, np.hypot(cx - env.body.x, cy - env.body.y), atol=1e-4)


def test_circle_lidar_points_at_the_circle():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    cx, cy = env.placement.centres[0]  # red
    env.teleport(cx - 2.0, cy, 0.0)  # two metres west of it, facing east
    red = env._get_obs()[OBS_SLICES["lidar_red"]]
    assert red.argmax() in (0, 15) and np.isclose(red.max(), np.exp(-0.5 * 2.0), atol=1e-5)


def test_robot_accelerates_coasts_and_stops():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    env.teleport(6.5, 6.5, 0.0)
    for _ in range(40):
        env.step(np.array([1.0, 0.0], dtype=np.float32))
    assert 0.45 < env.body.vx < 0.51  # near top speed, east
    for _ in range(60):
        env.step(np.array([0.0, 0.0], dtype=np.float32))
    assert abs(env.body.vx) < 0.01


def test_walls_stop_the_robot():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    env.teleport(1.0, 6.5, np.pi)  # facing the west wall
    for _ in range(200):
        env.advance(np.array([1.0, 0.0]))
    assert env.params.radius - 0.02 < env.body.x < env.params.radius + 0.05


def test_actions_are_clipped():
    a, b = RobotNavEnv("train"), RobotNavEnv("train")
    a.reset(seed=0)
    b.reset(seed=0)
    for _ in range(20):
        oa = a.step(np.array([5.0, -9.0], dtype=np.float32))[0]
        ob = b.step(np.array([1.0, -1.0], dtype=np.float32))[0]
    assert np.array_equal(oa, ob)


def test_map_is_accepted_for_layout_as_the_room_env_names_it():
    env = gym.make("hilp/RobotNav-v0", map="test2")
    assert env.unwrapped.layout.name == "test2" and env.unwrapped.n == 6

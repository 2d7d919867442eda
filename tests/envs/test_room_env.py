"""RoomEnv follows gymnasium's conventions: check_env, seeded determinism, render modes, pickling."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hilp.envs  # noqa: F401  (registers hilp/Room-v0)
from hilp.envs.room.constants import HELD_OFFSET, OBS_SIZE, PLANE_CELLS, PLANE_KEY, PLANE_LOCK, PLANE_ROBOT, PLANE_WALL, VIEW
from hilp.envs.room.env import RoomEnv
from hilp.envs.room.maps import BUILTIN_MAPS

ENV_ID = "hilp/Room-v0"


def rollout(env, seed: int, n: int = 300):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [(obs.copy(), info)]
    for a in rng.integers(0, 4, size=n):
        obs, reward, terminated, truncated, info = env.step(int(a))
        out.append((obs.copy(), reward, terminated, truncated, info))
        if terminated or truncated:
            obs, info = env.reset(seed=seed + 1)
    return out


def same(a, b) -> bool:
    return len(a) == len(b) and all(
        all(np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y for x, y in zip(s, t)) for s, t in zip(a, b)
    )


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_check_env_passes(name):
    env = gym.make(ENV_ID, map=name)
    check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("mode", ["rgb_array", "ansi"])
def test_check_env_passes_with_render_mode(mode):
    check_env(gym.make(ENV_ID, map="train", render_mode=mode).unwrapped)


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_seeded_rollouts_reproduce(name):
    assert same(rollout(gym.make(ENV_ID, map=name), seed=7), rollout(gym.make(ENV_ID, map=name), seed=7))


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_goal_is_given_symbolically_from_reset(name):
    env = gym.make(ENV_ID, map=name)
    _, info = env.reset(seed=0)
    assert info["goal"] == f"reach_room({env.unwrapped.map.target_room})"
    _, _, _, _, info = env.step(0)
    assert info["goal"] == str(env.unwrapped.goal)


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_rgb_array_frame_shows_whole_map(name):
    env = gym.make(ENV_ID, map=name, render_mode="rgb_array", tile_size=4)
    env.reset(seed=0)
    frame = env.render()
    m = env.unwrapped.map
    assert frame.shape == (m.height * 4, m.width * 4, 3) and frame.dtype == np.uint8


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_ansi_frame_marks_robot(name):
    env = gym.make(ENV_ID, map=name, render_mode="ansi")
    env.reset(seed=0)
    text = env.render()
    r, c = env.unwrapped.cell
    assert text.splitlines()[r][c] == "@"
    assert f"room {env.unwrapped.room}" in text


def test_unknown_render_mode_is_refused():
    with pytest.raises(ValueError, match="render_mode"):
        RoomEnv(map="train", render_mode="human")


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_pickled_env_continues_identically(name):
    env = gym.make(ENV_ID, map=name)
    rollout(env, seed=3, n=50)
    copy = pickle.loads(pickle.dumps(env))
    actions = [0, 1, 2, 3, 2, 2, 1, 1, 0, 3] * 5
    a = [env.step(x)[:4] for x in actions]
    b = [copy.step(x)[:4] for x in actions]
    assert all(np.array_equal(x[0], y[0]) and x[1:] == y[1:] for x, y in zip(a, b))


def test_observation_encodes_current_room_robot_and_held_key():
    env = RoomEnv(map="train")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (OBS_SIZE,) and obs.dtype == np.int8 and env.observation_space.contains(obs)
    plane = lambda k: obs[k * PLANE_CELLS : (k + 1) * PLANE_CELLS].reshape(VIEW, VIEW)  # noqa: E731
    assert plane(PLANE_ROBOT)[2, 2] == 1 and plane(PLANE_ROBOT).sum() == 1  # S at row 2, column 2
    assert plane(PLANE_WALL)[0].all() and plane(PLANE_WALL)[:, 0].all()
    assert obs[HELD_OFFSET:].sum() == 0
    assert obs[PLANE_LOCK * PLANE_CELLS : PLANE_ROBOT * PLANE_CELLS].sum() == 0  # room 1 has no lock or key
    # Room 13 holds the red key at its centre; the view follows the robot there.
    env.set_state(env.get_state()._replace(cell=13 * 17 + 2, room=13, held=0))
    obs = env.observation()
    assert obs[PLANE_KEY * PLANE_CELLS + 2 * VIEW + 2] == 1 and obs[HELD_OFFSET] == 1


def test_step_costs_one_and_entering_target_pays_and_terminates():
    env = RoomEnv(map="train")
    env.reset(seed=0)
    _, reward, terminated, truncated, _ = env.step(0)
    assert (reward, terminated, truncated) == (-1.0, False, False)
    # Stand in room 12 just above the open corridor to room 16 (cell row 12, column 14).
    env.set_state(env.get_state()._replace(cell=11 * 17 + 14, room=12, held=1))
    _, reward, terminated, _, _ = env.step(2)  # onto the corridor
    assert (reward, terminated) == (-1.0, False)
    _, reward, terminated, _, info = env.step(2)
    assert (reward, terminated, info["room"]) == (99.0, True, 16)


def test_time_limit_truncates_at_500_steps():
    env = gym.make(ENV_ID, map="train")
    env.reset(seed=0)
    for _ in range(499):
        assert not env.step(0)[3]
    assert env.step(0)[3]


def test_invalid_action_is_refused():
    env = RoomEnv(map="train")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(4)


def test_sync_vector_env_steps():
    envs = gym.make_vec(ENV_ID, num_envs=3, vectorization_mode="sync", map="train")
    obs, info = envs.reset(seed=0)
    assert obs.shape == (3, OBS_SIZE)
    obs, reward, terminated, truncated, info = envs.step(np.array([0, 1, 2]))
    assert reward.tolist() == [-1.0, -1.0, -1.0]
    envs.close()

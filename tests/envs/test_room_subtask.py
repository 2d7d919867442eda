"""The subtask interface: K trials from a saved state, restoring on failure, steps of all trials."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import hilp.envs  # noqa: F401
from hilp.envs.room.constants import NO_COLOR, UP
from hilp.envs.room.env import RoomEnv
from hilp.envs.room.maps import BUILTIN_MAPS
from hilp.envs.room.oracle import OraclePolicy
from hilp.envs.room.subtask import goal_room, run_subtask
from hilp.logic.terms import atom


@pytest.fixture
def env():
    e = RoomEnv(map="train")
    e.reset(seed=0)
    return e


def always_up(obs, goal):
    return UP


class GiveUpFirst:
    """Gives up on the first trial, then follows the oracle."""

    def __init__(self, env):
        self.oracle, self.trials = OraclePolicy(env), 0

    def begin(self, env, goal):
        self.trials += 1

    def __call__(self, obs, goal):
        return None if self.trials == 1 else self.oracle(obs, goal)


def test_subtask_through_open_corridor_succeeds(env):
    t = run_subtask(env, atom("reach_room", 2), OraclePolicy(env))
    assert t.success and env.room == 2 and t.subgoal == atom("reach_room", 2)
    assert t.reward == -t.steps and 0 < t.steps <= 6


def test_failed_subtask_restores_the_world(env):
    env.step(1)
    before = env.get_state()
    t = run_subtask(env, 3, OraclePolicy(env))  # room 3 is unknown and not next door
    assert not t.success and t.next_state == t.state
    assert env.get_state() == before


def test_option_ends_as_soon_as_the_robot_leaves_its_room(env):
    oracle = OraclePolicy(env)
    run_subtask(env, 2, oracle)
    run_subtask(env, 1, oracle)
    t = run_subtask(env, 6, oracle)  # known route 1-2-6: the robot enters room 2 first
    assert not t.success and env.room == 1 and t.steps > 0


def test_steps_count_every_trial(env):
    t = run_subtask(env, 5, always_up, trials=3, budget=7)
    assert not t.success and t.steps == 21 and t.reward == -21


def test_first_successful_trial_is_kept(env):
    policy = GiveUpFirst(env)
    t = run_subtask(env, 5, policy, trials=3)
    assert t.success and policy.trials == 2 and env.room == 5


def test_trials_do_not_count_against_the_time_limit():
    wrapped = gym.make("hilp/Room-v0", map="train", max_episode_steps=10)
    wrapped.reset(seed=0)
    run_subtask(wrapped, 5, always_up, trials=3, budget=20)
    for _ in range(9):
        assert not wrapped.step(UP)[3]
    assert wrapped.step(UP)[3]


def test_noise_turns_successes_into_failures_with_its_rate(env):
    rng = np.random.default_rng(0)
    oracle = OraclePolicy(env)
    saved = env.get_state()
    outcomes = []
    for _ in range(400):
        t = run_subtask(env, 2, oracle, noise=0.3, rng=rng)
        outcomes.append(t.success)
        if not t.success:
            assert env.get_state() == saved and t.next_state == t.state
        env.set_state(saved)
    assert 0.6 < np.mean(outcomes) < 0.8


def test_noise_needs_a_seeded_rng(env):
    with pytest.raises(ValueError, match="rng"):
        run_subtask(env, 2, OraclePolicy(env), noise=0.5)


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_oracle_passes_every_passable_corridor_of_the_start_room(name):
    env = RoomEnv(map=name)
    env.reset(seed=0)
    oracle = OraclePolicy(env)
    saved = env.get_state()
    for ps in env.layout.passages[env.room]:
        env.set_state(saved)
        t = run_subtask(env, ps.to, oracle)
        assert t.success == (ps.color == NO_COLOR or ps.color == saved.held)


def test_goal_room_reads_reach_room_atoms_only():
    assert goal_room(atom("reach_room", 4)) == 4 and goal_room(4) == 4
    with pytest.raises(ValueError, match="reach_room"):
        goal_room(atom("visited", 4))

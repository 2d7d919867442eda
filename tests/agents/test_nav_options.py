"""Robot-navigation PPO options: the Subtasks policy protocol, eq. (1) rewards, seeding, checkpoints."""

import io

import gymnasium as gym
import numpy as np
import pytest
import torch

import hilp.envs  # noqa: F401  (registers hilp/RobotNav-v0)
from hilp.agents.nav_options import LearningSubtasks, NavOption, NavOptionConfig, evaluate, reachable_targets, train_goal_option
from hilp.agents.ppo import PPOConfig
from hilp.envs.robot_nav.subtask import Subtasks

SMALL = NavOptionConfig(ppo=PPOConfig(n_steps=128, update_epochs=1), budget=40)


def make_env(layout="train"):
    env = gym.make("hilp/RobotNav-v0", layout=layout)
    env.reset(seed=0)
    return env


@pytest.mark.parametrize("per_subgoal", [False, True])
def test_option_actions_have_shape_two_and_inputs_fit_the_network(per_subgoal):
    env = make_env()
    u = env.unwrapped
    opt = NavOption(env, NavOptionConfig(per_subgoal=per_subgoal), seed=0)
    x = opt.net_input(u, 2)
    assert x.shape == ((119,) if per_subgoal else u.goal_observation_space.shape)
    opt.start(u, 2)
    a = opt.act(u, 2)
    assert a.shape == (2,) and a.dtype == np.float32 and np.all(np.isfinite(a))
    assert len(opt.agents) == (4 if per_subgoal else 1)


def test_scaled_inputs_stay_within_about_one():
    env = make_env()
    u = env.unwrapped
    opt = NavOption(env, SMALL, seed=0)
    scale = opt.agents[0].model.scale.numpy()
    for _ in range(50):
        u.advance(np.array([1.0, 0.3]))
        assert np.all(np.abs(opt.net_input(u, 1) * scale) <= 1.0 + 1e-6)


def test_option_runs_as_a_plain_subtasks_policy():
    env = make_env()
    opt = NavOption(env, SMALL, seed=0)
    out = Subtasks(env, trials=2, budget=30).attempt(1, opt)
    assert out.trials in (1, 2) and out.transition.steps <= 60
    assert opt.agents[0].buffer.size == 0  # acting only: nothing learned


def test_learning_subtasks_feed_the_buffer_and_restore_the_world_on_failure():
    env = make_env()
    u = env.unwrapped
    opt = NavOption(env, SMALL, seed=0)
    before = u.snapshot()
    out = LearningSubtasks(env, trials=2, budget=5).attempt(3, opt)  # 5 steps cannot reach a circle 1 m away
    assert not out.transition.success and out.trials == 2
    assert opt.agents[0].buffer.size == 10 and opt.steps == 10
    assert opt.agents[0].buffer.end[:10].tolist() == [0, 0, 0, 0, 1] * 2  # truncated at the budget
    assert opt.agents[0].buffer.terminated[:10].sum() == 0  # truncation is no termination
    assert u.snapshot()[0] == before[0]  # S' = S


def test_visiting_the_target_pays_eta_and_terminates():
    env = make_env()
    u = env.unwrapped
    opt = NavOption(env, SMALL, seed=0)
    target = reachable_targets(u)[0]
    cx, cy = u.placement.centres[target - 1]
    u.teleport(cx - 0.4, cy, 0.0)  # facing the circle, its rim 0.1 m ahead
    opt.agents[0].model.actor[-1].bias.data[:] = torch.tensor([1.0, 0.0])
    opt.agents[0].model.actor[-1].weight.data.zero_()
    opt.agents[0]._actor = None
    opt.deterministic = True
    res = opt.run_trial(u, target, learn=True)
    assert res.success and u.at == target
    buf = opt.agents[0].buffer
    n = buf.size
    assert buf.r[n - 1] == pytest.approx(1.0) and buf.terminated[n - 1] == 1 and buf.end[n - 1] == 1
    assert np.allclose(buf.r[: n - 1], -0.01)


def test_yellow_is_no_target_before_red():
    env = make_env()
    u = env.unwrapped
    yellow = u.layout.circles.index("yellow") + 1
    assert yellow not in reachable_targets(u)


def test_seeded_training_is_deterministic():
    def run():
        env = make_env()
        opt = NavOption(env, SMALL, seed=3)
        stats = train_goal_option(opt, env, 300, seed=3)
        return stats, torch.cat([p.detach().flatten() for p in opt.agents[0].model.parameters()])

    (s1, w1), (s2, w2) = run(), run()
    assert s1 == s2 and torch.equal(w1, w2)


def test_checkpoint_round_trip_with_weights_only_load():
    env = make_env()
    opt = NavOption(env, NavOptionConfig(per_subgoal=True, ppo=PPOConfig(n_steps=64, update_epochs=1), budget=40), seed=0)
    train_goal_option(opt, env, 200, seed=0)
    buf = io.BytesIO()
    torch.save(opt.state_dict(), buf)
    buf.seek(0)
    other = NavOption(env, opt.config, seed=7)
    other.load_state_dict(torch.load(buf, weights_only=True))
    x = opt.net_input(env.unwrapped, 1)
    for y in opt.agents:
        np.testing.assert_array_equal(opt.agents[y].act(x, deterministic=True), other.agents[y].act(x, deterministic=True))
    shared = NavOption(env, SMALL, seed=0)
    with pytest.raises(ValueError, match="per_subgoal"):
        shared.load_state_dict(opt.state_dict())


def test_per_subgoal_options_refuse_circles_they_do_not_have():
    env = make_env()
    opt = NavOption(env, NavOptionConfig(per_subgoal=True), seed=0)
    with pytest.raises(ValueError, match="circle 5"):
        opt.start(env.unwrapped, 5)


def test_goal_conditioned_option_runs_on_a_new_layout():
    train, test = make_env("train"), make_env("test1")
    opt = NavOption(train, SMALL, seed=0)
    out = evaluate(opt, test, 1, chain=1)
    assert out["trials"] == 1

"""Robot-navigation PPO options: the Option protocol under the subtask solver, eq. (1) rewards,
seeding, checkpoints."""

import io

import numpy as np
import pytest
import torch

from hilp.agents.domain import Option, make
from hilp.agents.domains.robot_nav import RobotNavDomain
from hilp.agents.nav_options import NavOption, NavOptionConfig, evaluate, reachable_targets, train_goal_option, trial
from hilp.agents.ppo import PPOConfig
from hilp.agents.solver import attempt
from hilp.envs.robot_nav import labels

SMALL = NavOptionConfig(ppo=PPOConfig(n_steps=128, update_epochs=1), budget=40)


def make_domain(layout="train", settings=SMALL) -> RobotNavDomain:
    domain = make("robot_nav", layout, settings)
    domain.reset(seed=0)
    return domain


def option_input(domain, target: int) -> np.ndarray:
    """The option's input for a trial toward circle ``target`` from the current world."""
    subgoal = labels.subgoal(target)
    domain.begin(subgoal)
    return domain.option_input(subgoal)


@pytest.mark.parametrize("per_subgoal", [False, True])
def test_option_actions_have_shape_two_and_inputs_fit_the_network(per_subgoal):
    domain = make_domain()
    u = domain.u
    opt = NavOption(domain.env, NavOptionConfig(per_subgoal=per_subgoal), seed=0)
    assert isinstance(opt, Option)
    x = option_input(domain, 2)
    assert x.shape == u.goal_observation_space.shape
    width = 119 if per_subgoal else u.goal_observation_space.shape[0]
    assert all(agent.model.actor[0].in_features == width for agent in opt.agents.values())
    assert opt.begin(labels.subgoal(2), x)
    a = opt.act(x, np.random.default_rng(0), False, None)
    assert a.shape == (2,) and a.dtype == np.float32 and np.all(np.isfinite(a))
    assert len(opt.agents) == (4 if per_subgoal else 1)


def test_scaled_inputs_stay_within_about_one():
    domain = make_domain()
    u = domain.u
    opt = domain.make_option(None, 0)
    scale = opt.agents[0].model.scale.numpy()
    for _ in range(50):
        u.advance(np.array([1.0, 0.3]))
        assert np.all(np.abs(option_input(domain, 1) * scale) <= 1.0 + 1e-6)


def test_option_acting_only_learns_nothing():
    domain = make_domain()
    opt = domain.make_option(None, 0)
    out = attempt(domain, labels.subgoal(1), opt, 2, 30, np.random.default_rng(0))
    assert len(out.trials) in (1, 2) and out.transition.steps <= 60
    assert opt.agents[0].buffer.size == 0 and opt.steps == 0  # acting only: nothing learned


def test_learning_attempts_feed_the_buffer_and_restore_the_world_on_failure():
    domain = make_domain()
    u = domain.u
    opt = domain.make_option(None, 0)
    before = u.snapshot()
    out = attempt(domain, labels.subgoal(3), opt, 2, 5, np.random.default_rng(0), learn=True)  # 5 steps cannot reach a circle 1 m away
    assert not out.transition.success and out.outcomes == (False, False)
    assert opt.agents[0].buffer.size == 10 and opt.steps == 10
    assert opt.agents[0].buffer.end[:10].tolist() == [0, 0, 0, 0, 1] * 2  # truncated at the budget
    assert opt.agents[0].buffer.terminated[:10].sum() == 0  # truncation is no termination
    assert u.snapshot()[0] == before[0]  # S' = S


def test_visiting_the_target_pays_eta_and_terminates():
    domain = make_domain()
    u = domain.u
    opt = domain.make_option(None, 0)
    target = reachable_targets(u)[0]
    cx, cy = u.placement.centres[target - 1]
    u.teleport(cx - 0.4, cy, 0.0)  # facing the circle, its rim 0.1 m ahead
    opt.agents[0].model.actor[-1].bias.data[:] = torch.tensor([1.0, 0.0])
    opt.agents[0].model.actor[-1].weight.data.zero_()
    opt.agents[0]._actor = None
    opt.deterministic = True
    res = trial(opt, domain, target, np.random.default_rng(0), learn=True)
    assert res.success and u.at == target
    buf = opt.agents[0].buffer
    n = buf.size
    assert n == res.steps == opt.steps
    assert buf.r[n - 1] == pytest.approx(1.0) and buf.terminated[n - 1] == 1 and buf.end[n - 1] == 1
    assert np.allclose(buf.r[: n - 1], -0.01)


def test_yellow_is_no_target_before_red():
    domain = make_domain()
    u = domain.u
    yellow = u.layout.circles.index("yellow") + 1
    assert yellow not in reachable_targets(u)


def test_seeded_training_is_deterministic():
    def run():
        domain = make_domain()
        opt = domain.make_option(None, 3)
        stats = train_goal_option(opt, domain, 300, seed=3)
        return stats, torch.cat([p.detach().flatten() for p in opt.agents[0].model.parameters()])

    (s1, w1), (s2, w2) = run(), run()
    assert s1 == s2 and torch.equal(w1, w2)


def test_domain_pretrain_runs_train_goal_option_and_counts_its_steps():
    a, b = make_domain(), make_domain()
    opt_a, opt_b = a.make_option(None, 3), b.make_option(None, 3)
    assert a.pretrain(opt_a, 0, seed=3) == 0 and opt_a.steps == 0
    steps = a.pretrain(opt_a, 300, seed=3)
    assert steps == train_goal_option(opt_b, b, 300, seed=3)["steps"] == opt_a.steps >= 300
    for p, q in zip(opt_a.agents[0].model.parameters(), opt_b.agents[0].model.parameters()):
        assert torch.equal(p, q)


def test_checkpoint_round_trip_with_weights_only_load():
    config = NavOptionConfig(per_subgoal=True, ppo=PPOConfig(n_steps=64, update_epochs=1), budget=40)
    domain = make_domain(settings=config)
    opt = domain.make_option(None, 0)
    train_goal_option(opt, domain, 200, seed=0)
    buf = io.BytesIO()
    torch.save(opt.state_dict(), buf)
    buf.seek(0)
    other = NavOption(domain.env, opt.config, seed=7)
    other.load_state_dict(torch.load(buf, weights_only=True))
    opt.deterministic = other.deterministic = True
    for y in opt.agents:
        x = option_input(domain, y)
        assert opt.begin(labels.subgoal(y), x) and other.begin(labels.subgoal(y), x)
        np.testing.assert_array_equal(opt.act(x, None, False, None), other.act(x, None, False, None))
    shared = NavOption(domain.env, SMALL, seed=0)
    with pytest.raises(ValueError, match="per_subgoal"):
        shared.load_state_dict(opt.state_dict())


def test_per_subgoal_options_refuse_circles_they_do_not_have():
    domain = make_domain()
    opt = NavOption(domain.env, NavOptionConfig(per_subgoal=True), seed=0)
    with pytest.raises(ValueError, match="circle 5"):
        opt.begin(labels.subgoal(5), None)


def test_goal_conditioned_option_runs_on_a_new_layout():
    train, test = make_domain("train"), make_domain("test1")
    opt = train.make_option(None, 0)
    out = evaluate(opt, test, 1, chain=1)
    assert out["trials"] == 1


def test_goal_conditioned_option_serves_every_circle_of_a_new_layout():
    """One policy for every circle, on any layout: test1 has eight circles, train four."""
    train, test = make_domain("train"), make_domain("test1")
    opt = train.make_option(None, 0)
    assert test.u.n > train.u.n
    saved = test.save()
    for target in range(1, test.u.n + 1):
        test.restore(saved)
        res = trial(opt, test, target, np.random.default_rng(0), learn=False)
        assert 0 < res.steps <= opt.config.budget

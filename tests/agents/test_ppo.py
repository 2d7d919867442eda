"""PPO: GAE by hand (truncation bootstraps, termination does not), a toy task learned, seeding, checkpoints."""

import io

import gymnasium as gym
import numpy as np
import pytest
import torch

from hilp.agents.ppo import ActorCritic, PPOAgent, PPOConfig, gae, ppo_update, train_env


class PointToTarget(gym.Env):
    """A point on [-1, 1] moved by 0.1·a toward a random target; reward −|x − target| per step,
    terminated within 0.05 of it, truncated after 40 steps."""

    def __init__(self):
        self.observation_space = gym.spaces.Box(-2.0, 2.0, (1,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.target, self.t = 0.0, float(self.np_random.choice([-0.6, 0.6])), 0
        return self._obs(), {}

    def _obs(self):
        return np.array([self.target - self.x], dtype=np.float32)

    def step(self, action):
        self.x = float(np.clip(self.x + 0.1 * float(np.clip(action[0], -1, 1)), -1, 1))
        self.t += 1
        gap = abs(self.x - self.target)
        return self._obs(), -gap, gap < 0.05, self.t >= 40, {}


def test_gae_bootstraps_truncated_step_but_not_terminated_one():
    g, lam = 0.9, 0.5
    r = np.array([1.0, 2.0, 3.0, 4.0], np.float32)
    v = np.array([0.5, 1.0, 1.5, 2.0], np.float32)
    v2 = np.array([1.0, 10.0, 2.0, 7.0], np.float32)  # V(x'): step 1 truncated (x' = 10-valued), step 3 cut by the buffer's end
    term = np.array([0, 0, 1, 0], np.float32)
    end = np.array([0, 1, 1, 0], np.float32)
    adv, ret = gae(r, v, v2, term, end, g, lam)
    d3 = 4.0 + g * 7.0 - 2.0  # buffer end: bootstrapped, nothing carried
    d2 = 3.0 - 1.5  # terminated: no bootstrap
    d1 = 2.0 + g * 10.0 - 1.0  # truncated: bootstraps from its own x'
    d0 = 1.0 + g * 1.0 - 0.5
    want = np.array([d0 + g * lam * d1, d1, d2, d3], np.float32)
    np.testing.assert_allclose(adv, want, rtol=1e-6)
    np.testing.assert_allclose(ret, want + v, rtol=1e-6)


def test_ppo_learns_point_to_target_in_a_few_thousand_steps():
    cfg = PPOConfig(n_steps=256, update_epochs=4, minibatch_size=16, lr=3e-3, init_log_std=-0.5)
    agent = PPOAgent(1, 1, cfg, seed=0)
    env = PointToTarget()
    returns = train_env(env, agent, 6000, seed=0)
    early, late = np.mean(returns[:20]), np.mean(returns[-20:])
    # Straight to the target takes 6 steps, about −1.8 in all; drifting costs −10 or more.
    assert late > -3.0 and late > early + 2.0, (early, late)


def test_actions_have_the_action_shape_and_mean_is_deterministic():
    agent = PPOAgent(3, 2, PPOConfig(), seed=1)
    x = np.array([0.1, -0.2, 0.3], np.float32)
    a = agent.act(x)
    assert a.shape == (2,) and a.dtype == np.float32
    np.testing.assert_array_equal(agent.act(x, deterministic=True), agent.act(x, deterministic=True))
    with torch.no_grad():
        torch_mean = agent.model.actor(torch.from_numpy(x)).numpy()
    np.testing.assert_allclose(agent.act(x, deterministic=True), torch_mean, rtol=1e-5, atol=1e-6)


def test_same_seed_same_training():
    def run(seed):
        agent = PPOAgent(1, 1, PPOConfig(n_steps=64), seed=seed)
        train_env(PointToTarget(), agent, 200, seed=seed)
        return torch.cat([p.detach().flatten() for p in agent.model.parameters()])

    assert torch.equal(run(3), run(3))
    assert not torch.equal(run(3), run(4))


def test_checkpoint_round_trip_with_weights_only_load():
    cfg = PPOConfig(n_steps=64)
    agent = PPOAgent(1, 1, cfg, seed=0)
    train_env(PointToTarget(), agent, 100, seed=0)  # one update and a part-filled buffer
    buf = io.BytesIO()
    torch.save(agent.state_dict(), buf)
    buf.seek(0)
    other = PPOAgent(1, 1, cfg, seed=99)
    other.load_state_dict(torch.load(buf, weights_only=True))
    assert other.buffer.size == agent.buffer.size == 36 and other.updates == 1
    x = np.array([0.3], np.float32)
    np.testing.assert_array_equal(agent.act(x), other.act(x))  # weights and noise generator restored
    train_env(PointToTarget(), agent, 50, seed=5)
    train_env(PointToTarget(), other, 50, seed=5)
    for p, q in zip(agent.model.parameters(), other.model.parameters()):
        assert torch.equal(p, q)


def test_input_scale_is_part_of_the_model():
    m = ActorCritic(2, 1, scale=np.array([2.0, 0.5]))
    assert torch.equal(m.state_dict()["scale"], torch.tensor([2.0, 0.5]))
    with pytest.raises(RuntimeError):
        m.load_state_dict({k: v for k, v in m.state_dict().items() if k != "scale"})


def _filled_agent(seed=0, n=128):
    rng = np.random.default_rng(seed)
    agent = PPOAgent(12, 2, PPOConfig(n_steps=n), seed=seed, scale=rng.uniform(0.5, 2.0, 12).astype(np.float32))
    for _ in range(n):
        x = rng.normal(size=12).astype(np.float32)
        agent.buffer.add(x, agent.act(x), float(rng.normal()), rng.normal(size=12).astype(np.float32), rng.random() < 0.05, rng.random() < 0.03)
    return agent


def test_numpy_gradient_of_the_ppo_loss_equals_torch_autograd():
    from hilp.agents.ppo import ppo_loss
    from hilp.agents.ppo_numpy import FlatParams, loss_and_grad

    agent = _filled_agent()
    model, cfg = agent.model, agent.config
    rng = np.random.default_rng(1)
    x = torch.from_numpy(agent.buffer.x[:16])
    a = torch.from_numpy(agent.buffer.a[:16])
    with torch.no_grad():
        logp_old = model.evaluate(x, a)[0] + torch.from_numpy(rng.normal(0, 0.3, 16).astype(np.float32))  # ratios on both sides of the clip
    adv = torch.from_numpy(rng.normal(size=16).astype(np.float32))
    ret = torch.from_numpy(rng.normal(size=16).astype(np.float32))
    loss, stats = ppo_loss(model, x, a, logp_old, adv, ret, cfg)
    model.zero_grad()
    loss.backward()
    flat = FlatParams(model)
    grad = np.zeros_like(flat.flat)
    mine = loss_and_grad(flat, flat.flat, grad, (x * model.scale).numpy(), a.numpy(), logp_old.numpy(), adv.numpy(), ret.numpy(), cfg)
    for name, g in flat.named(grad).items():
        np.testing.assert_allclose(g, dict(model.named_parameters())[name].grad.numpy(), rtol=1e-4, atol=1e-6, err_msg=name)
    np.testing.assert_allclose(mine, stats.numpy(), rtol=1e-4, atol=1e-6)
    assert 0 < stats[3] < 1  # some ratios were clipped, some not: both branches of the gradient ran


def test_numpy_update_equals_the_torch_update():
    import copy

    agent = _filled_agent(seed=3)
    m1, o1 = agent.model, agent.optimizer
    m2 = copy.deepcopy(m1)
    o2 = torch.optim.Adam(m2.parameters(), lr=agent.config.lr, eps=1e-5, foreach=True)
    for round_ in range(2):  # the second round starts from the Adam state the first wrote back
        s1 = ppo_update(m1, o1, agent.buffer, agent.config, torch.Generator().manual_seed(round_), backend="torch")
        s2 = ppo_update(m2, o2, agent.buffer, agent.config, torch.Generator().manual_seed(round_), backend="numpy")
        for (name, p1), p2 in zip(m1.named_parameters(), m2.parameters()):
            np.testing.assert_allclose(p2.detach().numpy(), p1.detach().numpy(), rtol=1e-4, atol=2e-6, err_msg=name)
        assert s1.keys() == s2.keys() and all(abs(s1[k] - s2[k]) < 1e-4 * max(1.0, abs(s1[k])) for k in s1)
    st1, st2 = o1.state_dict()["state"], o2.state_dict()["state"]
    assert [float(st1[i]["step"]) for i in st1] == [float(st2[i]["step"]) for i in st2]

"""Settings of the robot-navigation PPO option (:class:`NavOptionConfig`) and of PPO (:class:`PPOConfig`).

Kept apart from :mod:`hilp.agents.ppo` and :mod:`hilp.agents.nav_options` so that the robot-navigation
domain (whose settings these are) loads without torch, as ``hilp record`` needs.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class PPOConfig:
    gamma: float = 0.99  # discount factor γ (Table 3)
    gae_lambda: float = 0.95  # GAE-λ (Table 3)
    lr: float = 3e-4  # Adam learning rate (Table 3)
    ent_coef: float = 0.003  # entropy coefficient (Table 3)
    vf_coef: float = 0.5  # value-loss coefficient (Table 3)
    clip_coef: float = 0.2  # PPO clipping ε (Table 3)
    max_grad_norm: float = 1.0  # gradient clipping, global norm (Table 3)
    minibatch_size: int = 16  # transitions per gradient step (Table 3)
    n_steps: int = 2048  # transitions collected per update (not in the paper)
    update_epochs: int = 4  # passes over a rollout per update (not in the paper)
    hidden: int = 64  # units in each of the two hidden layers (Appendix D)
    init_log_std: float = -0.5  # initial log standard deviation of the Gaussian policy
    norm_adv: bool = True  # normalise advantages over the rollout
    backend: str = "numpy"  # where the minibatch epochs run: numpy (the same update, several times faster) or torch (autograd)


@dataclass(frozen=True)
class NavOptionConfig:
    eta: float = 1.0  # η of eq. (1): intrinsic reward on the step that visits the target (Appendix D)
    per_subgoal: bool = False  # one policy per circle on the bare observation (the paper's o_p) instead of one goal-conditioned policy
    budget: int = 300  # T_s: steps one trial may take (the connect threshold, Appendix D)
    doubted_trials: int = 1  # trials, instead of K, of an attempt the agent doubts: its rules say it fails, or the subtask's recent trials all failed after more than N attempts (0: K)
    stall_steps: int = 0  # a trial gives up after this many steps without getting stall_gain closer to its circle (0: never)
    stall_gain: float = 0.1  # metres a trial must gain on its best distance to the target within stall_steps
    chain: int = 4  # train_goal_option: targets driven to one after another in an episode before a reset
    curriculum: bool = True  # train_goal_option: start some trials near the target, farther as they succeed
    init_forward: float = 0.5  # initial mean of the forward action: an untrained policy drives about rather than jittering in place
    near_prob: float = 0.5  # chance that a training trial starts near its target while the curriculum runs
    near_start: float = 1.0  # metres: the farthest near start at first (from the target's centre)
    near_step: float = 0.5  # metres added to it each time near trials succeed often enough
    near_end: float = 6.0  # metres: the curriculum ends once near starts reach this far
    near_rate: float = 0.8  # success rate over the last near_window near trials that widens the starts
    near_window: int = 20  # near trials the curriculum's success rate is measured over
    ppo: PPOConfig = field(default_factory=PPOConfig)



"""Every agent trains on robot navigation, and none ever attempts a subgoal the world cannot run."""

import json

import numpy as np
import pytest

from hilp.agents import explore
from hilp.agents.domain import make
from hilp.agents.nav_config import NavOptionConfig
from hilp.agents.solver import attempt, run_trial
from hilp.logic.terms import atom
from hilp.cli import main
from hilp.logic.contract import observed_properties

FAST = ["--trials", "2", "--t-max", "6", "--robot-nav-budget", "100", "--no-progress"]


@pytest.mark.parametrize("agent", ["ilp", "hdqn", "sdrl"])
def test_agent_trains_five_episodes_on_a_small_layout(agent, small_layout, tmp_path):
    out = tmp_path / agent
    assert main(["train", "--env", "robot_nav", "--world", small_layout, "--agent", agent, "--episodes", "5", "--seed", "1", "--out", str(out), *FAST]) == 0
    logged = [json.loads(line) for line in (out / "transitions.jsonl").read_text().splitlines()]
    assert logged and {t["env"] for t in logged} == {"robot_nav:small"}
    assert all(t["subgoal"] != "achieve_obj(start)" for t in logged)
    assert max(t["steps"] for t in logged) <= 2 * 100


def test_frontier_offers_only_subgoals_the_world_can_run(small_layout):
    d = make("robot_nav", small_layout)
    state = d.reset(seed=0)
    frontier = explore.frontier_objects(state, {}, d.signature, d.subgoals)
    assert frontier and {str(g) for g in frontier} == {"achieve_obj(1)", "achieve_obj(2)", "achieve_obj(3)"}
    props = observed_properties(state, d.signature)
    assert props and all(g in d.subgoals(state) for g in frontier)


def test_entering_a_circle_whose_constraint_fails_blocks_the_attempt_after_one_trial(small_layout):
    d = make("robot_nav", small_layout)
    d.reset(seed=0)
    yellow = atom("achieve_obj", 2)  # yellow counts only after red, and nothing is visited yet
    att = attempt(d, yellow, d.oracle(), 5, d.budget, np.random.default_rng(0))
    (trial,) = att.trials
    assert trial.blocked and not trial.success and trial.steps < d.budget
    assert not att.transition.success and att.transition.next_state == att.transition.state
    red = attempt(d, atom("achieve_obj", 1), d.oracle(), 5, d.budget, np.random.default_rng(0))
    assert red.transition.success and not red.trials[-1].blocked
    again = attempt(d, yellow, d.oracle(), 5, d.budget, np.random.default_rng(0))
    assert again.transition.success and len(again.trials) == 1


def test_stall_give_up_ends_a_trial_that_makes_no_progress(small_layout, parked):
    d = make("robot_nav", small_layout, NavOptionConfig(stall_steps=40))
    d.reset(seed=0)

    t = run_trial(d, atom("achieve_obj", 3), parked, d.budget, np.random.default_rng(0))
    assert not t.success and t.steps == 40
    off = make("robot_nav", small_layout)
    off.reset(seed=0)
    assert run_trial(off, atom("achieve_obj", 3), parked, off.budget, np.random.default_rng(0)).steps == off.budget


def test_progress_reports_env_steps_while_pretraining_and_inside_an_episode(small_layout):
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.train import TrainConfig, make_agent

    agent = make_agent(TrainConfig(env="robot_nav", world=small_layout, agent="hdqn", episodes=1),
                       AgentConfig(trials=1, t_max=3, pretrain=2500), domain_settings=NavOptionConfig(budget=100))
    seen = []
    agent.progress = seen.append
    agent.episode(1)
    assert seen == sorted(seen) and seen[-1] == agent.env_steps
    assert any(2000 <= n <= 2600 for n in seen)  # reported during pre-training, before the first attempt
    assert len([n for n in seen if n > 2500]) >= 1


@pytest.mark.parametrize("agent", ["ilp", "hdqn", "sdrl"])
def test_a_subtask_whose_recent_trials_all_failed_is_attempted_with_one_trial(agent, small_layout):
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.train import TrainConfig, make_agent

    h = make_agent(TrainConfig(env="robot_nav", world=small_layout, agent=agent), AgentConfig(trials=4))
    d = h.domain
    here, red = atom("achieve_obj", "start"), atom("achieve_obj", 1)
    assert d.doubted_trials == 1 and h.trials_for(here, red, None) == 4
    for _ in range(AgentConfig().reward.max_tries + 1):  # unlearnable by eq. (2): more than N attempts, none through
        h.table.record(here, red, [False] * 4)
    assert h.trials_for(here, red, None) == 1
    assert h.trials_for(here, atom("achieve_obj", 2), False) == 1  # the rules say it fails
    h.table.record(here, red, [True])
    assert h.trials_for(here, red, None) == 4  # a success gives the subtask its K trials back
    room = make_agent(TrainConfig(env="room", world="train", agent=agent), AgentConfig(trials=4))
    assert room.domain.doubted_trials == 0 and room.trials_for(here, red, False) == 4


def test_the_circle_the_robot_stands_in_is_not_offered(small_layout):
    d = make("robot_nav", small_layout)
    d.reset(seed=0)
    red = atom("achieve_obj", 1)
    assert attempt(d, red, d.oracle(), 1, d.budget, np.random.default_rng(0)).transition.success
    here = d.state()
    assert red in here and red not in d.subgoals(here)
    assert {str(g) for g in d.subgoals(here)} == {"achieve_obj(2)", "achieve_obj(3)"}

"""Every agent trains on robot navigation, and none ever attempts a subgoal the world cannot run."""

import json

import pytest

from hilp.agents import explore
from hilp.agents.domain import make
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

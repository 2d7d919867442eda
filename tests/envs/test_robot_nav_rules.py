"""The environment's symbolic truth: visits, ordering constraints, labels, and agreement with
``rules/robot_nav/reference.lp`` on every transition the oracle produces."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.agents.solver import attempt
from hilp.envs.robot_nav import labels
from hilp.envs.robot_nav.env import RobotNavEnv
from hilp.logic.contract import dynamic_atoms
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator
from hilp.logic.terms import atom
from hilp.logic.transitions import check_transition

SIG = Signature.from_file(shipped("robot_nav", "signature.lp"))


def drive_into(env, circle: int, steps: int = 40):
    """Put the robot 0.6 m before ``circle``'s centre, facing it, and drive straight in and through."""
    cx, cy = env.placement.centres[circle - 1]
    env.teleport(cx - 0.6, cy, 0.0)
    visits = []
    for _ in range(steps):
        _, terminated, visit = env.advance(np.array([1.0, 0.0]))
        if visit is not None:
            visits.append(visit)
    return visits


def circle_of(env, colour: str) -> int:
    return env.layout.circles.index(colour) + 1


def test_yellow_counts_only_after_red():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    yellow, red = circle_of(env, "yellow"), circle_of(env, "red")
    assert drive_into(env, yellow) == []
    assert env.visited_colours == frozenset() and env.at == 0
    assert drive_into(env, red) == [red]
    assert drive_into(env, yellow) == [yellow]
    assert env.visited_colours == {"red", "yellow"} and env.at == yellow


def test_black_counts_only_after_grey():
    env = RobotNavEnv("test1")
    env.reset(seed=0)
    black, grey = circle_of(env, "black"), circle_of(env, "grey")
    assert drive_into(env, black) == []
    assert drive_into(env, grey) == [grey]
    assert drive_into(env, black) == [black]


def test_green_and_blue_are_unconstrained():
    env = RobotNavEnv("test2")
    env.reset(seed=0)
    assert drive_into(env, circle_of(env, "blue")) == [circle_of(env, "blue")]
    assert drive_into(env, circle_of(env, "green")) == [circle_of(env, "green")]


def test_a_visit_is_an_entry_not_a_stay():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    red = circle_of(env, "red")
    cx, cy = env.placement.centres[red - 1]
    env.teleport(cx - 0.6, cy, 0.0)
    visits = [env.advance(np.array([0.3, 0.0]))[2] for _ in range(60)]
    assert visits.count(red) == 1  # it stays inside for many steps but visits once


def test_visiting_every_colour_terminates_with_the_success_reward():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    rewards = []
    for colour in ("red", "grey", "yellow", "black"):
        cx, cy = env.placement.centres[circle_of(env, colour) - 1]
        env.teleport(cx - 0.35, cy, 0.0)
        for _ in range(10):
            reward, terminated, visit = env.advance(np.array([1.0, 0.0]))
            rewards.append(reward)
            if visit is not None:
                break
    assert terminated and env.solved and rewards[-1] == 10.0
    assert set(rewards[:-1]) == {-0.01}


def test_symbolic_state_at_reset():
    env = RobotNavEnv("train")
    env.reset(seed=0)
    state = env.symbolic_state()
    assert atom("achieve_obj", "start") in state
    colours = {str(a) for a in state if a.pred.startswith("is_")}
    assert colours == {f"is_{c}({i + 1})" for i, c in enumerate(env.layout.circles)}
    assert not any(a.pred.startswith("visited_") for a in state)
    connect = {(a.args[0].value, a.args[1].value) for a in state if a.pred == "connect"}
    assert connect == set(env.connected())
    assert all((x, y) in env.placement.steps for x, y in connect)
    check_transition_like(state)


def check_transition_like(state):
    from hilp.logic.transitions import Transition

    check_transition(Transition(state, atom("achieve_obj", 1), state, False), SIG, "<test>")


def test_failed_attempt_restores_the_world():
    domain = make("robot_nav", "train")
    domain.reset(seed=0)
    env = domain.u
    before = (env.body.snapshot(), env.symbolic_state())
    subgoal = labels.subgoal(circle_of(env, "yellow"))  # red not yet visited
    out = attempt(domain, subgoal, domain.oracle(), 2, domain.budget, np.random.default_rng(0))
    assert domain.budget == env.option_budget == 300
    assert not out.transition.success and out.transition.next_state == out.transition.state
    # the oracle drives into yellow, which does not count before red: blocked, so no second trial
    assert out.outcomes == (False,) and out.trials[0].blocked and 0 < out.transition.steps < 300
    assert (env.body.snapshot(), env.symbolic_state()) == before


def test_failed_attempt_without_a_block_runs_every_trial_for_the_whole_budget(parked):
    domain = make("robot_nav", "train")
    domain.reset(seed=0)
    env = domain.u
    before = (env.body.snapshot(), env.symbolic_state())

    out = attempt(domain, labels.subgoal(circle_of(env, "red")), parked, 2, domain.budget, np.random.default_rng(0))
    assert not out.transition.success and out.transition.next_state == out.transition.state
    assert out.transition.steps == 2 * 300 and out.outcomes == (False, False)
    assert (env.body.snapshot(), env.symbolic_state()) == before


def test_noise_records_successes_as_failures():
    clean = list(record(make("robot_nav", "train"), episodes=4, seed=0))
    noisy = list(record(make("robot_nav", "train"), episodes=4, seed=0, noise=0.5))
    assert sum(t.success for t in noisy) < sum(t.success for t in clean)
    assert all(t.next_state == t.state for t in noisy if not t.success)


@pytest.mark.parametrize("name, episodes", [("train", 12), ("test1", 4), ("test2", 4)])
def test_reference_rules_agree_with_the_environment(name, episodes):
    sim = Simulator(load_rules(shipped("robot_nav", "reference.lp"), SIG), SIG)
    log = list(record(make("robot_nav", name), episodes=episodes, seed=1))
    for t in log:
        check_transition(t, SIG, "<record>")
    assert any(t.success for t in log) and any(not t.success for t in log)
    predictions = sim.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in log])
    for t, p in zip(log, predictions):
        assert p.success == t.success, (t.state, t.subgoal)
        if t.success:
            assert dynamic_atoms(p.next_state, SIG) == dynamic_atoms(t.next_state, SIG)


def test_record_is_reproducible_and_labelled():
    a = list(record(make("robot_nav", "train"), episodes=3, seed=5))
    b = list(record(make("robot_nav", "train"), episodes=3, seed=5))
    assert a == b
    assert {t.env for t in a} == {"robot_nav:train"} and [t.episode for t in a] == sorted(t.episode for t in a)
    assert all(t.steps > 0 and math.isfinite(t.reward) for t in a)


def test_symbolic_state_is_an_immutable_set():
    import gymnasium as gym

    env = gym.make("hilp/RobotNav-v0", layout="train")
    env.reset(seed=0)
    assert isinstance(env.unwrapped.symbolic_state(), frozenset)

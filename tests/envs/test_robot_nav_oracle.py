"""``connect(X,Y)`` agrees with the physics: the oracle enters Y within T_s exactly where it holds.

The oracle also makes no side visits (it steers around every circle but its target), and the CLI
writes its transitions as a log.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from hilp.agents.domain import make
from hilp.agents.solver import attempt
from hilp.cli import main
from hilp.envs.robot_nav import labels
from hilp.envs.robot_nav.env import RobotNavEnv
from hilp.envs.robot_nav.oracle import Oracle

BUDGET = 300


def entry_step(env, oracle, target: int, budget: int):
    """Steps until the robot centre first enters circle ``target`` (None within budget), and
    whether it entered any other circle before; the world is restored afterwards."""
    saved = env.snapshot()
    centres, r = env.placement.centres, env.layout.circle_radius
    inside = np.linalg.norm(centres - [env.body.x, env.body.y], axis=1) < r
    oracle.start(env, target)
    arrived, side = None, False
    for t in range(1, budget + 1):
        env.advance(oracle.act(env, target))
        now = np.linalg.norm(centres - [env.body.x, env.body.y], axis=1) < r
        entered = now & ~inside
        inside = now
        if entered[target - 1]:
            arrived = t
            break
        side |= bool(entered.any())
    env.restore(saved)
    return arrived, side


def check_episode(domain, rng) -> tuple:
    """Check every (place, target) pair along one episode walked by the oracle; counts (true, false)."""
    env = domain.u
    oracle, policy = Oracle(), domain.oracle()
    connected = env.connected()
    seen = [0, 0]
    for _ in range(env.n):
        here = "start" if env.at == 0 else env.at
        for target in range(1, env.n + 1):
            if target == env.at:
                continue
            arrived, side = entry_step(env, oracle, target, BUDGET)
            says = (here, target) in connected
            assert (arrived is not None) == says, (here, target, env.placement.steps[(here, target)], arrived)
            assert not side, (here, target)
            seen[not says] += 1
        # Move on to a circle the oracle can visit, as an explorer would.
        options = [y for y in range(1, env.n + 1) if y != env.at and (here, y) in connected and env.layout.counts(env.layout.circles[y - 1], env.visited_colours)]
        if not options:
            break
        if attempt(domain, labels.subgoal(int(rng.choice(options))), policy, 1, domain.budget, rng).goal_reached:
            break
    return tuple(seen)


@pytest.mark.parametrize("name, episodes", [("train", 20), ("test1", 6), ("test2", 8)])
def test_oracle_arrives_within_budget_exactly_where_connect_holds(name, episodes):
    domain = make("robot_nav", name)
    assert domain.budget == domain.u.option_budget == BUDGET
    domain.reset(seed=11)
    rng = np.random.default_rng(0)
    true_pairs = false_pairs = 0
    for episode in range(episodes):
        if episode:
            domain.u.reset()
        t, f = check_episode(domain, rng)
        true_pairs, false_pairs = true_pairs + t, false_pairs + f
    assert true_pairs > 0 and false_pairs > 0


def test_connect_is_symmetric_between_circles_and_deterministic():
    a, b = RobotNavEnv("test1"), RobotNavEnv("test1")
    a.reset(seed=4)
    b.reset(seed=4)
    assert a.placement.steps == b.placement.steps
    for (x, y), n in a.placement.steps.items():
        if x != "start":
            assert a.placement.steps[(y, x)] == n


def test_successful_option_changes_only_the_target_and_its_event():
    domain = make("robot_nav", "train")
    domain.reset(seed=2)
    env = domain.u
    red = env.layout.circles.index("red") + 1
    if ("start", red) not in env.connected():
        pytest.skip("red is out of reach from the start in this seeded placement")
    out = attempt(domain, labels.subgoal(red), domain.oracle(), 3, domain.budget, np.random.default_rng(0))
    t = out.transition
    assert t.success and out.outcomes == (True,) and 0 < t.steps < BUDGET
    assert t.next_state - t.state == {_atom("achieve_obj", red), _atom("visited_red")}
    assert t.state - t.next_state == {_atom("achieve_obj", "start")}


def _atom(*args):
    from hilp.logic.terms import atom

    return atom(*args)


def test_cli_record_writes_a_log(tmp_path, capsys):
    out = tmp_path / "nav.jsonl"
    code = main(["record", "--env", "robot_nav", "--layout", "train", "--episodes", "3", "--seed", "0", "-o", str(out)])
    assert code == 0
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert rows and {r["env"] for r in rows} == {"robot_nav:train"}
    assert rows[0]["state"][0] == "achieve_obj(start)" or "achieve_obj(start)" in rows[0]["state"]
    assert "wrote" in capsys.readouterr().out


def test_cli_render_writes_a_png(tmp_path):
    out = tmp_path / "nav.png"
    assert main(["render", "--env", "robot_nav", "--layout", "test2", "--seed", "0", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

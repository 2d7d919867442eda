"""Labelling L(s) under partial observation, and the one-key semantics the reference rules assume."""

from __future__ import annotations

import pytest

from hilp.envs.room.env import RoomEnv
from hilp.envs.room.oracle import OraclePolicy
from hilp.envs.room.subtask import run_subtask
from hilp.logic.terms import atom

# Three rooms in a row: the start room 1 holds a red key, room 2 a green key, a green lock 2-3.
ROW = "\n".join(
    [
        "#############",
        "#S.r#.g.#..T#",
        "#.......G...#",
        "#...#...#...#",
        "#############",
    ]
) + "\n"

RED, GREEN = 0, 1


def names(atoms) -> set:
    return {str(a) for a in atoms}


@pytest.fixture
def train():
    env = RoomEnv(map="train")
    env.reset(seed=0)
    return env, OraclePolicy(env)


@pytest.fixture
def row(tmp_path):
    path = tmp_path / "row.txt"
    path.write_text(ROW)
    env = RoomEnv(map=str(path))
    env.reset(seed=0)
    return env, OraclePolicy(env)


def go(env, oracle, *rooms):
    """Walk through adjacent rooms with the oracle; every step must succeed."""
    out = []
    for room in rooms:
        t = run_subtask(env, room, oracle)
        assert t.success, f"could not reach room {room} from {env.room}"
        out.append(t)
    return out


def test_start_state_knows_only_the_start_room(train):
    env, _ = train
    assert names(env.symbolic_state()) == {"reach_room(1)", "visited(1)", "connect(1,2)", "connect(2,1)", "connect(1,5)", "connect(5,1)"}


def test_a_rooms_corridors_become_known_when_visited(train):
    env, oracle = train
    go(env, oracle, 2)
    s = names(env.symbolic_state())
    assert {"reach_room(2)", "visited(1)", "visited(2)", "connect(2,6)", "connect(6,2)"} <= s
    assert "reach_room(1)" not in s
    assert not any("(3" in a or ",3" in a for a in s)  # a wall between 2 and 3; room 3 unseen


def test_locks_are_listed_both_ways_once_either_room_was_visited(train):
    env, oracle = train
    assert not any(a.startswith("lock") for a in names(env.symbolic_state()))
    go(env, oracle, 2, 6)
    s = names(env.symbolic_state())
    assert {"lock(6,7,red)", "lock(7,6,red)"} <= s
    assert "connect(7,3)" not in s  # room 7 not seen yet


def test_a_rooms_key_is_observed_on_arrival(train):
    env, oracle = train
    go(env, oracle, 5, 9)
    t = run_subtask(env, 13, oracle)
    assert "room_has_key_color(13,red)" not in names(t.state)
    assert {"room_has_key_color(13,red)", "has_key_color(red)", "visited(13)"} <= names(t.next_state)


def test_the_robot_on_a_corridor_is_still_in_its_room(train):
    env, _ = train
    env.step(2)
    env.step(2)  # onto the corridor 1-5 at row 4, column 2
    assert env.cell == (4, 2) and env.room == 1
    assert "reach_room(1)" in names(env.symbolic_state())


def test_lock_opens_only_with_matching_key(train):
    env, oracle = train
    go(env, oracle, 2, 6)
    at_six = env.get_state()
    assert not run_subtask(env, 7, oracle).success
    env.set_state(at_six._replace(held=GREEN))
    assert not run_subtask(env, 7, oracle).success
    env.set_state(at_six._replace(held=RED))
    assert run_subtask(env, 7, oracle).success


def test_passing_a_lock_does_not_use_the_key_up(train):
    env, oracle = train
    go(env, oracle, 2, 6)
    env.set_state(env.get_state()._replace(held=RED))
    for t in go(env, oracle, 7, 6, 7, 6):
        assert "has_key_color(red)" in names(t.next_state)
    assert env.held_key == "red"


def test_key_in_start_room_is_picked_up_at_reset(row):
    env, _ = row
    s = names(env.symbolic_state())
    assert {"has_key_color(red)", "room_has_key_color(1,red)"} <= s and env.held_key == "red"


def test_picking_up_a_key_drops_the_one_held(row):
    env, oracle = row
    (t,) = go(env, oracle, 2)
    held = {a for a in names(t.next_state) if a.startswith("has_key_color")}
    assert held == {"has_key_color(green)"}


def test_entering_a_key_room_again_picks_its_key_up_again(row):
    env, oracle = row
    go(env, oracle, 2, 1)
    assert env.held_key == "red"
    go(env, oracle, 2)
    assert env.held_key == "green"
    (t,) = go(env, oracle, 3)
    assert t.reward == 100 - t.steps and env.terminated
    assert atom("reach_room", 3) in t.next_state

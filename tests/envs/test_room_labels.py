"""Labelling L(s) under partial observation, and the one-key semantics the reference rules assume."""

from __future__ import annotations

import numpy as np
import pytest

from hilp.agents.domain import make
from hilp.agents.solver import attempt
from hilp.envs.room.layout import goal_room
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


class Walker:
    """The room domain and its oracle low level: ``env`` the unwrapped env, ``run(room)`` one attempt."""

    def __init__(self, world: str):
        self.domain = make("room", world)
        self.domain.reset(seed=0)
        self.env = self.domain.u
        self.oracle = self.domain.oracle()
        self.rng = np.random.default_rng(0)

    def run(self, room: int):
        """The oracle attempting ``reach_room(room)`` once, as ``hilp record`` does: the transition."""
        return attempt(self.domain, atom("reach_room", room), self.oracle, 1, self.domain.record_budget, self.rng).transition


@pytest.fixture
def train():
    w = Walker("train")
    return w.env, w


@pytest.fixture
def row(tmp_path):
    path = tmp_path / "row.txt"
    path.write_text(ROW)
    w = Walker(str(path))
    return w.env, w


def go(walk, *rooms):
    """Walk through adjacent rooms with the oracle; every step must succeed."""
    out = []
    for room in rooms:
        t = walk.run(room)
        assert t.success, f"could not reach room {room} from {walk.env.room}"
        out.append(t)
    return out


def test_start_state_knows_only_the_start_room(train):
    env, _ = train
    assert names(env.symbolic_state()) == {"reach_room(1)", "visited(1)", "connect(1,2)", "connect(2,1)", "connect(1,5)", "connect(5,1)"}


def test_a_rooms_corridors_become_known_when_visited(train):
    env, walk = train
    go(walk, 2)
    s = names(env.symbolic_state())
    assert {"reach_room(2)", "visited(1)", "visited(2)", "connect(2,6)", "connect(6,2)"} <= s
    assert "reach_room(1)" not in s
    assert not any("(3" in a or ",3" in a for a in s)  # a wall between 2 and 3; room 3 unseen


def test_locks_are_listed_both_ways_once_either_room_was_visited(train):
    env, walk = train
    assert not any(a.startswith("lock") for a in names(env.symbolic_state()))
    go(walk, 2, 6)
    s = names(env.symbolic_state())
    assert {"lock(6,7,red)", "lock(7,6,red)"} <= s
    assert "connect(7,3)" not in s  # room 7 not seen yet


def test_a_rooms_key_is_observed_on_arrival(train):
    env, walk = train
    go(walk, 5, 9)
    t = walk.run(13)
    assert "room_has_key_color(13,red)" not in names(t.state)
    assert {"room_has_key_color(13,red)", "has_key_color(red)", "visited(13)"} <= names(t.next_state)


def test_the_robot_on_a_corridor_is_still_in_its_room(train):
    env, _ = train
    env.step(2)
    env.step(2)  # onto the corridor 1-5 at row 4, column 2
    assert env.cell == (4, 2) and env.room == 1
    assert "reach_room(1)" in names(env.symbolic_state())


def test_lock_opens_only_with_matching_key(train):
    env, walk = train
    go(walk, 2, 6)
    at_six = env.get_state()
    assert not walk.run(7).success
    env.set_state(at_six._replace(held=GREEN))
    assert not walk.run(7).success
    env.set_state(at_six._replace(held=RED))
    assert walk.run(7).success


def test_passing_a_lock_does_not_use_the_key_up(train):
    env, walk = train
    go(walk, 2, 6)
    env.set_state(env.get_state()._replace(held=RED))
    for t in go(walk, 7, 6, 7, 6):
        assert "has_key_color(red)" in names(t.next_state)
    assert env.held_key == "red"


def test_key_in_start_room_is_picked_up_at_reset(row):
    env, _ = row
    s = names(env.symbolic_state())
    assert {"has_key_color(red)", "room_has_key_color(1,red)"} <= s and env.held_key == "red"


def test_picking_up_a_key_drops_the_one_held(row):
    env, walk = row
    (t,) = go(walk, 2)
    held = {a for a in names(t.next_state) if a.startswith("has_key_color")}
    assert held == {"has_key_color(green)"}


def test_entering_a_key_room_again_picks_its_key_up_again(row):
    env, walk = row
    go(walk, 2, 1)
    assert env.held_key == "red"
    go(walk, 2)
    assert env.held_key == "green"
    (t,) = go(walk, 3)
    assert t.reward == 100 - t.steps and env.terminated
    assert atom("reach_room", 3) in t.next_state


def test_goal_room_reads_reach_room_atoms_only():
    assert goal_room(atom("reach_room", 4)) == 4 and goal_room(4) == 4
    with pytest.raises(ValueError, match="reach_room"):
        goal_room(atom("visited", 4))

"""Reference rules against the environment on generated maps and with a random low-level policy.

Generated maps reach the corner cases the built-in maps may miss: a key in the start room, keys of
the colour already held, several locks of one colour, rooms with no corridor at all.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.agents.solver import attempt
from hilp.envs.room.constants import KEY_CHARS, LOCK_CHARS
from hilp.envs.room.maps import BUILTIN_MAPS, parse_map
from hilp.logic.contract import dynamic_atoms
from hilp.logic.errors import InputError
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator
from hilp.logic.terms import atom

SIG = Signature.from_file(shipped("room", "signature.lp"))
REFERENCE = Simulator(load_rules(shipped("room", "reference.lp"), SIG), SIG)


@st.composite
def map_texts(draw) -> str:
    rows, cols = draw(st.sampled_from([(1, 2), (1, 3), (2, 2), (2, 3), (3, 3)]))
    grid = [["#"] * (4 * cols + 1) for _ in range(4 * rows + 1)]
    for i in range(rows):
        for j in range(cols):
            for r in range(3):
                for c in range(3):
                    grid[4 * i + 1 + r][4 * j + 1 + c] = "."
    door = st.sampled_from("..." + LOCK_CHARS[:3] + "##")  # open, a lock of 3 colours, or wall
    for i in range(rows):
        for j in range(cols):
            if j + 1 < cols:
                grid[4 * i + 1 + draw(st.integers(0, 2))][4 * j + 4] = draw(door)
            if i + 1 < rows:
                grid[4 * i + 4][4 * j + 1 + draw(st.integers(0, 2))] = draw(door)
    n = rows * cols
    start, target = draw(st.lists(st.integers(0, n - 1), min_size=2, max_size=2, unique=True))
    keys = {room: draw(st.sampled_from(KEY_CHARS[:3] + "..")) for room in range(n)}
    for room in range(n):
        i, j = divmod(room, cols)
        grid[4 * i + 2][4 * j + 2] = keys[room]
    for room, ch, (r, c) in ((start, "S", (1, 1)), (target, "T", (3, 3))):
        i, j = divmod(room, cols)
        grid[4 * i + r][4 * j + c] = ch
    return "\n".join("".join(row) for row in grid) + "\n"


def disagreements(transitions) -> list:
    predictions = REFERENCE.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in transitions])
    return [
        (t, p)
        for t, p in zip(transitions, predictions)
        if p.success != t.success or (t.success and dynamic_atoms(p.next_state, SIG) != dynamic_atoms(t.next_state, SIG))
    ]


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=map_texts(), seed=st.integers(0, 2**16))
def test_reference_rules_agree_on_generated_maps(text, seed):
    try:
        parse_map(text, "generated.txt", name="generated")
    except InputError:
        assume(False)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "generated.txt"
        path.write_text(text)
        domain = make("room", str(path))
        domain.record_subgoals = 40
        transitions = list(record(domain, episodes=2, seed=seed))
    assert transitions and {t.env for t in transitions} == {"room:generated"}
    assert disagreements(transitions) == []


class RandomWalk:
    """An immature option: a uniformly random action each step, drawn from the solver's rng."""

    reads_input = False

    def begin(self, subgoal, x) -> bool:
        return True

    def act(self, x, rng, explore, epsilon):
        return int(rng.integers(4))


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_a_random_low_level_policy_never_achieves_what_the_rules_forbid(name):
    """With an immature option success can fail where the rules allow it, never the other way;
    and every success has the effects the rules predict."""
    domain = make("room", name)
    domain.reset(seed=0)
    env = domain.u
    rng = np.random.default_rng(0)
    policy = RandomWalk()
    transitions = []
    for _ in range(300):
        room = int(rng.choice(env.map.lattice_neighbours(env.room)))
        transitions.append(attempt(domain, atom("reach_room", room), policy, 2, 40, rng).transition)
        if domain.solved:
            domain.reset(seed=int(rng.integers(2**31)))
    assert any(t.success for t in transitions)
    bad = disagreements(transitions)
    assert all(p.success and not t.success for t, p in bad)


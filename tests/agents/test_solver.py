"""The subtask solver on the room domain: K trials from a saved state, restoring on failure, steps
of all trials, noise; the room domain's trial ends when the robot leaves its room."""

from __future__ import annotations

import numpy as np
import pytest

from hilp.agents.domain import make
from hilp.agents.solver import attempt
from hilp.envs.room.constants import NO_COLOR, UP
from hilp.envs.room.maps import BUILTIN_MAPS
from hilp.logic.terms import atom


def reach(room: int):
    return atom("reach_room", room)


@pytest.fixture
def domain():
    d = make("room", "train")
    d.reset(seed=0)
    return d


def oracle_attempt(domain, room: int, trials: int = 1, **kw):
    """The oracle of ``hilp record`` attempting ``reach_room(room)``: the transition."""
    return attempt(domain, reach(room), domain.oracle(), trials, domain.record_budget, np.random.default_rng(0), **kw).transition


class AlwaysUp:
    """A policy that walks up, whatever the subgoal."""

    reads_input = False

    def begin(self, subgoal, x) -> bool:
        return True

    def act(self, x, rng, explore, epsilon):
        return UP


class GiveUpFirst:
    """Gives up on the first trial, then follows the oracle."""

    reads_input = False

    def __init__(self, domain):
        self.oracle, self.trials = domain.oracle(), 0

    def begin(self, subgoal, x) -> bool:
        self.trials += 1
        return self.oracle.begin(subgoal, x)

    def act(self, x, rng, explore, epsilon):
        return None if self.trials == 1 else self.oracle.act(x, rng, explore, epsilon)


def test_subtask_through_open_corridor_succeeds(domain):
    t = oracle_attempt(domain, 2)
    assert t.success and domain.u.room == 2 and t.subgoal == reach(2)
    assert t.reward == -t.steps and 0 < t.steps <= 6
    assert t.env == "room:train"


def test_failed_subtask_restores_the_world(domain):
    domain.u.step(1)
    before = domain.u.get_state()
    t = oracle_attempt(domain, 3)  # room 3 is unknown and not next door
    assert not t.success and t.next_state == t.state
    assert domain.u.get_state() == before


def test_option_ends_as_soon_as_the_robot_leaves_its_room(domain):
    oracle_attempt(domain, 2)
    oracle_attempt(domain, 1)
    t = oracle_attempt(domain, 6)  # known route 1-2-6: the robot enters room 2 first
    assert not t.success and domain.u.room == 1 and t.steps > 0


def test_steps_count_every_trial(domain):
    att = attempt(domain, reach(5), AlwaysUp(), 3, 7, np.random.default_rng(0))
    t = att.transition
    assert not t.success and t.steps == 21 and t.reward == -21
    assert att.outcomes == (False, False, False) and [tr.steps for tr in att.trials] == [7, 7, 7]


def test_first_successful_trial_is_kept(domain):
    policy = GiveUpFirst(domain)
    att = attempt(domain, reach(5), policy, 3, domain.record_budget, np.random.default_rng(0))
    assert att.transition.success and policy.trials == 2 and domain.u.room == 5
    assert att.outcomes == (False, True)


def test_trials_do_not_count_against_the_time_limit(domain):
    limit = domain.env.spec.max_episode_steps
    attempt(domain, reach(5), AlwaysUp(), 3, limit, np.random.default_rng(0))  # 3 × limit steps on the unwrapped env
    for _ in range(limit - 1):
        assert not domain.env.step(UP)[3]
    assert domain.env.step(UP)[3]


def test_noise_turns_successes_into_failures_with_its_rate(domain):
    rng = np.random.default_rng(0)
    oracle = domain.oracle()
    saved = domain.u.get_state()
    outcomes = []
    for _ in range(400):
        t = attempt(domain, reach(2), oracle, 1, domain.record_budget, rng, noise=0.3).transition
        outcomes.append(t.success)
        if not t.success:
            assert domain.u.get_state() == saved and t.next_state == t.state
        domain.u.set_state(saved)
    assert 0.6 < np.mean(outcomes) < 0.8


def test_noise_is_drawn_from_the_given_rng_and_only_on_a_would_be_success(domain):
    saved = domain.u.get_state()

    def outcomes(seed):
        rng, out = np.random.default_rng(seed), []
        for _ in range(50):
            out.append(attempt(domain, reach(2), domain.oracle(), 1, domain.record_budget, rng, noise=0.5).transition.success)
            domain.u.set_state(saved)
        return out

    assert outcomes(1) == outcomes(1) and outcomes(1) != outcomes(2)
    rng = np.random.default_rng(3)
    before = rng.bit_generator.state
    t = attempt(domain, reach(3), domain.oracle(), 1, domain.record_budget, rng, noise=0.5).transition  # fails anyway
    assert not t.success and rng.bit_generator.state == before


def test_trials_must_be_at_least_one(domain):
    with pytest.raises(ValueError, match="at least 1"):
        attempt(domain, reach(2), domain.oracle(), 0, domain.record_budget, np.random.default_rng(0))


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_oracle_passes_every_passable_corridor_of_the_start_room(name):
    domain = make("room", name)
    domain.reset(seed=0)
    u = domain.u
    saved = u.get_state()
    for ps in u.layout.passages[u.room]:
        u.set_state(saved)
        t = oracle_attempt(domain, ps.to)
        assert t.success == (ps.color == NO_COLOR or ps.color == saved.held)

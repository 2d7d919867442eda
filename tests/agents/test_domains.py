"""Every registered domain keeps the Domain protocol: env, labelling, save/restore, rules, solver, record."""

import subprocess
import sys

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from hilp.agents import domain as registry
from hilp.agents.domain import Domain, Policy
from hilp.agents.record import record
from hilp.agents.solver import attempt
from hilp.logic.check import score
from hilp.logic.errors import InputError
from hilp.logic.rulefile import load_rules
from hilp.logic.simulate import Simulator
from hilp.logic.signature import Signature
from hilp.logic.transitions import read_log

NAMES = registry.names()


def test_hilps_own_domains_come_from_the_entry_point_group():
    assert {"room", "robot_nav"} <= set(NAMES)
    assert registry.domain_class("room").name == "room"


def test_unknown_domain_names_the_registered_ones():
    with pytest.raises(InputError) as err:
        registry.domain_class("no_such_world")
    assert "room" in str(err.value) and "robot_nav" in str(err.value)


def test_register_adds_a_domain_in_this_process():
    cls = registry.domain_class("room")

    class Renamed(cls):
        name = "room_again"

    registry.register("room_again", Renamed)
    try:
        assert "room_again" in registry.names() and isinstance(registry.make("room_again"), Domain)
    finally:
        registry._registered.pop("room_again")


@pytest.mark.parametrize("name", NAMES)
def test_domain_keeps_the_protocol_and_its_env_passes_check_env(name):
    d = registry.make(name)
    assert isinstance(d, Domain) and isinstance(d.oracle(), Policy)
    assert d.world in d.worlds and d.name == name
    check_env(d.env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("name", NAMES)
def test_reset_is_seeded_and_the_goal_is_a_set_of_atoms(name):
    d = registry.make(name)
    first = d.reset(seed=3)
    assert d.reset(seed=3) == first
    assert isinstance(d.goal, frozenset) and d.goal and not d.goal <= first
    assert d.subgoals(first) and all(g.pred == d.signature.subgoal.name for g in d.subgoals(first))


@pytest.mark.parametrize("name", NAMES)
def test_failed_attempt_restores_the_world_and_success_moves_it(name):
    d = registry.make(name)
    rng = np.random.default_rng(0)
    d.reset(seed=1)
    oracle = d.oracle()
    seen = {True: 0, False: 0}
    for _ in range(30):
        before, saved = d.state(), d.save()
        att = attempt(d, d.explore(rng), oracle, 2, d.record_budget, rng)
        t = att.transition
        assert t.state == before and t.env == f"{name}:{d.world}"
        assert att.outcomes[-1] == t.success and not any(att.outcomes[:-1])
        assert t.steps == sum(trial.steps for trial in att.trials)
        if t.success:
            assert d.state() == t.next_state != before
        else:
            assert d.state() == before and t.next_state == before
            d.restore(saved)
            assert d.state() == before
        seen[t.success] += 1
        if d.solved:
            d.reset(seed=int(rng.integers(100)))
    assert seen[True] and seen[False]


@pytest.mark.parametrize("name", NAMES)
def test_reference_rules_explain_the_shipped_example_and_a_recorded_log(name, tmp_path):
    cls = registry.domain_class(name)
    sig = Signature.from_file(cls.rules_dir() / "signature.lp")
    rules = load_rules(cls.rules_dir() / "reference.lp", sig)
    sim = Simulator(rules, sig)
    example = score(sim, read_log(cls.rules_dir() / "example.jsonl", sig))
    assert example.precondition_accuracy == 1.0 and example.next_state_accuracy == 1.0
    recorded = list(record(registry.make(name), episodes=2, seed=0))
    assert {t.episode for t in recorded} == {0, 1}
    got = score(sim, recorded)
    assert got.precondition_accuracy == 1.0 and got.next_state_accuracy == 1.0


@pytest.mark.parametrize("name", NAMES)
def test_record_imports_no_torch(name, tmp_path):
    out = tmp_path / "log.jsonl"
    code = ("import sys; from hilp.cli import main; "
            f"rc = main(['record', '--env', {name!r}, '--episodes', '1', '-o', {str(out)!r}]); "
            "print(rc, 'torch' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.split()[-2:] == ["0", "False"], done.stderr
    assert out.stat().st_size > 0

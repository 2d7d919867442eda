"""``hilp record`` and ``hilp render`` for rooms; the reference rules agree with the environment."""

from __future__ import annotations

import json

import matplotlib.image
import pytest

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.cli import main
from hilp.envs.room.maps import BUILTIN_MAPS
from hilp.logic.contract import dynamic_atoms
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator
from hilp.logic.transitions import read_log


@pytest.fixture(scope="module")
def signature():
    return Signature.from_file(shipped("room", "signature.lp"))


@pytest.fixture(scope="module")
def reference(signature):
    return Simulator(load_rules(shipped("room", "reference.lp"), signature), signature)


def room(world: str, subgoals: int):
    """The room domain on ``world`` whose explorer makes up to ``subgoals`` attempts per episode."""
    domain = make("room", world)
    domain.record_subgoals = subgoals
    return domain


def disagreements(transitions, simulator, signature) -> list:
    predictions = simulator.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in transitions])
    bad = []
    for t, p in zip(transitions, predictions):
        if p.success != t.success or (t.success and dynamic_atoms(p.next_state, signature) != dynamic_atoms(t.next_state, signature)):
            bad.append((t, p))
    return bad


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_reference_rules_agree_with_the_environment(name, reference, signature):
    transitions = list(record(make("room", name), episodes=6, seed=11))
    assert disagreements(transitions, reference, signature) == []


def test_reference_rules_agree_on_many_episodes_with_several_trials(reference, signature):
    transitions = list(record(room("test2", subgoals=200), episodes=8, seed=5, trials=3))
    assert any(t.success and t.subgoal.args[0].value == 15 for t in transitions)  # the target was reached
    assert disagreements(transitions, reference, signature) == []


def test_noisy_failures_contradict_the_reference_rules(reference, signature):
    transitions = list(record(make("room", "train"), episodes=3, seed=0, noise=0.5))
    bad = disagreements(transitions, reference, signature)
    assert bad and all(not t.success and p.success for t, p in bad)


def test_log_holds_successes_and_failures_with_its_fields():
    transitions = list(record(make("room", "train"), episodes=3, seed=0))
    assert {t.success for t in transitions} == {True, False}
    assert {t.episode for t in transitions} == {0, 1, 2}
    assert all(t.env == "room:train" and isinstance(t.steps, int) and isinstance(t.reward, int) for t in transitions)


def test_record_is_deterministic_per_seed():
    a = [t.to_json() for t in record(make("room", "test1"), episodes=3, seed=4)]
    b = [t.to_json() for t in record(make("room", "test1"), episodes=3, seed=4)]
    c = [t.to_json() for t in record(make("room", "test1"), episodes=3, seed=5)]
    assert a == b and a != c


def test_on_episode_is_called_after_each_episode():
    calls = []
    list(record(make("room", "train"), episodes=4, seed=0, on_episode=lambda: calls.append(1)))
    assert len(calls) == 4


def test_episode_ends_on_reaching_the_target():
    for t in record(room("train", subgoals=200), episodes=20, seed=0):
        if t.success and t.subgoal.args[0].value == 16:
            assert t.reward > 0
            break
    else:
        pytest.fail("no episode reached the target room in 20 episodes")


def test_cli_record_writes_a_log_the_signature_accepts(tmp_path, signature):
    out = tmp_path / "room.jsonl"
    assert main(["record", "--env", "room", "--map", "train", "--episodes", "2", "--seed", "0", "-o", str(out)]) == 0
    transitions = read_log(out, signature)
    assert transitions and transitions[0].env == "room:train"
    first = json.loads(out.read_text().splitlines()[0])
    assert {"state", "subgoal", "next_state", "success", "reward", "steps", "episode", "env"} <= set(first)


def test_cli_record_takes_a_map_path(tmp_path):
    path = tmp_path / "mine.txt"
    path.write_text(shipped("room", "maps", "train.txt").read_text())
    out = tmp_path / "mine.jsonl"
    assert main(["record", "--env", "room", "--map", str(path), "--episodes", "1", "-o", str(out)]) == 0
    assert '"env": "room:mine"' in out.read_text()


def test_cli_record_reports_a_bad_map_with_its_place(tmp_path, capsys):
    path = tmp_path / "bad.txt"
    path.write_text("#####\n#S.x#\n")
    assert main(["record", "--env", "room", "--map", str(path), "-o", str(tmp_path / "x.jsonl")]) == 2
    assert f"{path}:2:4: unknown character 'x'" in capsys.readouterr().err
    assert not (tmp_path / "x.jsonl").exists()


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_cli_render_writes_a_png(tmp_path, name):
    out = tmp_path / f"{name}.png"
    assert main(["render", "--env", "room", "--map", name, "-o", str(out)]) == 0
    image = matplotlib.image.imread(out)
    assert image.ndim == 3 and image.shape[0] > 200 and image.shape[1] > 200

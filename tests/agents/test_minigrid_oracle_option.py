"""hilp train --option oracle: the domain's oracle low level in the learned option's place, an ablation
that is never the default and that the run names (config.json, checkpoint, rules.lp, closing line)."""

import json

import numpy as np
import pytest

from hilp.agents.domain import Option, make
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.oracle_option import OracleOption
from hilp.agents.options import DQNOption
from hilp.agents.train import TrainConfig, make_agent
from hilp.cli import main

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--no-progress"]


def test_the_learned_option_is_the_default(locked_map):
    assert TrainConfig().option == "learned"
    agent = make_agent(TrainConfig(env="room", world=locked_map, agent="hdqn"), AgentConfig())
    assert isinstance(agent.option, DQNOption)


def test_the_oracle_option_has_the_learned_option_interface_and_learns_nothing(locked_map):
    agent = make_agent(TrainConfig(env="room", world=locked_map, agent="hdqn", option="oracle"), AgentConfig(trials=2, t_max=8))
    option = agent.option
    assert isinstance(option, OracleOption) and isinstance(option, Option)
    assert option.epsilon == 0.0 and option.eta == AgentConfig().option.eta
    result = agent.episode(1)[0]
    assert result.success  # the oracle fetches the key and opens the lock whenever the high level asks
    assert option.steps == result.env_steps  # every step shown to it, none learned from
    again = OracleOption(agent.domain.oracle())
    again.load_state_dict(option.state_dict())
    assert again.steps == option.steps
    with pytest.raises(KeyError, match="learned option"):
        again.load_state_dict(DQNOption(4, 2).state_dict())


def test_train_option_oracle_is_named_in_the_run_folder(locked_map, tmp_path, capsys):
    out = tmp_path / "oracle"
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--option", "oracle", "--episodes", "2", "--out", str(out), *FAST]) == 0
    assert "with the oracle low level (--option oracle, an ablation)" in capsys.readouterr().out
    assert json.loads((out / "config.json").read_text())["option"] == "oracle"
    assert json.loads((out / "checkpoint.json").read_text())["config"]["option"] == "oracle"
    assert "with the oracle low level" in (out / "rules.lp").read_text().splitlines()[0]
    # resuming it as a learned-option run is refused, naming the flag
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--episodes", "3", "--out", str(out), "--resume", *FAST]) == 2
    assert "--option oracle" in capsys.readouterr().err
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--option", "oracle", "--episodes", "3", "--out", str(out), "--resume", *FAST]) == 0
    learned = tmp_path / "learned"
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--episodes", "1", "--out", str(learned), *FAST]) == 0
    assert json.loads((learned / "config.json").read_text())["option"] == "learned"
    assert "oracle low level" not in (learned / "rules.lp").read_text().splitlines()[0]


def test_option_oracle_refuses_pretraining_and_unknown_kinds(locked_map, tmp_path, capsys):
    assert main(["train", "--map", locked_map, "--option", "oracle", "--pretrain", "100", "--out", str(tmp_path / "p"), *FAST]) == 2
    assert "--pretrain" in capsys.readouterr().err
    with pytest.raises(SystemExit) as err:
        main(["train", "--map", locked_map, "--option", "magic", "--out", str(tmp_path / "m"), *FAST])
    assert err.value.code == 2


def test_the_minigrid_oracle_ablation_solves_doorkey():
    pytest.importorskip("minigrid")
    agent = make_agent(TrainConfig(env="minigrid", world="MiniGrid-DoorKey-5x5-v0", agent="ilp", option="oracle", seed=0), AgentConfig(trials=2, t_max=20))
    assert isinstance(agent.option, OracleOption) and not agent.option.reads_input
    results = [r for _ in range(3) for r in agent.episode(3) if not r.model]
    assert all(r.success for r in results)  # key, door, goal: the oracle does each one the high level sets
    # every env step is one the oracle took, or one of the look-arounds after reaching a room
    assert agent.option.steps + agent.domain.looked == sum(r.env_steps for r in results)


@pytest.mark.parametrize("name", ["room", "robot_nav", "minigrid"])
def test_every_shipped_domain_oracle_is_an_option_behind_the_wrapper(name):
    if name == "minigrid":
        pytest.importorskip("minigrid")
    d = make(name)
    option = OracleOption(d.oracle())
    assert isinstance(option, Option) and option.reads_input is False

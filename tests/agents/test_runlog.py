"""hilp train's logs in the field's names: real and model episodes apart, config.json and --config,
--tensorboard, and room's info["is_success"]."""

import csv
import json
import sys

import pytest

from hilp.agents.train import Run, TrainConfig, make_agent
from hilp.cli import main

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]
CLOCK = {"seconds", "charts/SPS", "time/seconds"}


def table(path):
    with open(path, newline="") as h:
        return [{k: v for k, v in r.items() if k not in CLOCK} for r in csv.DictReader(h)]


def test_real_and_model_episodes_go_to_their_own_files_with_the_metrics_values(open_map, tmp_path):
    out = tmp_path / "r"
    assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "4", "--seed", "1", "--out", str(out), *FAST]) == 0
    metrics = table(out / "metrics.csv")
    real, model = table(out / "episodes.csv"), table(out / "model_episodes.csv")
    assert [r["global_step"] for r in real] == [m["env_steps"] for m in metrics if m["model_episode"] == "0"]
    assert [r["charts/episodic_return"] for r in real] == [m["return"] for m in metrics if m["model_episode"] == "0"]
    assert [r["charts/success_rate"] for r in real] == [m["success_rate_20"] for m in metrics if m["model_episode"] == "0"]
    assert [r["episode"] for r in real] == ["1", "2", "3", "4"]
    steps = [0] + [int(r["global_step"]) for r in real]
    assert [int(r["charts/episodic_length"]) for r in real] == [b - a for a, b in zip(steps, steps[1:])]
    assert len(model) == sum(m["model_episode"] == "1" for m in metrics) > 0
    assert {r["charts/episodic_length"] for r in model} == {"0"}
    assert [r["episode"] for r in model] == [str(i + 1) for i in range(len(model))]


def test_resume_cuts_the_episode_files_back_to_the_checkpoint(open_map, tmp_path):
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.options import OptionConfig

    def fresh(out):
        cfg = TrainConfig(world=open_map, agent="ilp", episodes=4, seed=2)
        agent = make_agent(cfg, AgentConfig(trials=2, t_max=6, option=OptionConfig(learning_starts=16)))
        return Run(agent, cfg, out)

    whole = fresh(tmp_path / "whole")
    whole.start(False)
    whole.train()
    cut = fresh(tmp_path / "cut")
    cut.start(False)
    cut.train(stop_after=2)
    with open(tmp_path / "cut" / "episodes.csv", "a") as h:  # an episode logged, then killed before its checkpoint
        h.write("999,3,0,0,0,0,0,0,0,0,0,0\n")
    with open(tmp_path / "cut" / "losses.csv", "a") as h:
        h.write("999,3,losses/option_td_loss,0.5\n1000,3,losses/opt")  # ... and a row cut short
    again = fresh(tmp_path / "cut")
    again.start(True)
    again.train()
    for name in ("episodes.csv", "model_episodes.csv", "metrics.csv", "losses.csv"):
        assert table(tmp_path / "cut" / name) == table(tmp_path / "whole" / name)


@pytest.mark.parametrize("high", ["tabular", "dqn"])
def test_losses_csv_holds_the_mean_losses_of_each_real_episode_at_its_global_step(open_map, tmp_path, high):
    out = tmp_path / high
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--episodes", "3", "--seed", "1", "--high-kind", high, "--out", str(out), *FAST]) == 0
    rows = table(out / "losses.csv")
    real = table(out / "episodes.csv")
    names = {"losses/option_td_loss"} | ({"losses/high_td_loss"} if high == "dqn" else set())
    assert {r["name"] for r in rows} == names
    for r in rows:
        assert float(r["value"]) >= 0.0 and r["global_step"] == real[int(r["episode"]) - 1]["global_step"]
    oracle = tmp_path / "oracle"  # an oracle low level and a Q table learn from no loss: a header only
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--option", "oracle", "--episodes", "2", "--out", str(oracle), *FAST]) == 0
    assert (oracle / "losses.csv").read_text() == "global_step,episode,name,value\n"


def test_config_json_holds_every_setting_and_config_runs_it_again(open_map, tmp_path):
    first = tmp_path / "a"
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--episodes", "2", "--seed", "5", "--out", str(first), *FAST]) == 0
    config = json.loads((first / "config.json").read_text())
    assert config["trials"] == 2 and config["room-budget"] == 8 and config["seed"] == 5 and config["agent"] == "hdqn"
    assert config["option-lr"] > 0 and "ilp-model-episodes" in config and "high-kind" in config
    second = tmp_path / "b"
    assert main(["train", "--config", str(first / "config.json"), "--out", str(second), "--no-progress"]) == 0
    assert table(second / "metrics.csv") == table(first / "metrics.csv")
    third = tmp_path / "c"  # the command line wins, before or after --config
    assert main(["train", "--seed", "6", "--config", str(first / "config.json"), "--episodes", "1", "--out", str(third), "--no-progress"]) == 0
    assert json.loads((third / "config.json").read_text())["seed"] == 6 and len(table(third / "episodes.csv")) == 1
    fourth = tmp_path / "d"  # ... also when the value it gives is the flag's default
    assert main(["train", "--seed", "0", "--config", str(first / "config.json"), "--episodes", "1", "--out", str(fourth), "--no-progress"]) == 0
    assert json.loads((fourth / "config.json").read_text())["seed"] == 0


def test_a_bad_config_file_is_refused_naming_it(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"trials": 2,\n "nonsense-flag": 3}\n')
    with pytest.raises(SystemExit) as e:
        main(["train", "--config", str(bad), "--out", str(tmp_path / "o")])
    assert e.value.code == 2 and f"{bad}: 'nonsense-flag' is not a setting" in capsys.readouterr().err
    bad.write_text('{"trials": 2,,}\n')
    with pytest.raises(SystemExit):
        main(["train", "--config", str(bad), "--out", str(tmp_path / "o")])
    assert f"{bad}:1:" in capsys.readouterr().err and not (tmp_path / "o").exists()


def test_tensorboard_writes_event_files(open_map, tmp_path):
    pytest.importorskip("tensorboard")
    out = tmp_path / "tb"
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--episodes", "2", "--tensorboard", "--out", str(out), *FAST]) == 0
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(out / "tb"))
    acc.Reload()
    assert {"charts/episodic_return", "charts/success_rate", "charts/SPS"} <= set(acc.Tags()["scalars"])
    assert [e.step for e in acc.Scalars("charts/episodic_return")] == [int(r["global_step"]) for r in table(out / "episodes.csv")]


def test_tensorboard_missing_says_how_to_install(open_map, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "tensorboard", None)
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--episodes", "1", "--tensorboard", "--out", str(tmp_path / "x"), *FAST]) == 2
    assert "pip install 'hilp[tensorboard]'" in capsys.readouterr().err


def test_room_info_says_is_success_on_reaching_the_target(open_map):
    import gymnasium as gym

    import hilp.envs  # noqa: F401

    env = gym.make("hilp/Room-v0", map=open_map)
    _, info = env.reset(seed=0)
    assert info["is_success"] is False
    u = env.unwrapped
    done, info = False, {}
    for a in [2, 1, 1, 1, 1, 1, 2]:  # from S down, right along the corridor row into the target room, down to T
        _, _, done, _, info = env.step(a)
        if done:
            break
    assert done and info["is_success"] is True and info["room"] == u._target_room

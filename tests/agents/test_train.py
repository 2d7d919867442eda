"""hilp train: outputs, seeded reproduction, --resume after a kill, --rules transfer, option help."""

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from hilp.cli import main
from hilp.agents.train import COLUMNS

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]


def rows(path):
    with open(path, newline="") as h:
        return [{k: v for k, v in r.items() if k != "seconds"} for r in csv.DictReader(h)]


@pytest.mark.parametrize("agent", ["hdqn", "ilp", "sdrl"])
def test_train_writes_metrics_rules_curve_and_checkpoint(agent, locked_map, tmp_path):
    out = tmp_path / agent
    assert main(["train", "--map", locked_map, "--agent", agent, "--episodes", "3", "--out", str(out), *FAST]) == 0
    metrics = rows(out / "metrics.csv")
    assert list(metrics[0]) == [c for c in COLUMNS if c != "seconds"]
    real = [r for r in metrics if r["model_episode"] == "0"]
    assert [int(r["real_episode"]) for r in real] == [1, 2, 3]
    steps = [int(r["env_steps"]) for r in real]
    assert steps == sorted(steps) and steps[0] > 0
    assert (out / "curve.png").stat().st_size > 0
    state = json.loads((out / "checkpoint.json").read_text())
    assert (out / state["tensors"]).exists() and state["agent"]["real_episodes"] == 3
    logged = (out / "transitions.jsonl").read_text().splitlines()
    assert len(logged) == state["transitions"] == sum(int(r["high_steps"]) for r in real)
    assert (out / "rules.lp").exists() == (agent == "ilp")


def test_same_seed_same_run(open_map, tmp_path):
    for name in ("a", "b"):
        assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "3", "--seed", "4", "--out", str(tmp_path / name), *FAST]) == 0
    assert rows(tmp_path / "a" / "metrics.csv") == rows(tmp_path / "b" / "metrics.csv")
    assert (tmp_path / "a" / "transitions.jsonl").read_text() == (tmp_path / "b" / "transitions.jsonl").read_text()


def test_existing_run_needs_resume(open_map, tmp_path):
    args = ["train", "--map", open_map, "--agent", "hdqn", "--episodes", "1", "--out", str(tmp_path / "r"), *FAST]
    assert main(args) == 0
    assert main(args) == 2


def test_resume_after_kill_loses_no_logged_transition(locked_map, tmp_path):
    episodes = "12"
    cmd = [sys.executable, "-m", "hilp", "train", "--map", locked_map, "--agent", "ilp", "--episodes", episodes, "--seed", "1", *FAST]
    # Each process gets its own hash seed: the files must not depend on it.
    whole = tmp_path / "whole"
    subprocess.run(cmd + ["--out", str(whole)], check=True, capture_output=True, env=dict(os.environ, PYTHONHASHSEED="1"))
    cut = tmp_path / "cut"
    proc = subprocess.Popen(cmd + ["--out", str(cut)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=dict(os.environ, PYTHONHASHSEED="2"))
    deadline = time.time() + 60
    while time.time() < deadline:
        ck = cut / "checkpoint.json"
        if ck.exists() and json.loads(ck.read_text())["agent"]["real_episodes"] >= 3:
            break
        time.sleep(0.01)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = json.loads((cut / "checkpoint.json").read_text())["agent"]["real_episodes"]
    if done >= int(episodes):
        pytest.skip("the run finished before it could be killed")
    subprocess.run(cmd + ["--out", str(cut), "--resume"], check=True, capture_output=True, env=dict(os.environ, PYTHONHASHSEED="3"))
    assert rows(cut / "metrics.csv") == rows(whole / "metrics.csv")
    assert (cut / "transitions.jsonl").read_text() == (whole / "transitions.jsonl").read_text()
    assert (cut / "rules.lp").read_text() == (whole / "rules.lp").read_text()


def test_rules_flag_starts_from_the_given_file(locked_map, tmp_path):
    from hilp.logic.resources import shipped

    out = tmp_path / "t"
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--episodes", "1", "--rules", str(shipped("room", "reference.lp")), "--out", str(out), *FAST]) == 0
    text = (out / "rules.lp").read_text()
    assert "reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C)." in text
    assert main(["train", "--map", locked_map, "--agent", "hdqn", "--episodes", "1", "--rules", str(shipped("room", "reference.lp")), "--out", str(tmp_path / "h"), *FAST]) == 2


def test_help_of_settings_comes_from_the_dataclass_comments(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--help"])
    text = capsys.readouterr().out
    assert "ξ1: penalty for an unlearnable subtask" in text
    assert "--option-eta" in text and "--ilp-model-episodes" in text


@pytest.mark.parametrize("agent", ["hdqn", "ilp", "sdrl"])
def test_train_runs_on_robot_nav(agent, tmp_path):
    out = tmp_path / agent
    args = ["train", "--env", "robot_nav", "--layout", "train", "--agent", agent, "--episodes", "1", "--trials", "1", "--t-max", "2", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    real = [r for r in rows(out / "metrics.csv") if r["model_episode"] == "0"]
    assert len(real) == 1 and int(real[0]["env_steps"]) > 0
    assert len((out / "transitions.jsonl").read_text().splitlines()) == int(real[0]["high_steps"])


@pytest.mark.parametrize("agent", ["ilp", "sdrl"])
def test_same_seed_same_files_whatever_the_hash_seed(agent, locked_map, tmp_path):
    cmd = [sys.executable, "-m", "hilp", "train", "--map", locked_map, "--agent", agent, "--episodes", "6", "--seed", "2", *FAST]
    runs = {}
    for hash_seed in ("5", "6"):
        out = tmp_path / hash_seed
        subprocess.run(cmd + ["--out", str(out)], check=True, capture_output=True, env=dict(os.environ, PYTHONHASHSEED=hash_seed))
        runs[hash_seed] = (rows(out / "metrics.csv"), (out / "transitions.jsonl").read_text(),
                           (out / "rules.lp").read_text() if agent == "ilp" else None)
    assert runs["5"] == runs["6"]
    assert runs["5"][1]


def test_from_run_starts_with_its_options_rules_and_subtask_statistics(locked_map, open_map, tmp_path):
    import torch

    src = tmp_path / "src"
    assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "6", "--out", str(src), *FAST]) == 0
    state = json.loads((src / "checkpoint.json").read_text())
    from hilp.agents.hierarchy import AgentConfig
    from hilp.agents.train import TrainConfig, make_agent

    agent = make_agent(TrainConfig(world=locked_map, agent="ilp", from_run=str(src)), AgentConfig(trials=2, t_max=6))
    saved = torch.load(src / state["tensors"], weights_only=True)["option"]
    assert all(torch.equal(v, agent.option.state_dict()["q"][k]) for k, v in saved["q"].items())
    assert agent.table.to_json() == state["agent"]["table"] and agent.real_episodes == 0 and agent.env_steps == 0
    clauses = lambda text: [line for line in text.splitlines() if line and not line.startswith("%")]  # noqa: E731
    assert agent.n_rules > 0 and clauses(agent.rules_text()) == clauses((src / "rules.lp").read_text())
    out = tmp_path / "dst"
    assert main(["train", "--map", open_map, "--agent", "hdqn", "--episodes", "2", "--from", str(src), "--out", str(out), *FAST]) == 0
    assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "1", "--from", str(src), "--rules", str(src / "rules.lp"), "--out", str(tmp_path / "x"), *FAST]) == 2
    assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "1", "--from", str(tmp_path), "--out", str(tmp_path / "y"), *FAST]) == 2


def test_trained_rules_name_their_signature_so_check_needs_no_flag(open_map, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--map", open_map, "--agent", "ilp", "--episodes", "3", "--out", str(out), *FAST]) == 0
    assert "% signature: room\n" in (out / "rules.lp").read_text()
    capsys.readouterr()
    assert main(["check", str(out / "rules.lp"), str(out / "transitions.jsonl")]) == 0
    assert "precondition accuracy" in capsys.readouterr().out


def test_stop_at_and_max_env_steps_end_a_run_early_and_a_sweep_takes_it_as_finished(tmp_path, capsys):
    from hilp.logic.resources import shipped

    out = tmp_path / "run"
    args = ["train", "--env", "room", "--world", "train", "--agent", "ilp", "--option", "oracle", "--rules", str(shipped("room", "reference.lp")),
            "--episodes", "60", "--seed", "0", "--out", str(out), "--no-progress"]
    assert main([*args, "--stop-at", "0.9"]) == 0
    real = [r for r in csv.DictReader((out / "metrics.csv").open()) if r["model_episode"] == "0"]
    rates = [float(r["success_rate_20"]) for r in real]
    assert 20 <= len(real) < 60 and rates[-1] >= 0.9
    assert all(rate < 0.9 for rate in rates[19:-1])  # no earlier episode past the 20th reached it
    assert json.loads((out / "config.json").read_text())["stop-at"] == 0.9
    assert main([*args, "--stop-at", "0.9", "--resume"]) == 0  # resumed, it is already there: nothing more
    assert len([r for r in csv.DictReader((out / "metrics.csv").open()) if r["model_episode"] == "0"]) == len(real)
    from hilp.agents.sweep_config import finished

    assert json.loads((out / "checkpoint.json").read_text())["stopped"] is True and finished(out, 60)  # a sweep skips it
    capped = tmp_path / "capped"
    assert main([*args[:-3], "--out", str(capped), "--no-progress", "--max-env-steps", "300"]) == 0
    steps = [int(r["env_steps"]) for r in csv.DictReader((capped / "metrics.csv").open()) if r["model_episode"] == "0"]
    assert steps[-1] >= 300 and all(n < 300 for n in steps[:-1])  # stops before the episode after the cap
    assert finished(capped, 60) and not finished(tmp_path / "nothing", 60)
    with pytest.raises(SystemExit) as bad:
        main([*args[:-3], "--out", str(tmp_path / "bad"), "--stop-at", "1.5"])
    assert bad.value.code == 2
    assert "a number in [0, 1], got '1.5'" in capsys.readouterr().err

"""hilp train --eval-every: greedy evaluation episodes at fixed points of training (the paper's
form of a learning curve) into eval.csv, training left exactly as without them, resumed runs
evaluating each point once, and hilp report --metric eval plotting them."""

import csv
import json
import shutil

from hilp.agents.report import load_runs
from hilp.cli import main

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]
MAP = "; two rooms joined by an open corridor\n#########\n#S..#...#\n#.......#\n#...#..T#\n#########\n"


def rows(path):
    with open(path, newline="") as h:
        return list(csv.DictReader(h))


def train(tmp_path, name, *extra, episodes=4):
    (tmp_path / "open.txt").write_text(MAP)
    out = tmp_path / name
    assert main(["train", "--map", str(tmp_path / "open.txt"), "--agent", "ilp", "--episodes", str(episodes), "--seed", "2", "--out", str(out), *FAST, *extra]) == 0
    return out


def same_training(a, b):
    drop = lambda r: {k: v for k, v in r.items() if k != "seconds"}  # noqa: E731
    return [drop(r) for r in rows(a / "metrics.csv")] == [drop(r) for r in rows(b / "metrics.csv")] and (a / "rules.lp").read_text() == (b / "rules.lp").read_text()


def test_evaluation_points_are_written_and_training_is_as_without_them(tmp_path):
    plain = train(tmp_path, "plain")
    evald = train(tmp_path, "eval", "--eval-every", "2", "--eval-episodes", "3")
    assert not (plain / "eval.csv").exists()
    points = rows(evald / "eval.csv")
    assert [int(r["real_episode"]) for r in points] == [2, 4]
    assert all(int(r["episodes"]) == 3 and 0.0 <= float(r["success_rate"]) <= 1.0 for r in points)
    real = [r for r in rows(evald / "metrics.csv") if r["model_episode"] == "0"]
    assert [int(r["env_steps"]) for r in points] == [int(real[1]["env_steps"]), int(real[3]["env_steps"])]  # training's steps, not the evaluation's
    assert same_training(plain, evald)
    assert json.loads((evald / "config.json").read_text())["eval-every"] == 2


def test_a_resumed_run_evaluates_every_point_once_as_an_unbroken_one_does(tmp_path):
    whole = train(tmp_path, "whole", "--eval-every", "2", "--eval-episodes", "2")
    part = train(tmp_path, "part", "--eval-every", "2", "--eval-episodes", "2", episodes=2)  # (ε's schedule follows --episodes: only the evaluations are compared)
    # killed after the checkpoint of episode 2, before its evaluation was written
    shutil.copy(part / "eval.csv", tmp_path / "eval-2.csv")
    (part / "eval.csv").write_text("real_episode,env_steps,success_rate,episodes,env_steps_mean,high_steps_mean,seconds\n")
    assert main(["train", "--map", str(tmp_path / "open.txt"), "--agent", "ilp", "--episodes", "4", "--seed", "2", "--out", str(part), "--resume",
                 "--eval-every", "2", "--eval-episodes", "2", *FAST]) == 0
    drop = lambda r: {k: v for k, v in r.items() if k != "seconds"}  # noqa: E731
    got = [drop(r) for r in rows(part / "eval.csv")]
    assert [r["real_episode"] for r in got] == ["2", "4"]  # the missing point evaluated on resume, once
    assert got == [drop(r) for r in rows(whole / "eval.csv")]


def test_report_plots_the_evaluation_curve(tmp_path):
    run = train(tmp_path, "sweep/room-open/ilp/seed-2", "--eval-every", "2", "--eval-episodes", "2")
    root = tmp_path / "sweep"
    (root / "sweep.json").write_text(json.dumps({"cells": [{"dir": "room-open/ilp/seed-2", "name": "ilp", "group": "ilp", "env": "room", "world": "open", "seed": 2, "episodes": 4}]}))
    runs, _ = load_runs([root])
    assert [x for x, _ in runs[0].evals] == [int(r["env_steps"]) for r in rows(run / "eval.csv")]
    assert runs[0].curve(None, "eval") == ([x for x, _ in runs[0].evals], [y for _, y in runs[0].evals])
    assert main(["report", str(root), "--metric", "eval"]) == 0
    assert (root / "curves.png").stat().st_size > 0 and (root / "curves.svg").exists()


def test_robot_navigation_training_is_as_without_evaluation(small_layout, tmp_path):
    """With the PPO option (its own generators; rebuilding agents for the evaluation reseeds
    torch's global one, which the run puts back) the run is the same with and without evaluation."""
    fast = ["--trials", "2", "--t-max", "6", "--robot-nav-budget", "100", "--no-progress"]
    outs = []
    for name, extra in (("plain", []), ("eval", ["--eval-every", "2", "--eval-episodes", "2"])):
        out = tmp_path / name
        assert main(["train", "--env", "robot_nav", "--world", small_layout, "--agent", "ilp", "--episodes", "4", "--seed", "1", "--out", str(out), *fast, *extra]) == 0
        outs.append(out)
    assert [r["real_episode"] for r in rows(outs[1] / "eval.csv")] == ["2", "4"]
    assert same_training(*outs)


def test_a_broken_eval_file_is_a_clear_error_on_resume(tmp_path, capsys):
    run = train(tmp_path, "run", "--eval-every", "2", "--eval-episodes", "2", episodes=2)
    (run / "eval.csv").write_text("episode;rate\n1;x\n")
    capsys.readouterr()
    assert main(["train", "--map", str(tmp_path / "open.txt"), "--agent", "ilp", "--episodes", "4", "--seed", "2", "--out", str(run), "--resume",
                 "--eval-every", "2", "--eval-episodes", "2", *FAST]) == 2
    err = capsys.readouterr().err
    assert "eval.csv" in err and "not a hilp train evaluation file" in err and "Traceback" not in err

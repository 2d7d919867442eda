"""hilp eval: greedy episodes of a trained run on its own world and on another of its domain."""

import json

import pytest

from hilp.cli import main

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """One short ilp run on a two-room map, trained once for the module."""
    root = tmp_path_factory.mktemp("eval")
    (root / "open.txt").write_text("; two rooms joined by an open corridor\n#########\n#S..#...#\n#.......#\n#...#..T#\n#########\n")
    out = root / "run"
    assert main(["train", "--map", str(root / "open.txt"), "--agent", "ilp", "--episodes", "4", "--seed", "1", "--out", str(out), *FAST]) == 0
    return out


def test_eval_prints_a_table_and_writes_json_the_same_for_the_same_seed(trained, locked_map, tmp_path, capsys):
    capsys.readouterr()
    for name in ("a.json", "b.json"):
        assert main(["eval", str(trained), "--world", locked_map, "--episodes", "3", "--seed", "4", "--json", str(tmp_path / name), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "| success rate |" in out and "room:locked" in out
    a, b = (json.loads((tmp_path / n).read_text()) for n in ("a.json", "b.json"))
    assert a == b and a[0]["world"] == "room:locked" and a[0]["n"] == 3 and len(a[0]["episodes"]) == 3
    e = a[0]["episodes"][0]
    assert set(e) == {"success", "env_steps", "high_steps", "return"} and e["high_steps"] <= 6


def test_eval_learns_nothing_and_keeps_the_run_as_it_was(trained):
    before = {p.name: p.read_bytes() for p in trained.iterdir() if p.is_file()}
    assert main(["eval", str(trained), "--episodes", "2", "--no-progress"]) == 0
    assert {p.name: p.read_bytes() for p in trained.iterdir() if p.is_file()} == before


def test_greedy_episodes_start_from_the_trained_agent_each_time(trained):
    from hilp.agents.evaluate import evaluate

    ev = evaluate(trained, None, 2, seed=0)
    again = evaluate(trained, None, 1, seed=0)
    assert ev.episodes[0] == again.episodes[0] and ev.world.startswith("room:")


def test_a_folder_without_a_run_is_one_line_exit_2(tmp_path, capsys):
    assert main(["eval", str(tmp_path), "--no-progress"]) == 2
    assert "checkpoint.json: no checkpoint here" in capsys.readouterr().err


def test_eval_runs_on_robot_nav(tmp_path):
    out = tmp_path / "nav"
    assert main(["train", "--env", "robot_nav", "--layout", "train", "--agent", "hdqn", "--episodes", "1", "--trials", "1", "--t-max", "2", "--out", str(out), "--no-progress"]) == 0
    assert main(["eval", str(out), "--episodes", "1", "--no-progress", "--json", str(tmp_path / "e.json")]) == 0
    assert json.loads((tmp_path / "e.json").read_text())[0]["world"] == "robot_nav:train"

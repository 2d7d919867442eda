"""--resume reads checkpoint.json as untrusted input: a broken or hostile checkpoint ends in one
error line and exit 2, its tensor file is confined to the run folder, and the temp files a killed
run left behind are removed (issue 15, parts 3 and 5)."""

import json
import shutil

import pytest

OPEN = "; two rooms joined by an open corridor\n#########\n#S..#...#\n#.......#\n#...#..T#\n#########\n"
FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]


@pytest.fixture(scope="module")
def one_episode(tmp_path_factory):
    from hilp.cli import main

    root = tmp_path_factory.mktemp("ck")
    (root / "open.txt").write_text(OPEN)
    out = root / "run"
    assert main(["train", "--map", str(root / "open.txt"), "--agent", "hdqn", "--episodes", "1", "--out", str(out), *FAST]) == 0
    return root


def resume(cli, root, out, episodes="2"):
    return cli("train", "--map", str(root / "open.txt"), "--agent", "hdqn", "--episodes", episodes, "--out", str(out), "--resume", *FAST)


def _edit(key, value):
    def change(state):
        state[key] = value
        return state

    return change


def _drop(key):
    def change(state):
        del state[key]
        return state

    return change


CASES = {
    "truncated json": lambda text, state: text[: len(text) // 2],
    "malformed json": lambda text, state: "{not json",
    "a list": lambda text, state: "[]",
    "empty": lambda text, state: "",
    "missing tensors": lambda text, state: json.dumps(_drop("tensors")(state)),
    "missing agent": lambda text, state: json.dumps(_drop("agent")(state)),
    "missing config": lambda text, state: json.dumps(_drop("config")(state)),
    "rows a string": lambda text, state: json.dumps(_edit("rows", "3")(state)),
    "rows negative": lambda text, state: json.dumps(_edit("rows", -4)(state)),
    "recent of strings": lambda text, state: json.dumps(_edit("recent", ["x"])(state)),
    "config a list": lambda text, state: json.dumps(_edit("config", [])(state)),
    "tensors /etc/passwd": lambda text, state: json.dumps(_edit("tensors", "/etc/passwd")(state)),
    "tensors ../x": lambda text, state: json.dumps(_edit("tensors", "../checkpoint-1.pt")(state)),
    "tensors missing": lambda text, state: json.dumps(_edit("tensors", "checkpoint-99.pt")(state)),
    "agent emptied": lambda text, state: json.dumps(_edit("agent", {})(state)),
    "agent of wrong types": lambda text, state: json.dumps(_edit("agent", {k: "x" for k in state["agent"]})(state)),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_broken_checkpoint_json_is_one_error_line(cli, one_episode, tmp_path, case):
    out = tmp_path / "run"
    shutil.copytree(one_episode / "run", out)
    ck = out / "checkpoint.json"
    text = ck.read_text()
    ck.write_text(CASES[case](text, json.loads(text)))
    rc, _, err = resume(cli, one_episode, out)
    assert rc == 2, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert "checkpoint" in err


@pytest.mark.parametrize("damage", ["truncated", "garbage", "empty"])
def test_broken_tensor_file_is_one_error_line(cli, one_episode, tmp_path, damage):
    out = tmp_path / "run"
    shutil.copytree(one_episode / "run", out)
    pt = out / json.loads((out / "checkpoint.json").read_text())["tensors"]
    data = pt.read_bytes()
    pt.write_bytes({"truncated": data[: len(data) // 3], "garbage": b"\x80\x02garbage" * 10, "empty": b""}[damage])
    rc, _, err = resume(cli, one_episode, out)
    assert rc == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert "cannot load the checkpoint's tensors" in err


def test_resume_removes_stray_temp_files(cli, one_episode, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(one_episode / "run", out)
    for name in (".checkpoint.json.k1l2.tmp", ".checkpoint-2.pt.zz.tmp", ".metrics.csv.q.tmp"):
        (out / name).write_text("half")
    rc, _, err = resume(cli, one_episode, out)
    assert rc == 0, err
    assert sorted(p.name for p in out.iterdir() if p.name.endswith(".tmp")) == []
    assert json.loads((out / "checkpoint.json").read_text())["agent"]["real_episodes"] == 2


def test_out_that_is_a_file_is_refused_before_training(cli, one_episode, tmp_path):
    target = tmp_path / "afile"
    target.write_text("x")
    rc, _, err = cli("train", "--map", str(one_episode / "open.txt"), "--agent", "hdqn", "--episodes", "1", "--out", str(target), *FAST)
    assert rc == 2 and "is a file, not a folder" in err
    assert target.read_text() == "x"


def test_train_rules_with_a_script_do_not_advise_a_missing_flag(cli, one_episode, tmp_path):
    rules = tmp_path / "r.lp"
    rules.write_text("#script (python)\nimport os\n#end.\n#program precondition.\n")
    rc, _, err = cli("train", "--map", str(one_episode / "open.txt"), "--agent", "ilp", "--episodes", "1", "--out", str(tmp_path / "o"), "--rules", str(rules), *FAST)
    assert rc == 2 and "r.lp:1:1: #script is refused" in err and "--allow-scripts" not in err


@pytest.mark.parametrize("value", ["-1", "1" * 30])
def test_train_seeds_outside_the_range_are_one_line(cli, one_episode, tmp_path, value):
    rc, _, err = cli("train", "--map", str(one_episode / "open.txt"), "--agent", "hdqn", "--episodes", "1", "--seed", value, "--out", str(tmp_path / "o"), *FAST)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "--seed: a seed lies in [0, 4294967295]" in err
    assert not (tmp_path / "o").exists()

"""Outputs never destroy an input, never go through a link or onto a special file, take their mode
from the umask, and their path problems are found before the work starts (issue 15, part 3)."""

import os
import stat

import pytest

from hilp.logic.errors import OutputError
from hilp.logic.fileio import atomic_write_text, check_output
from hilp.logic.resources import shipped

SIG = str(shipped("room", "signature.lp"))
LOG = str(shipped("room", "example.jsonl"))


def bad(cli, *argv):
    rc, out, err = cli(*argv)
    assert rc == 2, (out, err)
    lines = [line for line in err.strip().splitlines() if not line.startswith("usage:")]
    assert "Traceback" not in err and len(lines) == 1, err
    return lines[0]


@pytest.fixture
def log_copy(tmp_path):
    path = tmp_path / "in.jsonl"
    path.write_bytes(open(LOG, "rb").read())
    return path


@pytest.mark.parametrize("which", ["log", "signature", "log via ..", "signature via a link"])
def test_induce_never_writes_over_an_input(cli, tmp_path, log_copy, which):
    sig = tmp_path / "sig.lp"
    sig.write_bytes(open(SIG, "rb").read())
    (tmp_path / "sub").mkdir()
    os.symlink(sig, tmp_path / "link.lp")
    output = {"log": log_copy, "signature": sig, "log via ..": tmp_path / "sub" / ".." / "in.jsonl", "signature via a link": tmp_path / "link.lp"}[which]
    before = (log_copy.read_bytes(), sig.read_bytes())
    err = bad(cli, "induce", str(log_copy), "--signature", str(sig if which != "signature via a link" else tmp_path / "link.lp"), "-o", str(output), "--quiet")
    assert "input" in err or "symbolic link" in err
    assert (log_copy.read_bytes(), sig.read_bytes()) == before


def test_a_symlink_output_is_refused_and_left_alone(tmp_path):
    target = tmp_path / "target.lp"
    target.write_text("keep")
    os.symlink(target, tmp_path / "link.lp")
    with pytest.raises(OutputError, match="symbolic link"):
        atomic_write_text(tmp_path / "link.lp", "new")
    assert (tmp_path / "link.lp").is_symlink() and target.read_text() == "keep"


def test_a_fifo_output_is_refused_without_opening_it(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="not a regular file"):
        check_output(fifo)
    with pytest.raises(OutputError, match="not a regular file"):
        atomic_write_text(fifo, "x")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_written_files_take_their_mode_from_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        atomic_write_text(tmp_path / "a.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "a.txt").st_mode) == 0o640


@pytest.mark.parametrize("case", ["folder", "under a file", "read-only", "long name"])
def test_output_problems_are_found_before_learning(cli, tmp_path, monkeypatch, case):
    import importlib

    learner = importlib.import_module("hilp.learner.induce")
    monkeypatch.setattr(learner, "induce", lambda *a, **k: pytest.fail("learning started"))
    (tmp_path / "afile").write_text("x")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    output = {"folder": tmp_path, "under a file": tmp_path / "afile" / "r.lp", "read-only": ro / "r.lp", "long name": tmp_path / ("r" * 256 + ".lp")}[case]
    if case == "read-only" and os.access(ro, os.W_OK):
        pytest.skip("running as a user who may write anywhere")
    err = bad(cli, "induce", LOG, "--signature", SIG, "-o", str(output), "--quiet")
    assert {"folder": "a folder", "under a file": "which is a file", "read-only": "may not write", "long name": "bytes long"}[case] in err


def test_record_refuses_its_own_map_as_output(cli, tmp_path):
    world = tmp_path / "mine.txt"
    world.write_text(shipped("room", "maps", "train.txt").read_text())
    before = world.read_text()
    assert "input" in bad(cli, "record", "--env", "room", "--world", str(world), "-o", str(world))
    assert world.read_text() == before


@pytest.mark.parametrize("command", ["induce", "record", "render"])
@pytest.mark.parametrize("value", ["-1", "1" * 30])
def test_seeds_outside_the_range_are_refused(cli, tmp_path, command, value):
    argv = {"induce": ["induce", LOG, "--signature", SIG], "record": ["record", "--env", "room"], "render": ["render", "--env", "room"]}[command]
    with pytest.raises(SystemExit) as e:
        cli(*argv, "-o", str(tmp_path / "o"), "--seed", value)
    assert e.value.code == 2


def test_rounds_and_show_must_be_sensible(cli, tmp_path):
    for argv in (["induce", LOG, "--signature", SIG, "-o", str(tmp_path / "o.lp"), "--rounds", "-1"], ["check", str(shipped("room", "reference.lp")), LOG, "--show", "-1"]):
        with pytest.raises(SystemExit) as e:
            cli(*argv)
        assert e.value.code == 2


def test_observed_takes_properties_only(cli):
    err = bad(cli, "simulate", str(shipped("room", "reference.lp")), "--state", "reach_room(1). connect(1,2).", "--subgoal", "reach_room(2)", "--observed", "reach_room(3).")
    assert "expected a property atom" in err


def test_plan_horizon_is_bounded(cli):
    err = bad(cli, "plan", str(shipped("room", "reference.lp")), "--state", "reach_room(1).", "--goal", "reach_room(2)", "--horizon", "100000")
    assert "over the limit horizon=100 (raise it with --limit horizon=100000)" in err

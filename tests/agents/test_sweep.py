"""hilp sweep: configurations read into cells, errors naming file and line, and the runs themselves —
the same files with --jobs 1, --jobs 2, on Ray, and after a SIGKILL of the sweep and a restart."""

import csv
import fcntl
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hilp.agents import sweep_config
from hilp.cli import main

OPEN = """\
; two rooms joined by an open corridor
#########
#S..#...#
#.......#
#...#..T#
#########
"""

TINY = """\
description = "three agents, one seed, four episodes on a two-room map"

[train]
world = "open.txt"
episodes = 4
trials = 2
room-budget = 8
t-max = 6
option-learning-starts = 16

[grid]
agent = ["ilp", "hdqn", "sdrl"]
seed = [3]
"""

SKIP = {"train.log", ".lock", "curve.png"}  # the log's timings, the lock, the plot's pixels
CLOCK = {"seconds", "time/seconds", "charts/SPS"}  # wall-clock columns


def write_config(folder: Path, text: str = TINY) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "open.txt").write_text(OPEN)
    path = folder / "tiny.toml"
    path.write_text(text)
    return path


def cell_files(out: Path) -> dict:
    """{cell/file: content} of every cell, wall-clock seconds left out."""
    files = {}
    for cell in json.loads((out / "sweep.json").read_text())["cells"]:
        folder = out / cell["dir"]
        for f in sorted(folder.iterdir()):
            if f.name in SKIP:
                continue
            key = f"{cell['dir']}/{f.name}"
            if f.suffix == ".csv":
                with f.open(newline="") as h:
                    files[key] = [{k: v for k, v in r.items() if k not in CLOCK} for r in csv.DictReader(h)]
            elif f.name == "checkpoint.json":
                files[key] = {k: v for k, v in json.loads(f.read_text()).items() if k != "seconds"}
            elif f.suffix == ".pt":
                import torch

                files[key] = _plain(torch.load(f, weights_only=True))
            else:
                files[key] = f.read_bytes()
    return files


def _plain(value):
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def sweep(config: Path, out: Path, *more) -> int:
    return main(["sweep", str(config), "--out", str(out), *more])


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The tiny sweep run once with --jobs 1: the files every other way of running it must give."""
    root = tmp_path_factory.mktemp("reference")
    config = write_config(root)
    assert sweep(config, root / "out", "--jobs", "1") == 0
    return config, cell_files(root / "out"), root / "out"


def test_every_cell_is_a_train_run_in_its_own_folder(reference):
    _, files, _ = reference
    for agent in ("ilp", "hdqn", "sdrl"):
        rows = files[f"room-open/{agent}/seed-3/metrics.csv"]
        assert [r["real_episode"] for r in rows if r["model_episode"] == "0"] == ["1", "2", "3", "4"]
        spec = json.loads(files[f"room-open/{agent}/seed-3/cell.json"])
        assert spec["argv"][:8] == ["--env", "room", "--world", spec["settings"]["world"], "--agent", agent, "--seed", "3"]
    assert ("room-open/ilp/seed-3/rules.lp" in files) and ("room-open/hdqn/seed-3/rules.lp" not in files)


def test_two_jobs_write_the_same_files_as_one_and_a_rerun_runs_nothing(reference, tmp_path, capsys):
    config, files, _ = reference
    out = tmp_path / "out"
    assert sweep(config, out, "--jobs", "2") == 0
    assert cell_files(out) == files
    before = {p: p.stat().st_mtime_ns for p in out.rglob("metrics.csv")}
    capsys.readouterr()
    assert sweep(config, out) == 0
    assert "3 finished already, 0 to run" in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in out.rglob("metrics.csv")} == before


def test_sigkill_of_the_sweep_then_restart_gives_the_same_files(reference, tmp_path):
    config, files, _ = reference
    # two of the three cells (the same folders and settings: the same world file), to keep it short
    two = config.with_name("two.toml")
    two.write_text(TINY.replace('agent = ["ilp", "hdqn", "sdrl"]', 'agent = ["ilp", "hdqn"]'))
    files = {k: v for k, v in files.items() if "/sdrl/" not in k}
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hilp", "sweep", str(two), "--out", str(out), "--jobs", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = out / "room-open" / "ilp" / "seed-3"
    deadline = time.time() + 120
    while time.time() < deadline and sweep_config.progress_of(first) < 2:
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = sweep_config.progress_of(first)
    with open(first / ".lock", "a") as lock:  # the cell's process died with the sweep: its lock is free
        deadline = time.time() + 10
        while True:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError:
                assert time.time() < deadline, "the cell's process outlived the killed sweep"
                time.sleep(0.05)
    if killed_at >= 4:
        pytest.skip("the first cell finished before the sweep could be killed")
    subprocess.run(cmd, check=True, capture_output=True)
    assert cell_files(out) == files


def test_ray_tasks_write_the_same_files_as_the_local_pool(reference, tmp_path):
    ray = pytest.importorskip("ray")
    config, files, _ = reference
    ray.init(num_cpus=2, include_dashboard=False, object_store_memory=80 * 2**20, log_to_driver=False)
    try:
        assert sweep(config, tmp_path / "out", "--ray") == 0
    finally:
        ray.shutdown()
    assert cell_files(tmp_path / "out") == files


def test_grid_and_variants_make_one_cell_each_with_their_folders(tmp_path):
    config = write_config(tmp_path, """\
[train]
episodes = 5
[grid]
world = ["train", "test1"]
seed = [0, 1]
trials = [5, 10]
[[variant]]
name = "plain"
agent = "hdqn"
[[variant]]
agent = "ilp"
ilp-model-episodes = 2
""")
    cells = sweep_config.load(config).cells
    assert len(cells) == 2 * 2 * 2 * 2
    dirs = {c.dir for c in cells}
    assert "room-train/plain/trials=5/seed-0" in dirs and "room-test1/ilp/trials=10/seed-1" in dirs
    ilp = next(c for c in cells if c.dir == "room-test1/ilp/trials=10/seed-1")
    assert ilp.group == "ilp trials=10"
    assert ilp.argv() == ["--env", "room", "--world", "test1", "--agent", "ilp", "--seed", "1", "--episodes", "5",
                          "--ilp-model-episodes", "2", "--trials", "10"]


def test_a_reference_picks_the_finished_cell_of_another_sweep_with_the_same_seed(reference, tmp_path):
    import shutil

    _, _, done = reference
    shutil.copytree(done, tmp_path / "base")
    transfer = write_config(tmp_path / "t", """\
[train]
world = "open.txt"
episodes = 2
[grid]
seed = [3]
[[variant]]
name = "ilp+rules"
agent = "ilp"
rules = { sweep = "base", agent = "ilp" }
[[variant]]
name = "ilp+from"
agent = "ilp"
from = { sweep = "base", name = "ilp" }
""")
    cells = sweep_config.load(transfer, str(tmp_path / "transfer")).cells
    by = {c.name: c.settings for c in cells}
    assert by["ilp+rules"]["rules"] == str(tmp_path / "base" / "room-open" / "ilp" / "seed-3" / "rules.lp")
    assert by["ilp+from"]["from"] == str(tmp_path / "base" / "room-open" / "ilp" / "seed-3")


@pytest.mark.parametrize("text, where, says", [
    ("[train]\nepisodes = 3\nbogus-flag = 1\n", ":3", "not a hilp train setting"),
    ("[train]\nepisodes = = 3\n", ":2:", "not a TOML file"),
    ("[train]\nepisodes = [3\n", ":2", "not a TOML file"),
    ("[grid]\nseed = 3\n", ":2", "non-empty list"),
    ("[train]\nout = \"x\"\n", ":2", "the sweep sets it"),
    ("[grid]\nagent = [\"ilp\", \"dqn\"]\n", ":", "hilp train refuses"),
    ("[train]\nrules = { sweep = \"nowhere\", agent = \"ilp\" }\n", ":2", "run that sweep first"),
    ("[grid]\nseed = [1, 1]\n", ":2", "listed twice"),
    ("seeds = [1]\n", ":1", "unknown key"),
])
def test_bad_configuration_is_one_line_naming_file_and_line_and_writes_nothing(text, where, says, tmp_path, capsys):
    config = write_config(tmp_path, text)
    out = tmp_path / "out"
    assert sweep(config, out) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"{config}{where}" in err and says in err, err
    assert not out.exists()


def test_cells_run_with_other_settings_are_refused(reference, tmp_path, capsys):
    import shutil

    config, _, done = reference
    out = tmp_path / "out"
    shutil.copytree(done, out)
    before = {p: p.read_bytes() for p in out.rglob("*.json")}
    assert sweep(config, out, "--set", "episodes=5") == 2
    assert "was run with other settings (episodes: 4 then, 5 now)" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in out.rglob("*.json")} == before


def test_shipped_configurations_load_and_list(capsys):
    assert main(["sweep", "--list"]) == 0
    listed = capsys.readouterr().out
    for name in ("room", "room-transfer", "room-subtasks", "nav", "nav-transfer", "minigrid", "minigrid-doorkey", "minigrid-transfer"):
        assert name in listed
    from hilp.commands.sweep import shipped

    room = sweep_config.load(shipped()["room"])
    assert len(room.cells) == 45 and {c.episodes for c in room.cells} == {150}
    minigrid = sweep_config.load(shipped()["minigrid"])  # 4 tasks x 2 agents x 3 seeds
    assert len(minigrid.cells) == 24 and {c.episodes for c in minigrid.cells} == {60}
    transfer = sweep_config.load(shipped()["minigrid-transfer"], strict=False)  # 2 targets x 2 variants x 3 seeds; refs unresolved
    assert len(transfer.cells) == 12
    assert {c.world for c in transfer.cells} == {"MiniGrid-KeyCorridorS3R3-v0", "MiniGrid-UnlockPickup-v0"}


def test_ray_missing_says_how_to_install(reference, tmp_path, capsys, monkeypatch):
    config, _, _ = reference
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    assert sweep(config, tmp_path / "out", "--ray") == 2
    assert "pip install 'hilp[ray]'" in capsys.readouterr().err


def test_a_failing_cell_is_reported_with_its_log_and_the_others_go_on(tmp_path, capsys):
    config = write_config(tmp_path, TINY.replace("episodes = 4", "episodes = 1\nagent = \"hdqn\"").replace('agent = ["ilp", "hdqn", "sdrl"]\n', "")
                          + '\n[[variant]]\nname = "broken"\nfrom = "no-such-run-{seed}"\n\n[[variant]]\nname = "fine"\n')
    out = tmp_path / "out"
    assert sweep(config, out, "--jobs", "2") == 1
    captured = capsys.readouterr()
    assert "1 of 2 cells failed" in captured.out and "room-open/broken/seed-3" in captured.out
    assert "room-open/broken/seed-3: FAILED (exit 2)" in captured.err and "no-such-run-3" in captured.err
    assert "no checkpoint here" in (out / "room-open" / "broken" / "seed-3" / "train.log").read_text()
    assert sweep_config.finished(out / "room-open" / "fine" / "seed-3", 1)

"""The MiniGrid benchmark scripts: minigrid_ppo.py (the flat PPO baseline's criterion, its resumable cells,
its message without SB3), minigrid_frames.py (its sweep configurations are hilp sweep's, with the
cells the issue asks for) and minigrid_rules.py (recorded logs scored by the reference and by what
hilp induce learns from them)."""

import csv
import importlib.util
import json
import random
import subprocess
import sys
from pathlib import Path

import pytest

from hilp.agents.sweep_config import load as load_sweep

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"
SCRIPT = BENCHMARKS / "minigrid_ppo.py"


def load(name: str = "minigrid_ppo"):
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_criterion_is_the_first_episode_ending_a_window_of_90_percent():
    ppo = load()
    assert ppo.criterion([1] * 19) is None  # never fewer than 20 episodes
    assert ppo.criterion([0, 0] + [1] * 18) == 19  # 18 of the last 20
    assert ppo.criterion([0] * 3 + [1] * 17 + [1]) == 20
    assert ppo.budget("MiniGrid-DoorKey-8x8-v0") == 1_000_000 and ppo.budget("MiniGrid-UnlockPickup-v0") == 500_000


def test_a_cell_reaches_the_criterion_at_the_episode_the_whole_list_says(tmp_path):
    ppo = load()
    rng = random.Random(0)
    for trial in range(200):
        p = rng.random()
        success = [int(rng.random() < p) for _ in range(rng.randrange(0, 80))]
        cell = ppo.Cell(tmp_path, "MiniGrid-Empty-5x5-v0", 0, 10**6, 1000)
        for k, s in enumerate(success):
            cell.episode(10 * (k + 1), float(s), 10)
        i = ppo.criterion(success)
        assert cell.reached == (None if i is None else (10 * (i + 1), i + 1)), (trial, success)


def test_without_stable_baselines3_it_says_how_to_install_the_extra(tmp_path):
    code = (f"import sys, runpy; sys.modules['stable_baselines3'] = None; sys.argv = ['minigrid_ppo.py', '--out', {str(tmp_path)!r}]; "
            f"runpy.run_path({str(SCRIPT)!r}, run_name='__main__')")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 2 and "pip install -e '.[bench]'" in done.stderr
    assert not any(tmp_path.iterdir())


def test_a_cell_checkpoints_resumes_and_is_skipped_once_done(tmp_path, monkeypatch):
    pytest.importorskip("stable_baselines3")
    pytest.importorskip("minigrid")
    ppo = load()
    monkeypatch.setattr(ppo, "PPO_SETTINGS", dict(ppo.PPO_SETTINGS, n_steps=16, n_epochs=1))  # 128 frames a rollout
    cell = tmp_path / "cell"
    first = ppo.run_cell(cell, "MiniGrid-Empty-5x5-v0", 0, 512, 256)
    assert first["frames"] == 512 and first["torch_threads"] == 1 and (cell / "result.json").is_file()
    state = json.loads((cell / "state.json").read_text())
    assert state["frames"] == 512 and (cell / state["checkpoint"]).is_file()
    with open(cell / "episodes.csv", newline="") as h:
        before = list(csv.reader(h))
    assert len(before) - 1 == first["episodes"] == state["episodes"]
    assert ppo.run_cell(cell, "MiniGrid-Empty-5x5-v0", 0, 512, 256)["skipped"]
    # a larger budget than the censored cell had: it goes on from its last checkpoint, as a killed cell does
    again = ppo.run_cell(cell, "MiniGrid-Empty-5x5-v0", 0, 1024, 256)
    assert again["resumes"] == 1 and again["frames"] == 1024
    with open(cell / "episodes.csv", newline="") as h:
        after = list(csv.reader(h))
    assert after[:len(before)] == before and len(after) > len(before)  # the logged episodes kept, new ones after
    frames = [int(r[0]) for r in after[1:]]
    assert frames == sorted(frames) and frames[-1] <= 1024


def test_the_frames_sweep_has_every_task_agent_seed_and_the_oracle_ablation(tmp_path):
    m = load("minigrid_frames")
    path = tmp_path / "mg.toml"
    path.write_text(m.main_config(list(m.TASKS), ["ilp", "hdqn"], [0, 1, 2], 300, True, pretrain=75000, stop_at=0.9))
    cells = load_sweep(path, str(tmp_path / "mg")).cells
    assert len(cells) == 5 * 4 * 3 and {c.episodes for c in cells} == {300}
    assert {(c.world, c.name, c.seed) for c in cells} == {(w, n, s) for w in m.TASKS for n in ("ilp", "hdqn", "ilp-oracle", "hdqn-oracle") for s in (0, 1, 2)}
    assert all(("--option" in c.argv()) == c.name.endswith("-oracle") for c in cells)
    # the learned options pre-train (the oracle has nothing to learn); every run ends at the criterion
    assert all(("--pretrain" in c.argv()) != c.name.endswith("-oracle") for c in cells)
    assert all(c.argv()[c.argv().index("--stop-at") + 1] == "0.9" for c in cells)


def test_the_transfer_sweep_starts_from_the_doorkey_ilp_cell_of_the_same_seed(tmp_path):
    m = load("minigrid_frames")
    path = tmp_path / "mg-transfer.toml"
    path.write_text(m.transfer_config("mg", [0, 1], 300, pretrain=75000))
    cells = load_sweep(path, str(tmp_path / "mg-transfer"), strict=False).cells
    assert {(c.world, c.name) for c in cells} == {(w, n) for w in m.TRANSFER for n in ("ilp+rules", "ilp+from")}
    for c in cells:
        assert ("--pretrain" in c.argv()) == (c.name == "ilp+rules")  # --from carries the option
        flag = "--from" if c.name == "ilp+from" else "--rules"
        ref = c.argv()[c.argv().index(flag) + 1]
        assert "MiniGrid-DoorKey-8x8-v0" in ref and f"seed={c.seed}" in ref


def test_the_rules_benchmark_scores_the_reference_and_the_learned_rules_on_other_seeds(tmp_path):
    pytest.importorskip("minigrid")
    out, figures = tmp_path / "rules", tmp_path / "rules.json"
    argv = [sys.executable, str(BENCHMARKS / "minigrid_rules.py"), "--worlds", "MiniGrid-DoorKey-5x5-v0",
            "--seeds", "0", "1", "--episodes", "2", "--out", str(out), "--json", str(figures)]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = json.loads(figures.read_text())["rows"]
    assert [(r["seed"], "learned" in r) for r in rows] == [(0, False), (1, True)]  # learned from seed 0, scored on seed 1
    assert all(r["reference"]["precondition"] == r["reference"]["next_state"] == 1.0 for r in rows)
    assert rows[0]["reference"]["transitions"] > 0 and "#program precondition." in (out / "learned.lp").read_text()
    assert "reference 1.000 / 1.000 on every log: yes" in done.stdout
    logs = {p: p.stat().st_mtime_ns for p in out.glob("*-[01].jsonl")}
    assert len(logs) == 2
    again = subprocess.run(argv, capture_output=True, text=True, timeout=300)  # the logs are kept: a rerun only scores
    assert again.returncode == 0 and {p: p.stat().st_mtime_ns for p in out.glob("*-[01].jsonl")} == logs
    assert json.loads(figures.read_text())["rows"][1]["reference"] == rows[1]["reference"]

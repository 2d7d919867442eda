"""hilp report: steps to the criterion from a sweep's metrics, censored runs as bounds, ratios,
Markdown, CSV and plots — on hand-written sweep folders whose figures are known."""

import csv
import json

import pytest

from hilp.agents.report import Criterion
from hilp.agents.train import COLUMNS
from hilp.cli import main


def write_run(folder, successes, steps_per_episode=100):
    """A run folder whose metrics.csv has one real and one model row per episode."""
    folder.mkdir(parents=True)
    rows, steps, recent = [], 0, []
    for i, s in enumerate(successes, 1):
        steps += steps_per_episode
        recent = (recent + [s])[-20:]
        rate = round(sum(recent) / len(recent), 4)
        rows.append([len(rows), i, 0, steps, s, 0.0, 3, 0.5, 0.1, 2, rate, 1.0])
        rows.append([len(rows), i, 1, steps, 1, 0.0, 3, 0.5, 0.1, 2, rate, 1.0])
    with open(folder / "metrics.csv", "w", newline="") as h:
        w = csv.writer(h)
        w.writerow(COLUMNS)
        w.writerows(rows)


def make_sweep(root, runs):
    """runs: {(world, name, seed): (successes, steps per episode)}."""
    cells = []
    for (world, name, seed), (succ, per) in runs.items():
        d = f"room-{world}/{name}/seed-{seed}"
        write_run(root / d, succ, per)
        cells.append({"dir": d, "name": name, "group": name, "env": "room", "world": world, "seed": seed, "episodes": len(succ)})
    (root / "sweep.json").write_text(json.dumps({"cells": cells}))
    return root


# ilp on train: seed 0 meets 90 % of 20 at episode 25 (20 successes from episode 6 on), seed 1 at episode 20.
ILP0 = [0] * 5 + [1] * 25
ILP1 = [1] * 30
NEVER = [0, 1] * 15


@pytest.fixture
def sweep(tmp_path):
    return make_sweep(tmp_path / "s", {
        ("train", "ilp", 0): (ILP0, 100), ("train", "ilp", 1): (ILP1, 100),
        ("train", "hdqn", 0): (NEVER, 200), ("train", "hdqn", 1): (ILP1, 300),
    })


def test_steps_to_criterion_first_full_window_at_the_rate():
    from hilp.agents.report import RunResult

    r = RunResult("s", "d", "room:train", "ilp", 0, [100 * (i + 1) for i in range(30)], ILP0, [0.0] * 30, 30)
    assert r.reached(Criterion()) == (2300, 23)  # episodes 4..23 hold 18 successes of 20: the first 90 %
    assert r.reached(Criterion(1.0, 20)) == (2500, 25)
    assert r.reached(Criterion(0.9, 40)) is None  # never a full window of 40


def test_table_has_means_bounds_and_ratios_to_the_baseline(sweep, capsys):
    assert main(["report", str(sweep), "--baseline", "hdqn"]) == 0
    md = (sweep / "report.md").read_text()
    assert capsys.readouterr().out.startswith(md)
    ilp = next(line for line in md.splitlines() if line.startswith("| room:train | ilp |"))
    hdqn = next(line for line in md.splitlines() if line.startswith("| room:train | hdqn |"))
    assert "| 2/2 |" in ilp and "2,300 · 2,000" in ilp and "2,150 ± 212" in ilp and "23 · 20" in ilp
    assert ilp.endswith("| 6 · 1 | ≤ 0.36 |")  # first successes: episode 6 and episode 1
    # hdqn seed 0 never gets there: its 6,000 steps are a bound; seed 1 at episode 20, 6,000 steps
    assert "| 1/2 |" in hdqn and "> 6,000 · 6,000" in hdqn and "≥ 6,000" in hdqn
    # ratio 2,150 / 6,000, and hdqn's true mean is larger
    rows = list(csv.DictReader(open(sweep / "report.csv")))
    assert {(r["agent"], r["seed"], r["reached"], r["env_steps_to_criterion"]) for r in rows} == {
        ("ilp", "0", "1", "2300"), ("ilp", "1", "1", "2000"), ("hdqn", "0", "0", ""), ("hdqn", "1", "1", "6000")}
    for ext in ("png", "svg"):
        assert (sweep / f"curves.{ext}").stat().st_size > 1000
    assert "environment steps" in (sweep / "curves.svg").read_text()


def test_ratio_the_other_way_and_none_when_both_are_censored(tmp_path):
    from hilp.agents.report import load_runs, summarise

    s = make_sweep(tmp_path / "s", {("train", "a", 0): (NEVER, 100), ("train", "b", 0): (ILP1, 100), ("train", "c", 0): (NEVER, 50)})
    rows = {r.group: r for r in summarise(load_runs([s])[0], Criterion(), ("b", "c"))}
    assert rows["a"].ratio == {"b": ("≥", 3000 / 2000), "c": ("", None)}
    assert rows["b"].ratio["c"] == ("≤", 2000 / 1500)


def test_several_sweeps_worlds_and_agents_can_be_picked(sweep, tmp_path, capsys):
    other = make_sweep(tmp_path / "t", {("test1", "ilp+rules", 0): (ILP1, 50)})
    out = tmp_path / "rep"
    assert main(["report", str(sweep), str(other), "--world", "test1", "--out", str(out)]) == 0
    md = (out / "report.md").read_text()
    assert "| room:test1 | ilp+rules | 1/1 |" in md and "room:train" not in md
    assert main(["report", str(sweep), "--agent", "ilp", "--out", str(out)]) == 0
    assert "hdqn" not in (out / "report.md").read_text()


def test_subtask_metric_plots(sweep):
    assert main(["report", str(sweep), "--metric", "subtask_success_rate"]) == 0
    assert (sweep / "curves.png").exists()


@pytest.mark.parametrize("argv, says", [
    (["--criterion", "ninety"], "--criterion: expected RATE@WINDOW"),
    (["--criterion", "1.5@20"], "the rate lies in (0, 1]"),
    (["--baseline", "dqn"], "--baseline: no runs of 'dqn'"),
    (["--world", "test9"], "--world: no runs on 'test9'"),
])
def test_bad_arguments_are_one_line_and_exit_2(sweep, argv, says, capsys):
    assert main(["report", str(sweep), *argv]) == 2
    assert says in capsys.readouterr().err
    assert not (sweep / "report.md").exists()


def test_a_folder_that_is_no_sweep_is_refused(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert f"{tmp_path}: not a sweep folder" in capsys.readouterr().err


def test_a_run_stopped_at_the_criterion_is_not_unfinished(tmp_path, capsys):
    root = make_sweep(tmp_path / "s", {("train", "ilp", 0): (ILP1, 100), ("train", "ilp", 1): (ILP1, 100)})
    index = json.loads((root / "sweep.json").read_text())
    for c in index["cells"]:
        c["episodes"] = 150  # they played 30: one stopped there (--stop-at), the other was killed
    (root / "sweep.json").write_text(json.dumps(index))
    (root / "room-train/ilp/seed-0/checkpoint.json").write_text(json.dumps({"stopped": True, "agent": {"real_episodes": 30}}))
    assert main(["report", str(root)]) == 0
    out = capsys.readouterr().out
    assert "2/2 (1 unfinished)" in out

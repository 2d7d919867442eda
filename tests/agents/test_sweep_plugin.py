"""hilp sweep, report and eval on a world from outside hilp: the tiny_line plug-in of tests/plugin,
pip-installed for real (as tests/test_plugin_domain.py does); the sweep's cells are processes of
their own, report and eval run in this one, which finds the plug-in by its entry point."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
PLUGIN = ROOT / "tests" / "plugin"

# Both plug-in modules pip-install and uninstall the same distribution in this environment: under
# pytest-xdist (make test: --dist loadgroup) they run on one worker, one after the other, so that
# no worker uninstalls it while another is using it.
pytestmark = pytest.mark.xdist_group("tiny_line_plugin")

CONFIG = """\
[train]
env = "tiny_line"
episodes = 3
trials = 2
t-max = 6
option-learning-starts = 16
tiny-line-budget = 6

[grid]
world = ["short", "long"]
agent = ["hdqn"]
seed = [0]
"""


@pytest.fixture(scope="module")
def installed():
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--quiet"]
    done = subprocess.run([*pip, "install", "--no-deps", str(PLUGIN)], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.fail(f"installing the plug-in failed:\n{done.stderr[-2000:]}")
    import importlib

    importlib.invalidate_caches()  # this process sees the newly installed distribution
    try:
        yield
    finally:
        subprocess.run([*pip, "uninstall", "--yes", "hilp-tiny-line"], capture_output=True)


def test_sweep_report_and_eval_on_a_plugin_domain(installed, tmp_path, capsys):
    from hilp.cli import main

    (tmp_path / "line.toml").write_text(CONFIG)
    runs = tmp_path / "runs"
    assert main(["sweep", str(tmp_path / "line.toml"), "--out", str(runs), "--jobs", "2"]) == 0, capsys.readouterr().err
    cells = [c["dir"] for c in json.loads((runs / "sweep.json").read_text())["cells"]]
    assert cells == ["tiny_line-short/hdqn/seed-0", "tiny_line-long/hdqn/seed-0"]
    capsys.readouterr()
    assert main(["report", str(runs)]) == 0
    out = capsys.readouterr().out
    assert "| tiny_line:short | hdqn | 0/1 |" in out and "| tiny_line:long | hdqn | 0/1 |" in out
    assert main(["eval", str(runs / cells[0]), "--world", "long", "--episodes", "2", "--json", str(tmp_path / "e.json"), "--no-progress"]) == 0
    assert json.loads((tmp_path / "e.json").read_text())[0]["world"] == "tiny_line:long"

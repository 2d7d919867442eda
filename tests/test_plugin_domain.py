"""A world added from outside hilp: the tiny_line distribution in tests/plugin, installed for real.

The distribution has its own pyproject.toml with a ``hilp.domains`` entry point and its rules
folder as package data. It is pip-installed into this interpreter's environment in a subprocess
(never by patching the registry), every command is run on it in subprocesses, and it is removed
again afterwards. docs/domains.md shows its code; the page and the files must agree.
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLUGIN = ROOT / "tests" / "plugin"

# Both plug-in modules pip-install and uninstall the same distribution in this environment: under
# pytest-xdist (make test: --dist loadgroup) they run on one worker, one after the other, so that
# no worker uninstalls it while another is using it.
pytestmark = pytest.mark.xdist_group("tiny_line_plugin")

FAST = ["--trials", "2", "--t-max", "6", "--option-learning-starts", "16", "--tiny-line-budget", "6", "--no-progress"]


def hilp(*argv, cwd):
    return subprocess.run([sys.executable, "-m", "hilp", *argv], capture_output=True, text=True, cwd=cwd)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--quiet"]
    done = subprocess.run([*pip, "install", "--no-deps", str(PLUGIN)], capture_output=True, text=True)
    if done.returncode != 0:
        pytest.fail(f"installing the plug-in failed:\n{done.stderr[-2000:]}")
    try:
        rules = subprocess.run([sys.executable, "-c", "import tiny_line; print(tiny_line.LineDomain.rules_dir())"],
                               capture_output=True, text=True, check=True, cwd=tmp_path_factory.mktemp("probe")).stdout.strip()
        yield Path(rules)
    finally:
        subprocess.run([*pip, "uninstall", "--yes", "hilp-tiny-line"], capture_output=True)


def test_no_file_of_hilp_names_the_plugin_domain():
    folders = ["logic", "learner", "envs", "agents", "rules", "hilp"]
    files = [p for f in folders for p in (ROOT / f).rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    files.append(ROOT / "pyproject.toml")
    assert files
    assert [str(p) for p in files if "tiny_line" in p.read_text(encoding="utf-8", errors="ignore")] == []


def test_installed_domain_is_listed_and_its_rules_ship_as_package_data(installed, tmp_path):
    assert installed.is_relative_to(Path(sys.prefix)) and (installed / "signature.lp").is_file()
    out = hilp("record", "--help", cwd=tmp_path)
    assert out.returncode == 0 and "tiny_line" in out.stdout and "N,S,G,T" in out.stdout
    code = "from hilp.agents.domain import Domain, make; d = make('tiny_line'); print(isinstance(d, Domain), d.world)"
    probe = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert probe.stdout.split() == ["True", "short"], probe.stderr


def test_record_induce_check_and_render_run_on_the_plugin_domain(installed, tmp_path):
    log, learned, png = tmp_path / "log.jsonl", tmp_path / "learned.lp", tmp_path / "line.png"
    out = hilp("record", "--env", "tiny_line", "--world", "short", "--episodes", "25", "--seed", "1", "-o", str(log), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    rows = [json.loads(line) for line in log.read_text().splitlines()]
    assert {r["env"] for r in rows} == {"tiny_line:short"}
    assert any(r["subgoal"] == "at(4)" and not r["success"] and "has_ticket" not in r["state"] for r in rows)  # the shut gate
    check = hilp("check", str(installed / "reference.lp"), str(log), cwd=tmp_path)
    assert check.returncode == 0 and "precondition accuracy: 1.0000" in check.stdout, check.stdout + check.stderr
    out = hilp("induce", str(log), "--signature", str(installed / "signature.lp"), "-o", str(learned), cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    rules = {line for line in learned.read_text().splitlines() if line and not line.startswith("%")}
    assert "at(Y) :- cur_act(X,Y), gate(X,Y), has_ticket." in rules
    assert "has_ticket :- at(X), ticket_in(X)." in rules
    out = hilp("render", "--env", "tiny_line", "--world", "7,3,5,1", "-o", str(png), cwd=tmp_path)
    assert out.returncode == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", out.stderr
    bad = hilp("record", "--env", "tiny_line", "--world", "3,3,1,1", "-o", str(tmp_path / "x.jsonl"), cwd=tmp_path)
    assert bad.returncode == 2 and "3,3,1,1" in bad.stderr and not (tmp_path / "x.jsonl").exists()


@pytest.mark.parametrize("agent", ["ilp", "hdqn", "sdrl"])
def test_every_agent_trains_on_the_plugin_domain(installed, tmp_path, agent):
    out = hilp("train", "--env", "tiny_line", "--agent", agent, "--episodes", "3", "--out", str(tmp_path / "run"), *FAST, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    lines = (tmp_path / "run" / "transitions.jsonl").read_text().splitlines()
    assert lines and all(json.loads(line)["env"] == "tiny_line:short" for line in lines)
    assert (tmp_path / "run" / "rules.lp").exists() == (agent == "ilp")


def _blocks(page: str, lang: str) -> list:
    return re.findall(rf"```{lang}\n(.*?)```", page, flags=re.S)


def test_domains_page_shows_the_plugin_files_as_they_are():
    page = (ROOT / "docs" / "domains.md").read_text(encoding="utf-8")
    python = _blocks(page, "python")
    assert (PLUGIN / "tiny_line" / "__init__.py").read_text(encoding="utf-8") in python
    assert (PLUGIN / "pyproject.toml").read_text(encoding="utf-8") in _blocks(page, "toml")
    prolog = _blocks(page, "prolog")
    for name in ("signature.lp", "reference.lp"):
        assert (PLUGIN / "tiny_line" / "rules" / name).read_text(encoding="utf-8") in prolog

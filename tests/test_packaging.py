"""The wheel ships the rule files and finds them without the source tree."""

import ast
import os
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_every_code_folder_is_a_listed_package():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {v: k for k, v in config["package-dir"].items()}
    found = set()
    for folder, name in folders.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder).parts
            found.add(".".join((name, *rel)))
    assert found == set(config["packages"])


def test_wheel_ships_rule_files(tmp_path):
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(wheels), str(ROOT)],
        capture_output=True, text=True,
    )
    if build.returncode != 0:
        pytest.fail(f"wheel build failed:\n{build.stderr[-2000:]}")
    (wheel,) = wheels.glob("hilp-*.whl")
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--quiet", "--target", str(target), str(wheel)], check=True)
    # -S: no site.py, so the editable install's path hook is not loaded; the project's installed
    # dependencies come from this interpreter's site-packages, hilp only from the wheel.
    deps = sysconfig.get_paths()["purelib"]
    code = (
        "import hilp.logic.resources as r, hilp.logic.signature as s, hilp.logic.rulefile as f;"
        "sig = s.Signature.from_file(r.shipped('room', 'signature.lp'));"
        "rules = f.load_rules(r.shipped('room', 'reference.lp'), sig);"
        "import hilp; print(hilp.__file__); print(len(rules.precondition), len(rules.effect)); print(r.domains());"
        "import hilp.cli; print(sorted(hilp.cli.command_names()))"
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(target), deps]))
    out = subprocess.run([sys.executable, "-S", "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0].startswith(str(target))
    assert lines[1] == "2 3"
    assert "room" in lines[2] and "robot_nav" in lines[2]
    assert {"check", "simulate", "plan", "explain", "record", "render", "demo"} <= set(ast.literal_eval(lines[3]))

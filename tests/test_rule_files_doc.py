"""docs/rule-files.md's worked example, run as written: each ``$ hilp`` command's output is the
doc's, and plain clingo answers the exported program as the doc shows."""

import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from hilp.cli import main
from hilp.logic.resources import shipped

DOC = Path(__file__).resolve().parents[1] / "docs" / "rule-files.md"


def section() -> tuple:
    text = DOC.read_text(encoding="utf-8").split("## Working with rule files", 1)[1]
    setup = re.search(r"```sh\n(.*?)```", text, re.S).group(1)
    console = re.search(r"```console\n(.*?)```", text, re.S).group(1)
    return setup, console


def commands(console: str) -> list:
    """(command line, expected output lines) for each ``$`` line of the console block."""
    out = []
    for line in console.splitlines():
        if line.startswith("$ "):
            out.append((line[2:], []))
        else:
            out[-1][1].append(line)
    return out


def test_the_worked_example_prints_what_the_doc_says(tmp_path, monkeypatch, capsys):
    setup, console = section()
    assert "sed -i 's/lock(X,Y,C), has_key_color(C)\\./lock(X,Y,C)./' mine.lp" in setup
    monkeypatch.chdir(tmp_path)
    shutil.copy(shipped("room", "reference.lp"), "reference.lp")
    shutil.copy(shipped("room", "example.jsonl"), "room.jsonl")
    text = Path("reference.lp").read_text()
    assert text.count("lock(X,Y,C), has_key_color(C).") == 1
    Path("mine.lp").write_text(text.replace("lock(X,Y,C), has_key_color(C).", "lock(X,Y,C)."))  # the sed line
    ran = 0
    for command, expected in commands(console):
        argv = shlex.split(command)
        if argv[0] == "hilp":
            capsys.readouterr()
            main(argv[1:])
            assert capsys.readouterr().out.splitlines() == expected, command
        else:
            assert argv == ["python", "-m", "clingo", "one.lp"]
            answer = subprocess.run([sys.executable, "-m", "clingo", "one.lp"], capture_output=True, text=True).stdout.splitlines()
            model = answer[answer.index(next(a for a in answer if a.startswith("Answer: 1"))) + 1]
            shown = [e for e in expected if e not in ("...", "Answer: 1")]
            assert len(shown) == 1 and set(model.split()) == set(shown[0].split())
        ran += 1
    assert ran == 6

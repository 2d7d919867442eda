"""Files are written whole or not at all; hilp.logic stays free of torch and gymnasium."""

import subprocess
import sys

import pytest

from hilp.logic.fileio import atomic_open, atomic_write_text
from hilp.logic.transitions import read_log, write_log


def test_failed_write_keeps_old_file_and_leaves_no_temp(tmp_path):
    target = tmp_path / "out.lp"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(target) as f:
            f.write("half")
            raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.lp"]


def test_atomic_write_replaces(tmp_path):
    target = tmp_path / "sub" / "x.txt"
    atomic_write_text(target, "new")
    assert target.read_text() == "new"


def test_log_round_trip(tmp_path, room_sig):
    from hilp.logic.resources import shipped

    log = read_log(shipped("room", "example.jsonl"), room_sig)
    n = write_log(tmp_path / "copy.jsonl", log)
    again = read_log(tmp_path / "copy.jsonl", room_sig)
    assert n == len(log) and again == log
    assert (tmp_path / "copy.jsonl").read_text() == shipped("room", "example.jsonl").read_text()


def test_logic_imports_neither_torch_nor_gymnasium():
    code = "import sys, hilp.logic.simulate, hilp.logic.grounding, hilp.logic.refinement, hilp.logic.check; print(sorted(m for m in ('torch', 'gymnasium') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"

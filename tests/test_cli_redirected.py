"""Progress bars write to a terminal only: redirected stderr of the long commands holds no
carriage-return frames (issue 14's rough edges)."""

import subprocess
import sys

import pytest

from hilp.logic.resources import shipped


@pytest.mark.parametrize("argv", [
    ["record", "--env", "room", "--world", "train", "--episodes", "3", "-o", "{tmp}/log.jsonl"],
    ["induce", str(shipped("room", "example.jsonl")), "--signature", "room", "-o", "{tmp}/learned.lp"],
    ["train", "--env", "room", "--world", "train", "--agent", "hdqn", "--episodes", "2", "--out", "{tmp}/run"],
])
def test_redirected_stderr_holds_no_progress_frames(argv, tmp_path):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    done = subprocess.run([sys.executable, "-m", "hilp", *argv], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "\r" not in done.stderr and "\r" not in done.stdout

"""`hilp induce` writes the same rule file whatever Python's hash seed (set iteration order) is."""

import os
import subprocess
import sys

from hilp.logic.resources import shipped

SIG = str(shipped("room", "signature.lp"))
LOG = str(shipped("room", "example.jsonl"))


def test_induce_writes_the_same_rule_file_under_two_hash_seeds(tmp_path):
    runs = {}
    for seed in ("1", "2"):
        out = tmp_path / f"hash{seed}.lp"
        cmd = [sys.executable, "-m", "hilp", "induce", LOG, "--signature", SIG, "-o", str(out), "--quiet"]
        env = dict(os.environ, PYTHONHASHSEED=seed)
        runs[seed] = (out, subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
    summaries = []
    for out, proc in runs.values():
        stdout, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 0, stderr
        summaries.append([line for line in stdout.splitlines() if not line.startswith("wrote ")])  # names the file, and seconds
    (one, _), (two, _) = runs.values()
    assert one.read_bytes() == two.read_bytes()
    assert summaries[0] == summaries[1]

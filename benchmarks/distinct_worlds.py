"""Benchmark of `hilp induce` on logs whose transitions are (nearly) all different worlds.

The figures of benchmarks/induce.py come from logs of one map, where most worlds repeat. Here every
episode draws a new random room map (5–9 rooms, a random spanning tree plus extra corridors, 40 % of
them locked with a random colour, keys in 40 % of the rooms), the robot sees only the rooms it has
visited and their doors (partial observation), and a share of would-be successes is logged as
failures (``--noise``, 20 % by default). The generator is tests/learner/synthetic.py's
``room_log``, which the tests hold equal to rules/room/reference.lp.

For each size: the log is written under runs/bench_distinct/, then the whole command `hilp induce`
runs in a fresh interpreter. Printed: distinct precondition worlds, the learning time `hilp induce`
reports, the whole command's wall time, its peak memory summed over its processes (sampled from
/proc every 50 ms), and whether the rules are exact (equivalent to the reference on a held-out
noise-free log of 2,000 transitions of new maps).

    .venv/bin/python benchmarks/distinct_worlds.py                      # 1k, 10k, 30k, 100k at 0 and 0.2
    .venv/bin/python benchmarks/distinct_worlds.py 100000 --noise 0.2 --workers 2

Targets (issue 13): 100k transitions at 20 % noise in ≤ 60 s whole command, ≤ 1.5 GB peak, exact.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / "runs" / "bench_distinct"  # runs/ is git-ignored
PY = sys.executable


def _synthetic():
    spec = importlib.util.spec_from_file_location("hilp_synthetic", ROOT / "tests" / "learner" / "synthetic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def log_path(n: int, noise: float, seed: int) -> Path:
    path = CACHE / f"distinct_{n}_{noise}_{seed}.jsonl"
    if not path.exists():
        from hilp.logic.transitions import write_log

        CACHE.mkdir(parents=True, exist_ok=True)
        write_log(path, _synthetic().room_log(n, seed=seed, noise=noise))
    return path


def _rss_kb(pid: int) -> int:
    """Resident memory of ``pid`` and all its descendants, in KiB (0 once gone)."""
    total, todo = 0, [pid]
    while todo:
        p = todo.pop()
        try:
            status = Path(f"/proc/{p}/status").read_text()
            total += int(re.search(r"VmRSS:\s+(\d+)", status).group(1))
            for task in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (task / "children").read_text().split()]
        except (OSError, AttributeError):
            continue
    return total


def run_induce(log: Path, out: Path, workers: int | None) -> dict:
    cmd = [PY, "-m", "hilp", "induce", str(log), "--signature", "rules/room/signature.lp", "-o", str(out), "--quiet"]
    if workers is not None:
        cmd += ["--workers", str(workers)]
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    peak = 0
    while proc.poll() is None:
        peak = max(peak, _rss_kb(proc.pid))
        time.sleep(0.05)
    wall = time.perf_counter() - start
    stdout, stderr = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit(f"hilp induce failed on {log}: {stderr.strip()}")
    learning = float(re.search(r"learning ([0-9.]+) s", stdout).group(1))
    worlds = int(re.search(r"reach_room/1: .*? in (\d+) distinct worlds", stdout).group(1))
    return {"wall": wall, "learning": learning, "peak_mb": peak / 1024, "worlds": worlds, "stdout": stdout}


def exact(rules: Path, held_out) -> bool:
    from hilp.logic.check import score
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature
    from hilp.logic.simulate import Simulator

    sig = Signature.from_file(shipped("room", "signature.lp"))
    report = score(Simulator(load_rules(rules, sig), sig), held_out)
    return report.precondition_accuracy == 1.0 and report.next_state_accuracy == 1.0


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sizes", nargs="*", type=int, default=[1000, 10000, 30000, 100000])
    p.add_argument("--noise", nargs="+", type=float, default=[0.0, 0.2])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=None, help="passed to hilp induce (default: its own)")
    args = p.parse_args(argv)
    held_out = _synthetic().room_log(2000, seed=99_999)
    rows = []
    print(f"{'transitions':>11} {'noise':>5} {'worlds':>7} {'learning s':>10} {'command s':>9} {'peak MB':>8}  exact")
    for n in args.sizes:
        for noise in args.noise:
            log = log_path(n, noise, args.seed)
            out = CACHE / f"learned_{n}_{noise}.lp"
            r = run_induce(log, out, args.workers)
            ok = exact(out, held_out)
            rows.append({"transitions": n, "noise": noise, "worlds": r["worlds"], "learning_s": r["learning"], "command_s": round(r["wall"], 1), "peak_mb": round(r["peak_mb"]), "exact": ok})
            print(f"{n:>11} {noise:>5} {r['worlds']:>7} {r['learning']:>10.1f} {r['wall']:>9.1f} {r['peak_mb']:>8.0f}  {'yes' if ok else 'NO'}", flush=True)
    (CACHE / "results.json").write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

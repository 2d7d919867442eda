"""Benchmark of `hilp induce` on room logs: 1k, 10k and 100k transitions, noise 0 and 0.2.

For each size and noise level: a log recorded with `hilp record --env room --map train` (cached
under runs/bench_induce/), then the whole command `hilp induce` run in a fresh interpreter. Printed
per run: the learning time inside the process (as `hilp induce` reports it), the whole command's
wall time (interpreter and imports included), its peak resident memory, and whether the learned
rules are exactly the reference rules (same clauses up to variable names, `hilp check` = 1.0 on a
held-out noise-free log).

    .venv/bin/python benchmarks/induce.py             # all sizes
    .venv/bin/python benchmarks/induce.py 1000 10000  # some sizes

Targets (issue 4): 1k in ≤ 2 s of learning noise-free and ≤ 5 s at 20% noise; 100k at 20% noise in
≤ 120 s of whole-command wall time and ≤ 2 GB peak memory; cost no worse than linear in transitions.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / "runs" / "bench_induce"  # runs/ is git-ignored
PY = sys.executable
EPISODE_GUESS = 100  # transitions per room episode, roughly; the log is cut to the size asked


def record(n: int, noise: float, seed: int) -> Path:
    path = CACHE / f"room_{n}_{noise}_{seed}.jsonl"
    if path.exists():
        return path
    CACHE.mkdir(parents=True, exist_ok=True)
    raw = CACHE / f"raw_{n}_{noise}_{seed}.jsonl"
    episodes = max(2, (n * 12) // (10 * EPISODE_GUESS))
    while True:
        subprocess.run(
            [PY, "-m", "hilp", "record", "--env", "room", "--map", "train", "--episodes", str(episodes),
             "--seed", str(seed), "--noise", str(noise), "-o", str(raw)],
            check=True, capture_output=True, cwd=ROOT,
        )
        lines = raw.read_text().splitlines()
        if len(lines) >= n:
            break
        episodes = episodes * 2
    path.write_text("\n".join(lines[:n]) + "\n")
    raw.unlink()
    return path


_WRAPPER = (
    "import resource, sys\n"
    "from hilp.cli import main\n"
    "rc = main(sys.argv[1:])\n"
    "print(f'peak_kb {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}', file=sys.stderr)\n"
    "raise SystemExit(rc)\n"
)


def run_induce(log: Path, out: Path) -> dict:
    """The whole command in a fresh interpreter: its wall time, learning time and peak memory."""
    start = time.perf_counter()
    proc = subprocess.run(
        [PY, "-c", _WRAPPER, "induce", str(log), "--signature", "rules/room/signature.lp", "-o", str(out), "--quiet"],
        capture_output=True, text=True, cwd=ROOT,
    )
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise SystemExit(f"hilp induce failed on {log}: {proc.stderr.strip()}")
    learning = float(re.search(r"learning ([0-9.]+) s", proc.stdout).group(1))
    peak_kb = int(re.search(r"peak_kb (\d+)", proc.stderr).group(1))
    return {"wall": wall, "learning": learning, "peak_mb": peak_kb / 1024, "stdout": proc.stdout}


def exact(rules: Path, held_out: Path) -> bool:
    from hilp.logic.check import score
    from hilp.logic.refinement import Refiner
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature
    from hilp.logic.simulate import Simulator
    from hilp.logic.transitions import read_log

    sig = Signature.from_file(shipped("room", "signature.lp"))
    learned, ref = load_rules(rules, sig), load_rules(shipped("room", "reference.lp"), sig)

    def canon(r):
        return {f"{p}:{Refiner(sig, p).canonical(c)}" for p in ("precondition", "effect") for c in r.part(p)}

    report = score(Simulator(learned, sig), read_log(held_out, sig))
    return canon(learned) == canon(ref) and report.precondition_accuracy == 1.0 and report.next_state_accuracy == 1.0


def main(argv: list[str]) -> int:
    sizes = [int(a) for a in argv] or [1000, 10000, 100000]
    held_out = record(2000, 0.0, 999)
    rows = []
    print(f"{'transitions':>11} {'noise':>5} {'learning s':>10} {'command s':>9} {'peak MB':>8}  exact")
    for n in sizes:
        for noise in (0.0, 0.2):
            log = record(n, noise, seed=n % 97)
            out = CACHE / f"learned_{n}_{noise}.lp"
            r = run_induce(log, out)
            ok = exact(out, held_out)
            rows.append({"transitions": n, "noise": noise, "learning_s": r["learning"], "command_s": round(r["wall"], 2), "peak_mb": round(r["peak_mb"]), "exact": ok})
            print(f"{n:>11} {noise:>5} {r['learning']:>10.1f} {r['wall']:>9.1f} {r['peak_mb']:>8.0f}  {'yes' if ok else 'NO'}", flush=True)
    (CACHE / "induce_results.json").write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

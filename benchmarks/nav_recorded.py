"""`hilp induce` on recorded robot-navigation logs with noise: exact on every seed?

For each seed S: `hilp record --env robot_nav --world train --episodes 100 --noise 0.2 --seed S`
(cached under runs/bench_nav_recorded/), then `hilp induce` with its defaults (a fresh
interpreter, as a user runs it), then the learned rules scored with `hilp.logic.check` on a
noise-free recorded log of another seed (999). Printed per seed: transitions, the learning time
`hilp induce` reports, precondition and next-state accuracy on the noise-free log, and the learned
precondition clauses.

    .venv/bin/python benchmarks/nav_recorded.py                 # seeds 0-4, noise 0.2
    .venv/bin/python benchmarks/nav_recorded.py --seeds 0 --noise 0.3

Target (issue 13): 1.0 / 1.0 on every seed 0-4 at noise 0.2.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / "runs" / "bench_nav_recorded"  # runs/ is git-ignored
PY = sys.executable


def record(seed: int, noise: float, episodes: int, world: str) -> Path:
    path = CACHE / f"{world}_{episodes}_{noise}_{seed}.jsonl"
    if not path.exists():
        CACHE.mkdir(parents=True, exist_ok=True)
        subprocess.run(
            [PY, "-m", "hilp", "record", "--env", "robot_nav", "--world", world, "--episodes", str(episodes), "--noise", str(noise),
             "--seed", str(seed), "-o", str(path)],
            check=True, cwd=ROOT, capture_output=True,
        )
    return path


def main(argv: list[str]) -> int:
    from hilp.logic.check import score
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature
    from hilp.logic.simulate import Simulator
    from hilp.logic.transitions import read_log

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    p.add_argument("--noise", type=float, default=0.2)
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--world", default="train")
    args = p.parse_args(argv)
    sig_path = shipped("robot_nav", "signature.lp")
    sig = Signature.from_file(sig_path)
    held = read_log(record(999, 0.0, args.episodes, args.world), sig)
    exact = 0
    for seed in args.seeds:
        log = record(seed, args.noise, args.episodes, args.world)
        out = CACHE / f"learned_{args.world}_{args.noise}_{seed}.lp"
        proc = subprocess.run([PY, "-m", "hilp", "induce", str(log), "--signature", str(sig_path), "-o", str(out), "--quiet"],
                              cwd=ROOT, capture_output=True, text=True)
        if proc.returncode != 0:
            raise SystemExit(f"hilp induce failed on {log}: {proc.stderr.strip()}")
        learning = float(re.search(r"learning ([0-9.]+) s", proc.stdout).group(1))
        rules = load_rules(out, sig)
        r = score(Simulator(rules, sig), held)
        ok = r.precondition_accuracy == 1.0 and r.next_state_accuracy == 1.0
        exact += ok
        n = sum(1 for line in log.read_text().splitlines() if line.strip())
        print(f"seed {seed}: {n} transitions, learning {learning:.1f} s, precondition {r.precondition_accuracy:.4f}, "
              f"next state {r.next_state_accuracy:.4f}{'  exact' if ok else ''}", flush=True)
        for c in rules.precondition:
            print(f"    {c}")
    print(f"exact on {exact} of {len(args.seeds)} seeds")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

"""MiniGrid's rules on recorded logs: how the reference rules score, and what `hilp induce` learns.

    .venv/bin/python benchmarks/minigrid_rules.py [--worlds ID ...] [--seeds 0 1 2] [--episodes 30] [--out DIR]

For every task and seed, ``hilp record --env minigrid --world ID --episodes N --seed S`` (the
oracle low level, as ``hilp record`` runs it) writes ``DIR/<task>-<seed>.jsonl``; a log already
there is kept, so a rerun only scores. Each log is scored with ``rules/minigrid/reference.lp``
(``hilp check``'s precondition and next-state accuracies). Then ``hilp induce`` learns from the
first seed's logs of every task concatenated (``DIR/learn.jsonl`` → ``DIR/learned.lp``; the whole
command's seconds and peak memory), and the learned rules are scored on every log of the other
seeds. The issue's Must: 1.000 / 1.000 everywhere. ``--json`` keeps the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TASKS = ("MiniGrid-DoorKey-8x8-v0", "MiniGrid-KeyCorridorS3R3-v0", "MiniGrid-UnlockPickup-v0",
         "MiniGrid-BlockedUnlockPickup-v0", "MiniGrid-MultiRoom-N4-S5-v1")
HILP = [sys.executable, "-m", "hilp"]


def run(argv: list) -> tuple[float, int]:
    """Run a hilp command; (seconds, peak resident memory in MB). A failing command stops the script."""
    start = time.perf_counter()
    proc = subprocess.Popen(HILP + argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise SystemExit(f"hilp {' '.join(argv)} failed ({proc.returncode}):\n{err}")
    return time.perf_counter() - start, usage.ru_maxrss // 1024


def scorer(rules_path: Path):
    """hilp check's figures of a rule file (read once, in MiniGrid's signature) on a log."""
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature

    sig = Signature.from_file(ROOT / "rules" / "minigrid" / "signature.lp")
    rules = load_rules(rules_path, sig)
    return lambda log: score(rules, sig, log)


def score(rules, sig, log: Path) -> dict:
    from hilp.logic.check import score as check
    from hilp.logic.simulate import Simulator
    from hilp.logic.transitions import read_log

    r = check(Simulator(rules, sig), read_log(log, sig))
    return {"transitions": r.transitions, "successes": r.successes,
            "precondition": round(r.precondition_accuracy, 4), "next_state": round(r.next_state_accuracy, 4)}


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--worlds", nargs="+", default=list(TASKS), metavar="ID", help="MiniGrid env ids (default: the five tasks)")
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2], metavar="S", help="recording seeds; the first is learned from (default 0 1 2)")
    p.add_argument("--episodes", type=int, default=30, metavar="N", help="episodes per recording (default 30)")
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "minigrid-rules", metavar="DIR", help="logs and learned rules (default runs/minigrid-rules)")
    p.add_argument("--json", type=Path, metavar="FILE", help="also write the figures here")
    args = p.parse_args(argv)
    if len(args.seeds) < 2:
        p.error("--seeds: at least two (one to learn from, one to score on)")
    args.out.mkdir(parents=True, exist_ok=True)
    reference = scorer(ROOT / "rules" / "minigrid" / "reference.lp")
    rows = []
    print("| task | seed | transitions | failures | reference: precondition | next state | learned: precondition | next state |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    logs = {}
    for world in args.worlds:
        for seed in args.seeds:
            log = logs[world, seed] = args.out / f"{world}-{seed}.jsonl"
            if not log.is_file():
                run(["record", "--env", "minigrid", "--world", world, "--episodes", str(args.episodes), "--seed", str(seed), "-o", str(log)])
            rows.append({"world": world, "seed": seed, "reference": reference(log)})
    learn = args.out / "learn.jsonl"
    learn.write_text("".join(logs[w, args.seeds[0]].read_text(encoding="utf-8") for w in args.worlds), encoding="utf-8")
    learned = args.out / "learned.lp"
    seconds, peak = run(["induce", str(learn), "--signature", str(ROOT / "rules" / "minigrid" / "signature.lp"), "-o", str(learned)])
    on_learned = scorer(learned)
    for row in rows:
        if row["seed"] != args.seeds[0]:
            row["learned"] = on_learned(logs[row["world"], row["seed"]])
        ref, got = row["reference"], row.get("learned")
        cells = f"{got['precondition']:.3f} | {got['next_state']:.3f}" if got else "(learned from) | —"
        print(f"| {row['world']} | {row['seed']} | {ref['transitions']} | {ref['transitions'] - ref['successes']} | "
              f"{ref['precondition']:.3f} | {ref['next_state']:.3f} | {cells} |")
    n = sum(1 for line in learn.read_text(encoding="utf-8").splitlines() if line.strip())
    print(f"\nhilp induce on the seed-{args.seeds[0]} logs ({n} transitions): {seconds:.1f} s, {peak} MB peak; {learned}:")
    print("\n".join(line for line in learned.read_text(encoding="utf-8").splitlines() if line.strip() and not line.startswith("%")))
    scored = [r for r in rows if "learned" in r]
    exact = all(r["reference"]["precondition"] == r["reference"]["next_state"] == 1.0 for r in rows)
    same = all(r["learned"]["precondition"] == r["learned"]["next_state"] == 1.0 for r in scored)
    print(f"\nreference 1.000 / 1.000 on every log: {'yes' if exact else 'no'}; learned 1.000 / 1.000 on every other seed's log: {'yes' if same else 'no'}")
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "induce_seconds": round(seconds, 1), "induce_peak_mb": peak, "learned_from": n}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

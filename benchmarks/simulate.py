"""Simulated transitions per second with the room reference rules: one by one, and batched.

    .venv/bin/python benchmarks/simulate.py [--queries N]

Queries are the shipped example log's transitions, repeated to N. Batched simulation answers a
batch from one clingo grounding; the ratio to one-by-one is printed. Target: >= 5,000/s batched.
"""

from __future__ import annotations

import argparse
import time

from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator
from hilp.logic.transitions import read_log


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--queries", type=int, default=20_000)
    ap.add_argument("--single", type=int, default=500, help="queries for the one-by-one timing")
    args = ap.parse_args()
    sig = Signature.from_file(shipped("room", "signature.lp"))
    sim = Simulator(load_rules(shipped("room", "reference.lp"), sig), sig)
    log = read_log(shipped("room", "example.jsonl"), sig)
    queries = [Query(t.state, t.subgoal, t.next_state) for t in log]
    queries = (queries * (args.queries // len(queries) + 1))[: args.queries]

    t0 = time.perf_counter()
    single = [sim.simulate(q.state, q.subgoal, q.observed) for q in queries[: args.single]]
    single_rate = len(single) / (time.perf_counter() - t0)
    print(f"one by one:        {single_rate:10,.0f} transitions/s  ({len(single)} queries)")
    for batch in (100, 1000, 5000):
        t0 = time.perf_counter()
        done = 0
        for i in range(0, len(queries), batch):
            out = sim.simulate_batch(queries[i : i + batch])
            done += len(out)
        rate = done / (time.perf_counter() - t0)
        print(f"batched ({batch:>5}):   {rate:10,.0f} transitions/s  ({done} queries, {rate / single_rate:5.1f}x one by one)")
    assert sim.simulate_batch(queries[: args.single]) == single, "batched and one-by-one disagree"


if __name__ == "__main__":
    main()

"""Simulated transitions per second with the room reference rules: one by one, and batched.

    .venv/bin/python benchmarks/simulate.py [--queries N]

Queries are transitions recorded on the room maps (train, test1, test2). Two sets: *distinct*
(no two queries give the parts the same facts) and *as recorded* (a log as `hilp record` writes
it, repeats included). Batched simulation leaves out facts that no rule body reads, writes each
distinct property set once, and grounds queries that agree on what the rules read once; so
*distinct* queries can still share work, as they do in real use.
Target: >= 5,000 transitions/s batched on distinct queries. Rates are per second of the process's
CPU time, which other load on the machine disturbs less than wall time.
"""

from __future__ import annotations

import argparse
import time

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.logic.contract import part_facts
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator


def rate(sim: Simulator, queries: list, batch: int) -> float:
    """Queries per second of this process's CPU time (steadier than wall time on a shared machine)."""
    t0 = time.process_time()
    for i in range(0, len(queries), batch):
        sim.simulate_batch(queries[i : i + batch])
    return len(queries) / (time.process_time() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--queries", type=int, default=20_000, help="queries per set (default 20000)")
    ap.add_argument("--single", type=int, default=500, help="queries for the one-by-one timing (default 500)")
    args = ap.parse_args()
    sig = Signature.from_file(shipped("room", "signature.lp"))
    sim = Simulator(load_rules(shipped("room", "reference.lp"), sig), sig)

    recorded, distinct, seen = [], [], set()
    seed = 0
    while len(distinct) < args.queries:
        for t in record(make("room", ("train", "test1", "test2")[seed % 3]), episodes=5, seed=seed):
            q = Query(t.state, t.subgoal, t.next_state)
            if len(recorded) < args.queries:
                recorded.append(q)
            key = part_facts(q.state, q.subgoal, sig, q.observed)
            if key not in seen:
                seen.add(key)
                distinct.append(q)
        seed += 1
    distinct = distinct[: args.queries]
    print(f"queries: {len(distinct)} distinct; {len(recorded)} as recorded ({len({part_facts(q.state, q.subgoal, sig, q.observed) for q in recorded})} of them distinct)")

    t0 = time.process_time()
    single = [sim.simulate(q.state, q.subgoal, q.observed) for q in distinct[: args.single]]
    single_rate = len(single) / (time.process_time() - t0)
    print(f"one by one:                 {single_rate:9,.0f} transitions/s")
    for name, queries in (("distinct", distinct), ("as recorded", recorded)):
        for batch in (100, 1000, 5000):
            r = rate(sim, queries, batch)
            print(f"batched {batch:>5}, {name:<11}: {r:9,.0f} transitions/s  ({r / single_rate:5.1f}x one by one)")
    assert sim.simulate_batch(distinct[: args.single]) == single, "batched and one-by-one disagree"


if __name__ == "__main__":
    main()

"""Simulated transitions per second with the reference rules, beside a fresh clingo Control per query.

    .venv/bin/python benchmarks/simulate.py [--queries N] [--nav-queries N] [--single N] [--plans N] [--domains room robot_nav]

Queries are transitions recorded in each domain's worlds (room: train, test1, test2; robot_nav:
train, test1, test2). Two sets: *distinct* (no two queries give the parts the same facts) and *as
recorded* (a log as `hilp record` writes it, repeats included). Every mode runs on a new
:class:`Simulator`, so no mode profits from another's grounding or cache:

- *fresh Control per part*: :meth:`Simulator.simulate_fresh`, each part grounded by name over the
  query's facts in a new ``clingo.Control`` (how ``simulate`` answered before; the first
  ``--single`` distinct queries);
- *fresh Control per query*: :meth:`Simulator.simulate_one_control`, both parts in one new
  Control with the query's facts, only the shown atoms read back (the baseline the ratios use);
- *one by one*: :meth:`Simulator.simulate` per query, over the same queries and over every
  distinct one (the first includes the groundings a cold simulator makes);
- *batched B*: :meth:`Simulator.simulate_batch` over chunks of B queries.

Planning: plans per second from the room train map's recorded states to its goal and to each room
known in the state (horizon 8),
:func:`hilp.logic.plan.plan` beside :func:`hilp.logic.plan.plan_fresh` (a fresh Control per
horizon), on the same states. The answers of every mode are checked equal to the baseline's.
Targets (issue 16): >= 5,000 transitions/s one by one, >= 50,000/s batched over distinct queries.
Rates are per second of the process's CPU time, which other load on the machine disturbs less
than wall time; the ratios against the baseline of the same run are the steadier figure.
"""

from __future__ import annotations

import argparse
import os
import time

from hilp.agents.domain import make
from hilp.agents.record import record
from hilp.logic.contract import part_facts
from hilp.logic.plan import offered_subgoals, plan, plan_fresh
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator

WORLDS = {"room": ("train", "test1", "test2"), "robot_nav": ("train", "test1", "test2")}


def cpu_rate(n: int, run) -> tuple[float, object]:
    t0 = time.process_time()
    out = run()
    return n / max(time.process_time() - t0, 1e-9), out


def queries(domain: str, sig: Signature, n: int, max_seeds: int = 2000) -> tuple[list, list]:
    """(distinct, as recorded): up to ``n`` of each, recorded over the domain's worlds."""
    recorded, distinct, seen = [], [], set()
    for seed in range(max_seeds):
        if len(distinct) >= n:
            break
        worlds = WORLDS[domain]
        for t in record(make(domain, worlds[seed % len(worlds)]), episodes=5, seed=seed):
            q = Query(t.state, t.subgoal, t.next_state)
            if len(recorded) < n:
                recorded.append(q)
            key = part_facts(q.state, q.subgoal, sig, q.observed)
            if key not in seen:
                seen.add(key)
                distinct.append(q)
    return distinct[:n], recorded


def bench_domain(domain: str, n: int, single: int) -> None:
    sig = Signature.from_file(shipped(domain, "signature.lp"))
    rules = load_rules(shipped(domain, "reference.lp"), sig)
    distinct, recorded = queries(domain, sig, n)
    repeats = len({part_facts(q.state, q.subgoal, sig, q.observed) for q in recorded})
    print(f"\n{domain}: {len(distinct)} distinct queries; {len(recorded)} as recorded ({repeats} of them distinct)")
    first = distinct[:single]
    reference = Simulator(rules, sig)
    per_part, want = cpu_rate(len(first), lambda: [reference.simulate_fresh(q.state, q.subgoal, q.observed) for q in first])
    base, lean = cpu_rate(len(first), lambda: [reference.simulate_one_control(q.state, q.subgoal, q.observed) for q in first])
    assert lean == want, "one fresh Control per query and one per part disagree"
    print(f"  {'fresh Control per part':<36} {per_part:9,.0f} transitions/s   (the contract's reading, as simulate was; {len(first)} distinct)")
    print(f"  {'fresh Control per query':<36} {base:9,.0f} transitions/s   (baseline: the leanest fresh Control; {len(first)} distinct)")

    def line(name: str, rate: float, sim: Simulator) -> None:
        print(f"  {name:<36} {rate:9,.0f} transitions/s  {rate / base:6.1f}x baseline   ({sim.groundings} groundings)")

    for label, qs in ((f"first {len(first)} distinct", first), (f"all {len(distinct)} distinct", distinct)):
        sim = Simulator(rules, sig)
        r, got = cpu_rate(len(qs), lambda: [sim.simulate(q.state, q.subgoal, q.observed) for q in qs])
        assert got[: len(first)] == want, "one by one and the fresh Control disagree"
        line(f"one by one, {label}", r, sim)
    for name, qs in (("distinct", distinct), ("as recorded", recorded)):
        for batch in (100, 1000, 5000):
            sim = Simulator(rules, sig)
            r, got = cpu_rate(len(qs), lambda: [p for i in range(0, len(qs), batch) for p in sim.simulate_batch(qs[i : i + batch])])
            if name == "distinct":
                assert got[: len(first)] == want, "batched and the fresh Control disagree"
            line(f"batched {batch:>5}, {name}", r, sim)


def bench_plans(n: int) -> None:
    """Plans from recorded states of the room train map to the map's goal and to every known room."""
    sig = Signature.from_file(shipped("room", "signature.lp"))
    rules = load_rules(shipped("room", "reference.lp"), sig)
    domain = make("room", "train")
    states = list(dict.fromkeys(t.state for t in record(domain, episodes=40, seed=0)))
    problems = [(s, g) for s in states for g in [domain.goal] + [frozenset({o}) for o in offered_subgoals(s, sig) if o not in s]][:n]
    fresh, want = cpu_rate(len(problems), lambda: [plan_fresh(rules, sig, s, g, horizon=8) for s, g in problems])
    rate, got = cpu_rate(len(problems), lambda: [plan(rules, sig, s, g, horizon=8) for s, g in problems])
    assert got == want, "the planner and a fresh Control per horizon disagree"
    found = sum(p is not None for p in got)
    print(f"\nplanning, room train map: {len(problems)} problems (recorded state; the map's goal or a known room), {found} with a plan within 8 steps:")
    print(f"  {'fresh Control per horizon':<36} {fresh:9,.1f} plans/s   (baseline)")
    print(f"  {'one grounding grown per step':<36} {rate:9,.1f} plans/s  {rate / fresh:6.1f}x baseline")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--queries", type=int, default=20_000, help="queries per set in the room domain (default 20000)")
    ap.add_argument("--nav-queries", type=int, default=5_000, help="queries per set in robot_nav (default 5000: its worlds record slowly)")
    ap.add_argument("--single", type=int, default=500, help="queries for the fresh-Control baseline (default 500)")
    ap.add_argument("--plans", type=int, default=200, help="states to plan from (default 200)")
    ap.add_argument("--domains", nargs="+", default=sorted(WORLDS), choices=sorted(WORLDS))
    args = ap.parse_args()
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())} ({os.cpu_count()} CPUs)")
    for domain in args.domains:
        bench_domain(domain, args.nav_queries if domain == "robot_nav" else args.queries, args.single)
    bench_plans(args.plans)
    print(f"\nload average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()

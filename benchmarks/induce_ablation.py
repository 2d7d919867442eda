"""Ablation of `hilp induce`'s trained weights: does torch choose the program?

For each domain (random room maps, robot navigation, the two-held-items shape), noise level and
seed: one synthetic log (tests/learner/synthetic.py, whose generators the tests hold equal to the
reference rules), learned as `hilp induce` does (20 % held out, seeded), once per way of reading
the program from the candidates (``Settings.choose``, in every round, so it also drives the rounds'
search):

- ``trained``: the learner — each slot's argmax of the trained slot weights;
- ``bottom``: every slot on ⊥ (the clause that derives nothing);
- ``random``: seeded random slot weights;
- ``greedy``: a greedy weighted cover of the candidates, no weights.

Each is followed by the same pruning and reduction. With ``--same-candidates`` the log is learned
once and the ablations read only the final program from the trained learner's final candidates. Printed per variant: *held-out accuracy* on a
separate noise-free log of the same domain (correct predictions over preconditions and next states:
(precondition correct + next state correct) / (transitions + successes)) and *exact* (1.0 on both,
i.e. equivalent to the reference rules on the held-out data). Then, per domain and noise level, on
how many seeds the trained weights beat every ablation (exact where the ablation is not, or at least
0.01 higher held-out accuracy); and, read over each seed's logs of all domains at once, on how many
seeds they beat every ablation on some log and lose to it on none.

    .venv/bin/python benchmarks/induce_ablation.py                       # everything (minutes)
    .venv/bin/python benchmarks/induce_ablation.py --domains hold --noise 0.2 --seeds 0
    .venv/bin/python benchmarks/induce_ablation.py --summary runs/induce_ablation.json   # verdicts again
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VARIANTS = ("trained", "bottom", "random", "greedy")


def _synthetic():
    spec = importlib.util.spec_from_file_location("hilp_synthetic", ROOT / "tests" / "learner" / "synthetic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def domains() -> dict:
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature

    syn = _synthetic()
    out = {}
    for name, sig, ref, gen in (
        ("room", shipped("room", "signature.lp"), shipped("room", "reference.lp"), syn.room_log),
        ("robot_nav", shipped("robot_nav", "signature.lp"), shipped("robot_nav", "reference.lp"), syn.nav_log),
        ("hold", syn.DATA / "hold" / "signature.lp", syn.DATA / "hold" / "reference.lp", syn.hold_log),
    ):
        s = Signature.from_file(sig)
        out[name] = (s, load_rules(ref, s), gen)
    return out


def held_out_accuracy(rules, sig, held) -> tuple[float, bool]:
    from hilp.logic.check import score
    from hilp.logic.simulate import Simulator

    r = score(Simulator(rules, sig), held)
    acc = (r.precondition_correct + r.next_state_correct) / (r.transitions + r.successes)
    return acc, r.precondition_accuracy == 1.0 and r.next_state_accuracy == 1.0


def add_learner_options(p: argparse.ArgumentParser) -> None:
    """``--price``, ``--tolerance`` and ``--workers``: the learner's settings an ablation varies or
    a timing needs (this benchmark's and benchmarks/random_programs.py's)."""
    p.add_argument("--price", type=float, default=None, metavar="F", help="TrainSettings.price: the clause price of half of the restarts (default the learner's; 0: none, the ablation of it)")
    p.add_argument("--tolerance", type=float, default=None, metavar="F", help="Settings.tolerance: the share of a clause's positives in failures a dropped body item may add (default the learner's)")
    p.add_argument("--workers", type=int, default=1, metavar="N", help="Settings.workers: processes learning (targets side by side, a search's sample in parts); default 1, so two benchmarks share 2 cores; `hilp induce` uses every core")


def with_learner_options(settings, args):
    """``settings`` with the ``--price`` / ``--tolerance`` / ``--workers`` given."""
    if args.price is not None:
        settings = replace(settings, train=replace(settings.train, price=args.price))
    if args.tolerance is not None:
        settings = replace(settings, tolerance=args.tolerance)
    return replace(settings, workers=args.workers)


def beats(t: dict, a: dict) -> bool:
    return (t["exact"] and not a["exact"]) or t["accuracy"] >= a["accuracy"] + 0.01


def _judged(wins: int, of: int, noise: float) -> tuple[bool, str]:
    """(whether ``wins`` of ``of`` seeds is the Must's two of three, its mark: none below noise 0.2)."""
    ok = wins >= (2 * of + 2) // 3
    return ok, "" if noise < 0.2 else ("  ok" if ok else "  MISSED")


def summary(rows: list[dict], domains: list[str], noises: list[float], ablations: list[str]) -> None:
    """Print the Must's verdicts on ``rows`` (this script's JSON rows): per domain, and over each seed's logs of all domains."""
    print("\ntrained beats every ablation (exact where it is not, or >= 0.01 held-out accuracy), seeds:")
    verdict = True
    for name in domains:
        for noise in noises:
            group = [r for r in rows if r["domain"] == name and r["noise"] == noise]
            wins = sum(all(beats(r["trained"], r[a]) for a in ablations) for r in group)
            per = ", ".join(f"{a} {sum(beats(r['trained'], r[a]) for r in group)}" for a in ablations)
            ok, mark = _judged(wins, len(group), noise)
            verdict &= ok or noise < 0.2
            print(f"  {name:>9} noise {noise}: {wins}/{len(group)} ({per}){mark}")
    print(f"must (noise >= 0.2, >= 2 of 3 seeds), per domain: {'met' if verdict else 'not met'}")
    # The criterion read over each seed's logs of all the domains at once: the trained weights
    # beat an ablation on a seed when they beat it on some domain's log and it beats them on none.
    print("over each seed's logs of all domains (trained beats the ablation on one and loses on none), seeds:")
    overall = True
    for noise in noises:
        seeds = sorted({r["seed"] for r in rows if r["noise"] == noise})
        by_seed = {s: [r for r in rows if r["noise"] == noise and r["seed"] == s] for s in seeds}
        wins = sum(all(any(beats(r["trained"], r[a]) for r in g) and not any(beats(r[a], r["trained"]) for r in g) for a in ablations) for g in by_seed.values())
        ok, mark = _judged(wins, len(seeds), noise)
        overall &= ok or noise < 0.2
        print(f"  noise {noise}: {wins}/{len(seeds)}{mark}")
    print(f"must (noise >= 0.2, >= 2 of 3 seeds), over all domains: {'met' if overall else 'not met'}")


def main(argv: list[str]) -> int:
    from hilp.learner.induce import Settings, induce

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--domains", nargs="+", default=["room", "robot_nav", "hold"])
    p.add_argument("--noise", nargs="+", type=float, default=[0.0, 0.1, 0.2, 0.3])
    p.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    p.add_argument("--transitions", type=int, default=1000)
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS, help="which ways to read the program (default all; trained alone gives a noise sweep)")
    p.add_argument("--repeat", type=int, default=1, metavar="N", help="learn each log N times and print the least seconds (timings on a shared machine; the rules are the same every time)")
    p.add_argument("--same-candidates", action="store_true", help="ablations read the trained learner's final candidates")
    add_learner_options(p)
    p.add_argument("--json", type=Path, default=ROOT / "runs" / "induce_ablation.json")
    p.add_argument("--summary", type=Path, default=None, metavar="JSON", help="print the verdicts of an earlier run's --json rows and stop")
    args = p.parse_args(argv)
    if args.summary is not None:
        rows = json.loads(args.summary.read_text())
        ablations = [v for v in VARIANTS if v != "trained" and all(v in r for r in rows)]
        summary(rows, list(dict.fromkeys(r["domain"] for r in rows)), sorted({r["noise"] for r in rows}), ablations)
        return 0
    variants = [v for v in VARIANTS if v in args.variants]
    ablations = [v for v in variants if v != "trained"]
    known = domains()
    rows = []
    print(f"{'domain':>9} {'noise':>5} {'seed':>4} {'s':>5}  " + "  ".join(f"{v:>13}" for v in variants), flush=True)
    for name in args.domains:
        sig, _, gen = known[name]
        held = gen(1000, seed=10_000)
        for noise in args.noise:
            for seed in args.seeds:
                log = gen(args.transitions, seed=seed, noise=noise)
                settings = with_learner_options(Settings(seed=seed, holdout=0.2), args)
                seconds = float("inf")
                for _ in range(max(1, args.repeat)):
                    start = time.perf_counter()
                    if args.same_candidates:
                        result = induce(log, sig, settings, variants=ablations)
                        learned = {v: result.rules if v == "trained" else result.variants[v].rules for v in variants}
                    else:
                        learned = {v: induce(log, sig, replace(settings, choose=v)).rules for v in variants}
                    seconds = min(seconds, time.perf_counter() - start)
                row = {"domain": name, "noise": noise, "seed": seed, "seconds": round(seconds, 1)}
                for v in variants:
                    rules = learned[v]
                    acc, exact = held_out_accuracy(rules, sig, held)
                    row[v] = {"accuracy": round(acc, 4), "exact": exact}
                rows.append(row)
                cells = "  ".join(f"{row[v]['accuracy']:>8.4f} {'ex' if row[v]['exact'] else '--':>4}" for v in variants)
                print(f"{name:>9} {noise:>5} {seed:>4} {seconds:>5.1f}  {cells}", flush=True)
    if "trained" not in variants or not ablations:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
        return 0
    summary(rows, args.domains, args.noise, ablations)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

"""`hilp induce` on domains it has never seen: random target programs, noisy logs, every ablation.

Each case draws a random precondition program (1–3 clauses, each ``go(Y) :- cur_act(X,Y)`` and
1–4 more literals over ``p/2``, ``q/2``, ``r/1`` and the event ``e/1``, within ``max_body`` 5 and
``max_vars`` 4, predicates used more than once) beside fixed effects (an add rule and a delete rule
with ``!=``), as tests/learner/test_random_targets.py does for one clause. A log of random worlds
(4–6 objects, random relations: tests/learner/synthetic.py's ``random_log``) is run with the drawn
program through the simulator, and a share
``--noise`` of the would-be successes is logged as failures (the robot stays), as
``hilp record --noise`` does. Cases whose log has fewer than 5 % or more than 95 % successes are
drawn again (they say little of the rule).

The log is learned as `hilp induce` does (20 % held out, seeded), once per way of reading the
program (``Settings.choose``, as benchmarks/induce_ablation.py: trained weights, all-⊥, random
weights, the greedy cover alone); the rules are scored on a noise-free log of 1,000 transitions of
new worlds: *accuracy* (precondition correct + next state correct) / (transitions + successes)
and *exact* (1.0 on both). Printed per case, then per noise level: how many are exact per variant
and on how many the trained weights beat every ablation (exact where it is not, or ≥ 0.01 higher).

    .venv/bin/python benchmarks/random_programs.py                           # 20 programs, noise 0 / 0.2
    .venv/bin/python benchmarks/random_programs.py --cases 5 --noise 0.3 --variants trained greedy
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from induce_ablation import VARIANTS, _synthetic, add_learner_options, beats, with_learner_options  # noqa: E402

syn = _synthetic()

VARS = "XYZT"


def clause(rng: random.Random) -> str:
    """``go(Y) :- cur_act(X,Y), ...``: 1–4 more literals, each sharing a variable with those before."""
    n_vars, body, size = 2, ["cur_act(X,Y)"], 1 + rng.randint(1, 4)
    while len(body) < size:
        name, arity = rng.choice(syn.RANDOM_PREDICATES)
        args: list[str] = []
        for k in range(arity):
            linked = any(a in VARS[:n_vars] for a in args)
            choices = list(VARS[:n_vars]) + ([VARS[n_vars]] if n_vars < 4 and (linked or k < arity - 1) else [])
            args.append(rng.choice(choices))
        if not any(a in VARS[:n_vars] for a in args):
            continue
        lit = f"{name}({','.join(args)})"
        if lit in body:
            continue
        n_vars = max([n_vars] + [VARS.index(a) + 1 for a in args])
        body.append(lit)
    return f"go(Y) :- {', '.join(body)}."


def draw(rng: random.Random, sig):
    """(precondition text, rule file) of a drawn program whose log has 5–95 % successes."""
    from hilp.logic.parse import parse_program
    from hilp.logic.rulefile import RuleFile

    while True:
        clauses = sorted({clause(rng) for _ in range(rng.choice((1, 1, 2, 2, 3)))})
        text = "\n".join(clauses)
        program = parse_program(f"#program precondition.\n{text}\n#program effect.\n{syn.RANDOM_EFFECTS}", "<target>")
        rules = RuleFile(tuple(program.parts["precondition"]), tuple(program.parts["effect"]))
        probe = syn.random_log(rules, sig, 400, seed=rng.randrange(10**6))
        share = sum(t.success for t in probe) / len(probe)
        if 0.05 <= share <= 0.95:
            return text, rules


def main(argv: list[str]) -> int:
    from hilp.learner.induce import Settings, induce
    from hilp.logic.check import score
    from hilp.logic.signature import Signature
    from hilp.logic.simulate import Simulator

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=20, help="random programs (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of the draw of programs")
    p.add_argument("--noise", nargs="+", type=float, default=[0.0, 0.2])
    p.add_argument("--transitions", type=int, default=1000)
    p.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    add_learner_options(p)
    p.add_argument("--json", type=Path, default=ROOT / "runs" / "random_programs.json")
    args = p.parse_args(argv)
    variants = [v for v in VARIANTS if v in args.variants]
    ablations = [v for v in variants if v != "trained"]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "signature.lp"
        path.write_text(syn.RANDOM_SIGNATURE)
        sig = Signature.from_file(path)
    rng = random.Random(args.seed)
    cases = [draw(rng, sig) for _ in range(args.cases)]
    rows = []
    print(f"{'case':>4} {'noise':>5} {'s':>5}  " + "  ".join(f"{v:>13}" for v in variants), flush=True)
    for k, (text, rules) in enumerate(cases):
        held = syn.random_log(rules, sig, 1000, seed=10_000 + k)
        for noise in args.noise:
            log = syn.random_log(rules, sig, args.transitions, seed=k, noise=noise)
            settings = with_learner_options(Settings(seed=k, holdout=0.2), args)
            row = {"case": k, "program": text, "noise": noise}
            start = time.perf_counter()
            for v in variants:
                learned = induce(log, sig, replace(settings, choose=v)).rules
                r = score(Simulator(learned, sig), held)
                acc = (r.precondition_correct + r.next_state_correct) / (r.transitions + r.successes)
                row[v] = {"accuracy": round(acc, 4), "exact": r.precondition_accuracy == 1.0 and r.next_state_accuracy == 1.0}
                if v == "trained":
                    row["seconds"] = round(time.perf_counter() - start, 1)
            rows.append(row)
            cells = "  ".join(f"{row[v]['accuracy']:>8.4f} {'ex' if row[v]['exact'] else '--':>4}" for v in variants)
            print(f"{k:>4} {noise:>5} {row.get('seconds', 0):>5.1f}  {cells}   {' | '.join(text.splitlines())}", flush=True)
    print()
    for noise in args.noise:
        group = [r for r in rows if r["noise"] == noise]
        exact = ", ".join(f"{v} {sum(r[v]['exact'] for r in group)}" for v in variants)
        line = f"noise {noise}: exact of {len(group)}: {exact}"
        if "trained" in variants and ablations:
            wins = sum(all(beats(r["trained"], r[a]) for a in ablations) for r in group)
            lost = sum(any(beats(r[a], r["trained"]) for a in ablations) for r in group)
            line += f"; trained beats every ablation on {wins}, an ablation beats trained on {lost}"
        print(line)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

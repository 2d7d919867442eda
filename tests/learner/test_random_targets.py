"""Generality: random target programs within small bounds, recovered from noise-free logs.

Hypothesis draws a precondition of one or two clauses, each of up to five body literals and four
variables (predicates may be used more than once), beside effects with an add rule and a delete rule with `!=`. Logs come
from running the drawn program with the simulator on random worlds; the learned rules must be
equivalent to it on a held-out log of new worlds.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hilp.learner.induce import Settings, induce
from hilp.logic.check import score
from hilp.logic.parse import parse_program
from hilp.logic.rulefile import RuleFile, render
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic as syn  # noqa: E402

VARS = "XYZT"


@st.composite
def preconditions(draw) -> str:
    """``go(Y) :- cur_act(X,Y), ...``: 1–4 more literals over p, q, r, e, each linked to the clause."""
    n_vars, body = 2, ["cur_act(X,Y)"]
    for _ in range(draw(st.integers(1, 4))):
        name, arity = draw(st.sampled_from(syn.RANDOM_PREDICATES))
        args = []
        for k in range(arity):
            linked = any(a in VARS[:n_vars] for a in args)
            choices = list(VARS[:n_vars]) + ([VARS[n_vars]] if n_vars < 4 and (linked or k < arity - 1) else [])
            v = draw(st.sampled_from(choices))
            n_vars = max(n_vars, VARS.index(v) + 1)
            args.append(v)
        lit = f"{name}({','.join(args)})"
        assume(lit not in body)
        body.append(lit)
    return f"go(Y) :- {', '.join(body)}."


def _program(clauses: list[str]) -> RuleFile:
    program = parse_program("#program precondition.\n" + "\n".join(clauses) + f"\n#program effect.\n{syn.RANDOM_EFFECTS}", "<target>")
    return RuleFile(tuple(program.parts["precondition"]), tuple(program.parts["effect"]))


@settings(max_examples=5, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(st.lists(preconditions(), min_size=1, max_size=2, unique=True))
def test_random_target_programs_are_recovered_exactly(tmp_path_factory, clauses):
    """One or two precondition clauses; each must derive, on the training log, at least 10
    successes that no other derives (enough coverage to say it is there)."""
    path = tmp_path_factory.mktemp("random") / "signature.lp"
    path.write_text(syn.RANDOM_SIGNATURE)
    sig = Signature.from_file(path)
    target = _program(clauses)
    train = syn.random_log(target, sig, 600, seed=1)
    successes = sum(t.success for t in train)
    assume(40 <= successes <= 560)  # enough of both kinds to say what the rule is
    if len(clauses) > 1:
        alone = [Simulator(_program([c]), sig) for c in clauses]
        derives = [{i for i, t in enumerate(train) if sim.simulate(t.state, t.subgoal).success} for sim in alone]
        assume(all(len(d - set().union(*(e for e in derives if e is not d))) >= 10 for d in derives))
    learned = induce(train, sig, Settings(seed=0)).rules
    report = score(Simulator(learned, sig), syn.random_log(target, sig, 400, seed=2))
    assert (report.precondition_accuracy, report.next_state_accuracy) == (1.0, 1.0), f"{clauses}\n{render(learned)}"

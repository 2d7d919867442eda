"""Generality: random target programs within small bounds, recovered from noise-free logs.

Hypothesis draws a precondition of up to five body literals and four variables (predicates may
be used more than once), beside effects with an add rule and a delete rule with `!=`. Logs come
from running the drawn program with the simulator on random worlds; the learned rules must be
equivalent to it on a held-out log of new worlds.
"""

from __future__ import annotations

import random

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hilp.learner.induce import Settings, induce
from hilp.logic.check import score
from hilp.logic.parse import parse_program
from hilp.logic.rulefile import RuleFile, render
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator
from hilp.logic.terms import atom
from hilp.logic.transitions import Transition

SIGNATURE = """\
subgoal(go, 1).
property(p, 2).
property(q, 2).
property(r, 1).
property(s, 2).
event(e, 1).
event(f, 1).
type(go, (obj,)).
type(p, (obj, obj)).
type(q, (obj, obj)).
type(r, (obj,)).
type(s, (obj, col)).
type(e, (obj,)).
type(f, (col,)).
max_body(5).
max_vars(4).
"""
EFFECTS = """\
e(X) :- go(X).
f(C) :- go(X), s(X,C).
del(f(D)) :- go(X), s(X,C), f(D), D != C.
"""
PREDICATES = (("p", 2), ("q", 2), ("r", 1), ("e", 1))
VARS = "XYZT"


@st.composite
def preconditions(draw) -> str:
    """``go(Y) :- cur_act(X,Y), ...``: 1–4 more literals over p, q, r, e, each linked to the clause."""
    n_vars, body = 2, ["cur_act(X,Y)"]
    for _ in range(draw(st.integers(1, 4))):
        name, arity = draw(st.sampled_from(PREDICATES))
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


def world(rng: random.Random) -> tuple[list, frozenset]:
    objs = list(range(1, rng.randint(4, 6) + 1))
    props = {atom("p", a, b) for a in objs for b in objs if rng.random() < 0.35}
    props |= {atom("q", a, b) for a in objs for b in objs if rng.random() < 0.35}
    props |= {atom("r", a) for a in objs if rng.random() < 0.5}
    props |= {atom("s", a, rng.choice(("c1", "c2", "c3"))) for a in objs if rng.random() < 0.5}
    return objs, frozenset(props)


def log(rules: RuleFile, sig: Signature, n: int, seed: int) -> list[Transition]:
    sim = Simulator(rules, sig)
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        objs, props = world(rng)
        at = objs[0]
        events = {atom("e", at)} | {atom("e", o) for o in objs[1:] if rng.random() < 0.3}
        if rng.random() < 0.5:
            events.add(atom("f", rng.choice(("c1", "c2", "c3"))))
        state = frozenset(props | events | {atom("go", at)})
        for _ in range(10):
            target = atom("go", rng.choice(objs))
            prediction = sim.simulate(state, target)
            after = prediction.next_state if prediction.success else state
            out.append(Transition(state, target, after, prediction.success, episode=episode, env="random:synthetic"))
            state = after
            if len(out) == n:
                break
        episode += 1
    return out


@settings(max_examples=3, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(preconditions())
def test_random_target_programs_are_recovered_exactly(tmp_path_factory, precondition):
    path = tmp_path_factory.mktemp("random") / "signature.lp"
    path.write_text(SIGNATURE)
    sig = Signature.from_file(path)
    program = parse_program(f"#program precondition.\n{precondition}\n#program effect.\n{EFFECTS}", "<target>")
    target = RuleFile(tuple(program.parts["precondition"]), tuple(program.parts["effect"]))
    train = log(target, sig, 600, seed=1)
    successes = sum(t.success for t in train)
    assume(40 <= successes <= 560)  # enough of both kinds to say what the rule is
    learned = induce(train, sig, Settings(seed=0)).rules
    report = score(Simulator(learned, sig), log(target, sig, 400, seed=2))
    assert (report.precondition_accuracy, report.next_state_accuracy) == (1.0, 1.0), f"{precondition}\n{render(learned)}"

"""Why a subgoal is (not) achievable: which rules fire with which facts, or which body literal fails.

The answer set of the part, computed by clingo (:meth:`Simulator.part_model`), says what is true;
this module matches each rule's body against it to name the facts a rule used, or, for a rule that
does not fire, the furthest it gets and the literal where it stops.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Optional

from . import contract
from .rulefile import EFFECT, PRECONDITION
from .signature import Signature
from .simulate import Prediction, Simulator
from .terms import Atom, Clause, Comparison, Const, Literal, Term, Var, substitute


@dataclass(frozen=True)
class Firing:
    """A rule instance that holds: the head it derives and the true body atoms it used."""

    clause: Clause
    head: Atom
    used: tuple


@dataclass(frozen=True)
class Blocked:
    """A rule that derives nothing for this query: how far its body gets and where it stops."""

    clause: Clause
    satisfied: tuple  # body items that hold under the best partial substitution
    failing: Optional[object]  # the first body item that cannot hold there (partly ground); None: head mismatch
    reason: str


@dataclass
class Explanation:
    prediction: Prediction
    fired: list = field(default_factory=list)  # Firing of precondition rules deriving the subgoal
    blocked: list = field(default_factory=list)  # Blocked precondition rules
    effects: list = field(default_factory=list)  # Firing of effect rules


def explain(sim: Simulator, state: Iterable[Atom], subgoal: Atom, observed: Optional[Iterable[Atom]] = None) -> Explanation:
    state = frozenset(state)
    sig = sim.signature
    prediction = sim.simulate(state, subgoal, observed)
    true_pre = set(sim.part_model(PRECONDITION, contract.precondition_facts(state, subgoal, sig)))
    out = Explanation(prediction)
    for c in sim.rules.precondition:
        start = _unify(c.head, subgoal, {})
        if start is None:
            out.blocked.append(Blocked(c, (), None, f"its head {c.head} does not match {subgoal}"))
            continue
        firings = [Firing(c, subgoal, used) for _, used in _matches(c.body, true_pre, start)]
        if firings:
            out.fired.append(firings[0])
        else:
            out.blocked.append(_blocked(c, true_pre, start))
    if prediction.success:
        true_eff = set(sim.part_model(EFFECT, contract.effect_facts(state, subgoal, sig, observed)))
        for c in sim.rules.effect:
            for theta, used in _matches(c.body, true_eff, {}):
                out.effects.append(Firing(c, substitute(c.head, theta), used))
    return out


def _matches(body: tuple, true: set, theta: dict):
    """Every (substitution, used atoms) under which all of ``body`` holds in ``true``, once per set of atoms.

    Positive literals are matched first, so that negations and comparisons meet ground terms.
    """
    items = sorted(body, key=lambda b: not (isinstance(b, Literal) and b.positive))

    def go(i: int, theta: dict, used: tuple):
        if i == len(items):
            yield theta, used
            return
        item = items[i]
        if isinstance(item, Literal) and item.positive:
            for a in sorted(true, key=str):
                t2 = _unify(item.atom, a, theta)
                if t2 is not None:
                    yield from go(i + 1, t2, used + (a,))
        elif isinstance(item, Literal):
            g = substitute(item.atom, theta)
            if g.is_ground() and g not in true:
                yield from go(i + 1, theta, used)
        elif _compare(substitute(item, theta)):
            yield from go(i + 1, theta, used)

    seen = set()
    for theta2, used in go(0, theta, ()):
        key = frozenset(used)
        if key not in seen:
            seen.add(key)
            yield theta2, used


def _blocked(c: Clause, true: set, start: dict) -> Blocked:
    """The longest prefix of the body (positive literals first) that holds, and the item after it."""
    items = sorted(c.body, key=lambda b: not (isinstance(b, Literal) and b.positive))
    best: tuple = ((), start)
    for k in range(1, len(items) + 1):
        found = next(iter(_matches(tuple(items[:k]), true, start)), None)
        if found is None:
            break
        best = (tuple(items[:k]), found[0])
    held, theta = best
    failing = substitute(items[len(held)], theta) if len(held) < len(items) else None
    if isinstance(failing, Literal) and failing.positive:
        reason = f"no true atom matches {failing.atom}"
    elif isinstance(failing, Literal):
        reason = f"{failing.atom} is true"
    elif failing is not None:
        reason = f"{failing} does not hold"
    else:
        reason = "the body holds but the head differs"
    return Blocked(c, tuple(substitute(h, theta) for h in held), failing, reason)


def _unify(pattern: Term, ground: Term, theta: dict) -> Optional[dict]:
    if isinstance(pattern, Var):
        if pattern.name == "_":
            return theta
        bound = theta.get(pattern)
        if bound is None:
            out = dict(theta)
            out[pattern] = ground
            return out
        return theta if bound == ground else None
    if isinstance(pattern, Atom):
        if not isinstance(ground, Atom) or pattern.pred != ground.pred or pattern.arity != ground.arity:
            # a zero-arity name may be a Const in argument position
            return theta if isinstance(ground, Const) and pattern.arity == 0 and ground.value == pattern.pred else None
        for p, g in zip(pattern.args, ground.args):
            theta = _unify(p, g, theta)
            if theta is None:
                return None
        return theta
    return theta if pattern == ground else None


def _rank(t: Term):
    if isinstance(t, Const) and isinstance(t.value, int):
        return (0, t.value, "")
    if isinstance(t, Const) and t.string:
        return (2, 0, str(t.value))
    return (1, 0, str(t))


def _compare(c: Comparison) -> bool:
    if not all(isinstance(t, (Const, Atom)) for t in (c.left, c.right)):
        return False
    a, b = _rank(c.left), _rank(c.right)
    return {"=": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[c.op]


def describe(exp: Explanation, subgoal: Atom, signature: Signature) -> str:
    """The explanation as text, one rule per paragraph."""
    p = exp.prediction
    lines = [f"{subgoal}: {'achievable' if p.success else 'not achievable'}"]
    for f in exp.fired:
        lines.append(f"  by {_rule(f.clause)}")
        lines.append(f"     with {', '.join(map(str, f.used)) or 'no facts'}")
    for b in exp.blocked:
        lines.append(f"  not by {_rule(b.clause)}")
        if b.satisfied:
            lines.append(f"     holds as far as {', '.join(map(str, b.satisfied))}")
        lines.append(f"     stops: {b.reason}")
    if p.wrong_subgoals:
        lines.append("  the rules also derive " + ", ".join(sorted(map(str, p.wrong_subgoals))) + " (a wrong prediction by the contract)")
    if p.success:
        lines.append("effects:")
        for f in exp.effects:
            lines.append(f"  {f.head} by {_rule(f.clause)}")
            lines.append(f"     with {', '.join(map(str, f.used))}")
        if not exp.effects:
            lines.append("  no effect rule fires")
    return "\n".join(lines)


def _rule(c: Clause) -> str:
    where = f" (line {c.line})" if c.line else ""
    return f"{Clause(c.head, c.body)}{where}"

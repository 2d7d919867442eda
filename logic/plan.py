"""Planning over a rule file: the shortest sequence of subgoals from a state to a goal, with clingo.

The multi-step encoding is generated from the rule file by the same tagged rewriting the batched
simulator uses (:mod:`hilp.logic.encode`), with time steps as the worlds, so a plan follows the
contract step by step (``docs/rule-files.md``):

- ``holds(T,A)``: the non-subgoal atoms of the state at step T; ``cur(T,G)``: its subgoal atom;
- ``act(T,G)``: the subgoal attempted at step T, one per step, among the subgoals on offer;
- precondition rules over ``pre(T,_)`` (= holds plus ``cur_act(X,Y)``); every step must succeed;
- effect rules over ``eff(T,_)`` (= holds plus G; properties are those known in the state);
- ``holds(T+1,_)`` by the contract's next-state formula.

Plans are searched by iterative deepening (horizon 0, 1, ...), so the first plan found is shortest.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

from . import asp, contract, encode
from .rulefile import RuleFile
from .signature import CUR_ACT, DEL, Signature
from .terms import Atom, Const, sorted_atoms

_PRE, _EFF = "pre", "eff"


@dataclass(frozen=True)
class Plan:
    steps: tuple  # subgoal atoms in order
    states: tuple  # predicted state before each step, and the final state


def offered_subgoals(state: Iterable[Atom], signature: Signature, extra: Iterable[Atom] = ()) -> list[Atom]:
    """Subgoal atoms over the objects known so far: constants of the subgoal's type in the state.

    Typed signatures give the type; without types every constant of the state is an object.
    """
    sub = signature.subgoal
    want = sub.arg_type(0)
    objects: set = set()
    for a in list(state) + list(extra):
        p = signature.get(a.pred)
        if p is None or p.arity != a.arity:
            continue
        for i, t in enumerate(a.args):
            if isinstance(t, Const) and (not sub.types or p.arg_type(i) == want):
                objects.add(t)
    return [Atom(sub.name, (o,)) for o in sorted(objects, key=_object_order)]


def _object_order(c: Const):
    """Integers in numeric order, then names; a name before the string of the same text (``a``, ``"a"``)."""
    return (0, c.value, "", False) if isinstance(c.value, int) else (1, 0, str(c.value), c.string)


def encoding(rules: RuleFile, signature: Signature) -> str:
    """The horizon-independent part of the planning program (facts and horizon come separately)."""
    sub = signature.subgoal
    lines = [
        encode.tagged(rules.precondition, _PRE),
        encode.tagged(rules.effect, _EFF),
        f"{encode.WORLD}(T) :- step(T).",
        "1 { act(T,G) : offer(G) } 1 :- step(T).",
        "pre(T,A) :- holds(T,A), step(T).",
        f"pre(T,{CUR_ACT}(X,Y)) :- cur(T,{sub.name}(X)), act(T,{sub.name}(Y)).",
        ":- act(T,G), not pre(T,G).",
        "eff(T,A) :- holds(T,A), step(T).",
        "eff(T,G) :- act(T,G).",
        "cur(T+1,G) :- act(T,G).",
        f"holds(T+1,A) :- holds(T,A), step(T), not eff(T,{DEL}(A)).",
    ]
    for e in signature.events:
        pat = encode.pattern(e.name, e.arity)
        lines.append(f"holds(T+1,{pat}) :- eff(T,{pat}), step(T), not holds(T,{pat}).")
    lines += ["#show act/2."]
    return "\n".join(lines) + "\n"


def plan(rules: RuleFile, signature: Signature, state: Iterable[Atom], goal: Iterable[Atom], *, horizon: int = 10, offer: Optional[Sequence[Atom]] = None) -> Optional[Plan]:
    """The shortest plan (at most ``horizon`` steps) after which every goal atom holds; None if none.

    A goal atom is a subgoal atom (where the agent must end) or any other atom of the state. The goal
    is a conjunction, so its atoms are put in one order (:func:`sorted_atoms`): a set and a list of
    the same atoms give the same plan. The subgoals on offer are used in the order given.
    """
    state = frozenset(state)
    current, rest = contract.split_state(state, signature)
    goal = sorted_atoms(goal)  # the program, and so the plan clingo finds first, must not follow set order
    options = list(offer) if offer is not None else offered_subgoals(state, signature, goal)
    base = [encoding(rules, signature), f"cur(0,{current}).\n", encode.facts(Atom("holds", (Const(0), a)) for a in sorted(rest, key=str))]
    base.append(encode.facts(Atom("offer", (g,)) for g in options))
    sub = signature.subgoal.name
    for h in range(horizon + 1):
        checks = []
        for g in goal:
            checks.append(f":- not cur({h},{g}).\n" if g.pred == sub else f":- not holds({h},{g}).\n")
        steps = encode.facts(Atom("step", (Const(t),)) for t in range(h))
        symbols = asp.solve([("base", "".join(base) + steps + "".join(checks))], ["base"], origin=rules.path, shown=True, scripts=bool(rules.scripts), none_if_unsat=True)
        if symbols is None:
            continue
        acts = sorted((s.arguments[0].number, asp.symbol_to_atom(s.arguments[1])) for s in symbols)
        return _replay(rules, signature, state, [a for _, a in acts])
    return None


def _replay(rules: RuleFile, signature: Signature, state: frozenset, steps: list[Atom]) -> Plan:
    from .simulate import Simulator

    sim = Simulator(rules, signature)
    states = [state]
    for g in steps:
        states.append(sim.simulate(states[-1], g).next_state)
    return Plan(tuple(steps), tuple(states))

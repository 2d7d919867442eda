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
The horizons without a plan are ruled out in **one** clingo grounding that grows a step at a time
(:func:`steps_encoding`, :class:`hilp.logic.multishot.Steps`): step ``t``'s rules are grounded once,
and each horizon is one more solve. The grounding of an initial state serves every goal asked of
it (each goal is a small part of its own, switched on by an external). The shortest horizon found, the plan itself is read from the
program of that horizon alone (:func:`encoding`), so that among equally short plans the one
returned is the one a fresh clingo Control over that program finds first, as always. The steps
are replayed with the planner's one :class:`~hilp.logic.simulate.Simulator`, and plans are
cached per state, goal, offer and horizon (:class:`Planner`).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

from . import asp, contract, encode
from .multishot import Steps
from .rulefile import RuleFile
from .signature import CUR_ACT, DEL, Signature
from .terms import Atom, Const, sorted_atoms

_PRE, _EFF = "pre", "eff"
MAX_SEARCHES = 64  # step groundings kept per planner, one per initial state and offer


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


def _step_rules(rules: RuleFile, signature: Signature, t: str, world=None) -> list:
    """The rules from state ``t`` to state ``t+1``: the tagged parts, one subgoal chosen, its
    precondition checked, the next state built. ``t`` is the variable ``T`` ranging over ``step(T)``
    (one program for every step) or the constant ``t`` of a ``#program step(t).`` part."""
    sub = signature.subgoal
    guard = ", step(T)" if t == "T" else ""
    lines = [
        encode.tagged(rules.precondition, _PRE, world=world),
        encode.tagged(rules.effect, _EFF, world=world),
        f"{encode.WORLD}({t}) :- step(T)." if guard else f"{encode.WORLD}({t}).",
        f"1 {{ act({t},G) : offer(G) }} 1 :- step(T)." if guard else f"1 {{ act({t},G) : offer(G) }} 1.",
        f"pre({t},A) :- holds({t},A){guard}.",
        f"pre({t},{CUR_ACT}(X,Y)) :- cur({t},{sub.name}(X)), act({t},{sub.name}(Y)).",
        f":- act({t},G), not pre({t},G).",
        f"eff({t},A) :- holds({t},A){guard}.",
        f"eff({t},G) :- act({t},G).",
        f"cur({t}+1,G) :- act({t},G).",
        f"holds({t}+1,A) :- holds({t},A){guard}, not eff({t},{DEL}(A)).",
    ]
    for e in signature.events:
        pat = encode.pattern(e.name, e.arity)
        lines.append(f"holds({t}+1,{pat}) :- eff({t},{pat}){guard}, not holds({t},{pat}).")
    return lines


def encoding(rules: RuleFile, signature: Signature) -> str:
    """The horizon-independent part of the planning program (facts and horizon come separately)."""
    return "\n".join(_step_rules(rules, signature, "T") + ["#show act/2."]) + "\n"


def steps_encoding(rules: RuleFile, signature: Signature) -> str:
    """:func:`encoding` as parts grounded one step at a time: ``#program step(t).`` holds the rules
    of step t (from state t to state t+1); the horizon's goal test is :func:`goal_part`."""
    return "\n".join(["#program step(t)."] + _step_rules(rules, signature, "t", world=Const("t"))) + "\n"


def goal_part(goal: Sequence[Atom], signature: Signature, k: int) -> str:
    """``#program goal_k(h).``: goal k holds at step h, while the external ``horizon(k,h)`` is true."""
    sub = signature.subgoal.name
    lines = [f"#program goal_{k}(h).", f"#external horizon({k},h)."]
    for g in goal:
        lines.append(f":- horizon({k},h), not cur(h,{g})." if g.pred == sub else f":- horizon({k},h), not holds(h,{g}).")
    return "\n".join(lines) + "\n"


class _Search:
    """The step grounding from one initial state (and offer), shared by every goal asked of it."""

    def __init__(self, planner: "Planner", initial: str):
        self._steps = Steps(origin=planner.rules.path, scripts=bool(planner.rules.scripts))
        self._steps.add("base", [], initial)
        self._steps.add("step", ["t"], planner._steps)
        self._steps.ground("base", [])
        self._signature = planner.signature
        self._grounded_steps = 0
        self._goals: dict = {}  # goal -> (k, horizons grounded for it)
        self._on: Optional[str] = None  # the external true now

    def shortest(self, goal: tuple, horizon: int) -> Optional[int]:
        """The least horizon at most ``horizon`` with a plan to ``goal``; None if none."""
        if goal not in self._goals:
            k = len(self._goals)
            self._steps.add(f"goal_{k}", ["h"], goal_part(goal, self._signature, k))
            self._goals[goal] = [k, 0]
        entry = self._goals[goal]
        k = entry[0]
        for h in range(horizon + 1):
            while self._grounded_steps < h:
                self._steps.ground("step", [self._grounded_steps])
                self._grounded_steps += 1
            while entry[1] <= h:
                self._steps.ground(f"goal_{k}", [entry[1]])
                entry[1] += 1
            self._switch(f"horizon({k},{h})")
            if self._steps.satisfiable():
                return h
        return None

    def _switch(self, external: str) -> None:
        if self._on is not None:
            self._steps.set_external(self._on, False)
        self._steps.set_external(external, True)
        self._on = external


class Planner:
    """Plans over one rule file: its simulator, its step encoding and the plans found so far."""

    def __init__(self, rules: RuleFile, signature: Signature):
        from .simulate import Simulator

        self.rules = rules
        self.signature = signature
        self.simulator = Simulator(rules, signature)
        self._encoding = encoding(rules, signature)
        self._steps = steps_encoding(rules, signature)
        self._plans: dict = {}
        self._searches: dict = {}  # (state, offer) -> _Search, least recently used first

    def plan(self, state: Iterable[Atom], goal: Iterable[Atom], *, horizon: int = 10, offer: Optional[Sequence[Atom]] = None) -> Optional[Plan]:
        """See :func:`plan`."""
        state = frozenset(state)
        current, rest = contract.split_state(state, self.signature)
        goal = sorted_atoms(goal)  # the program, and so the plan clingo finds first, must not follow set order
        options = list(offer) if offer is not None else offered_subgoals(state, self.signature, goal)
        key = (state, tuple(goal), tuple(options), horizon)
        if key in self._plans:
            return self._plans[key]
        initial = f"cur(0,{current}).\n" + encode.facts(Atom("holds", (Const(0), a)) for a in sorted(rest, key=str))
        initial += encode.facts(Atom("offer", (g,)) for g in options)
        search = self._searches.pop((state, key[2]), None) or _Search(self, initial)
        self._searches[(state, key[2])] = search  # most recently used last
        if len(self._searches) > MAX_SEARCHES:
            del self._searches[next(iter(self._searches))]
        h = search.shortest(key[1], horizon)
        found = None if h is None else self._plan_at(state, initial, goal, h)
        if len(self._plans) > 10_000:
            self._plans.clear()
        self._plans[key] = found
        return found

    def _plan_at(self, state: frozenset, initial: str, goal: list, h: int) -> Plan:
        """The plan of horizon ``h`` that a fresh Control over that horizon's program finds first."""
        acts = _acts_at(self.rules, self.signature, self._encoding + initial, goal, h)
        assert acts is not None, "the step encoding and the horizon's program agree"
        states = [state]
        for g in acts:
            states.append(self.simulator.simulate(states[-1], g).next_state)
        return Plan(tuple(acts), tuple(states))


_planners: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def planner(rules: RuleFile, signature: Signature) -> Planner:
    """The :class:`Planner` of this rule file object (made once, dropped with the rule file)."""
    found = _planners.get(rules)
    if found is None or found.signature is not signature:
        found = _planners[rules] = Planner(rules, signature)
    return found


def plan(rules: RuleFile, signature: Signature, state: Iterable[Atom], goal: Iterable[Atom], *, horizon: int = 10, offer: Optional[Sequence[Atom]] = None) -> Optional[Plan]:
    """The shortest plan (at most ``horizon`` steps) after which every goal atom holds; None if none.

    A goal atom is a subgoal atom (where the agent must end) or any other atom of the state. The goal
    is a conjunction, so its atoms are put in one order (:func:`sorted_atoms`): a set and a list of
    the same atoms give the same plan. The subgoals on offer are used in the order given.
    """
    return planner(rules, signature).plan(state, goal, horizon=horizon, offer=offer)


def plan_fresh(rules: RuleFile, signature: Signature, state: Iterable[Atom], goal: Iterable[Atom], *, horizon: int = 10, offer: Optional[Sequence[Atom]] = None) -> Optional[Plan]:
    """:func:`plan` the plain way: a fresh Control per horizon, steps replayed with fresh Controls
    (:meth:`~hilp.logic.simulate.Simulator.simulate_fresh`). The baseline benchmarks compare with;
    tests hold the two equal."""
    from .simulate import Simulator

    state = frozenset(state)
    current, rest = contract.split_state(state, signature)
    goal = sorted_atoms(goal)
    options = list(offer) if offer is not None else offered_subgoals(state, signature, goal)
    initial = f"cur(0,{current}).\n" + encode.facts(Atom("holds", (Const(0), a)) for a in sorted(rest, key=str))
    initial += encode.facts(Atom("offer", (g,)) for g in options)
    program = encoding(rules, signature) + initial
    for h in range(horizon + 1):
        acts = _acts_at(rules, signature, program, goal, h)
        if acts is None:
            continue
        sim = Simulator(rules, signature)
        states = [state]
        for g in acts:
            states.append(sim.simulate_fresh(states[-1], g).next_state)
        return Plan(tuple(acts), tuple(states))
    return None


def _acts_at(rules: RuleFile, signature: Signature, program: str, goal: list, h: int) -> Optional[list]:
    """The subgoals of the first plan a fresh Control finds over ``h`` steps of ``program``; None if none."""
    sub = signature.subgoal.name
    checks = "".join(f":- not cur({h},{g}).\n" if g.pred == sub else f":- not holds({h},{g}).\n" for g in goal)
    steps = encode.facts(Atom("step", (Const(t),)) for t in range(h))
    symbols = asp.solve([("base", program + steps + checks)], ["base"], origin=rules.path, shown=True, scripts=bool(rules.scripts), none_if_unsat=True)
    if symbols is None:
        return None
    return [a for _, a in sorted((s.arguments[0].number, asp.symbol_to_atom(s.arguments[1])) for s in symbols)]

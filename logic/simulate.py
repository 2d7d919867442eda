"""Simulation on the rule-file contract, backed by clingo: the rule file grounded once, many queries.

What is grounded when (``docs/rule-files.md``, "What is grounded when, what a call costs"):

- Making a :class:`Simulator` grounds nothing.
- The first query grounds the two parts once, rewritten over tagged inputs (``pre(0,a)``,
  ``eff(0,a)``, :func:`hilp.logic.encode.tagged`), over a *universe* of input atoms declared
  ``#external`` (:class:`hilp.logic.multishot.Grounded`): every input atom seen so far, and every
  atom of a predicate some rule body reads over the constants seen for each argument type.
- A query then costs one solve: its facts are set true (only the inputs that changed since the
  last solve are assigned), the rest stay false. Both parts are answered by the same solve.
- A query with an atom outside the universe (a constant not seen before) grows the universe and
  grounds once more; a batch grows it once for all its queries.
- Answers are cached by what each part reads: the precondition's answer by its input facts, the
  effect's by its own (facts of predicates no rule body mentions left out: they cannot change what
  a part derives). Repeated questions cost a dictionary look-up, one by one or batched.

For a stratified rule file (every file whose effect rules do not reach an event through ``not`` of
itself), the one answer set under the inputs is the one a fresh ``clingo.Control`` grounding the
part by name over the query's facts finds (:meth:`Simulator.simulate_fresh`, the contract's
reading kept as the baseline); a test holds the two equal on every recorded transition. A file
that is not stratified may have several answer sets, and which one a solver finds first depends
on the grounding: such files are answered by :meth:`Simulator.simulate_fresh` only.

Facts go to clingo in text order, never in set order, so the programs, and the order of the atoms
:meth:`Simulator.part_model` returns, do not depend on the hash seed.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

from . import asp, contract, encode
from .multishot import Grounded
from .rulefile import EFFECT, PRECONDITION, RuleFile, render
from .signature import CUR_ACT, DEL, PROPERTY, Predicate, Signature
from .terms import Atom, Const, Literal

_PRE, _EFF = "pre", "eff"
# An input is the external pre(0,a) / eff(0,a) itself, except where the part's rules derive its
# predicate (an event read and derived by effect rules): clingo would let the rules alone decide
# such an atom, so the input is in_eff(0,a), joined to eff(0,a) by a bridge rule.
_BRIDGED = {_EFF: "in_eff"}
_WORLD = Const(0)  # the tagged rules' one world
MAX_UNIVERSE = 20_000  # input atoms the type closure may add; beyond, only the atoms seen are grounded
MAX_CACHE = 200_000  # answers kept per part before the cache starts again
MAX_STATES = 20_000  # states (and next states) whose input facts are kept, by identity


@dataclass(frozen=True)
class Query:
    """One question for the model: from ``state``, attempt ``subgoal``; ``observed`` is S' if known."""

    state: frozenset
    subgoal: Atom
    observed: Optional[frozenset] = None


@dataclass(frozen=True)
class Prediction:
    """What the rules say of a query: success, the next state, and every subgoal atom derived."""

    subgoal: Atom
    success: bool
    next_state: frozenset
    derived_subgoals: frozenset
    added: frozenset = frozenset()
    deleted: frozenset = frozenset()

    @property
    def wrong_subgoals(self) -> frozenset:
        """Derived subgoal atoms other than the attempted one (each makes the prediction wrong)."""
        return self.derived_subgoals - {self.subgoal}


def _ordered(atoms: Iterable[Atom]) -> list[Atom]:
    """Atoms in text order: set order changes with Python's hash seed, and clingo's with it."""
    return sorted(atoms, key=str)


def _body_predicates(clauses) -> frozenset:
    return frozenset(a.pred for c in clauses for a in c.body_atoms())


def stratified(clauses) -> bool:
    """No head predicate depends on itself through a ``not`` (so the part has one answer set)."""
    heads = {c.head.pred for c in clauses}
    edges: dict = {}
    negative = set()
    for c in clauses:
        for item in c.body:
            if isinstance(item, Literal) and item.atom.pred in heads:
                edges.setdefault(c.head.pred, set()).add(item.atom.pred)
                if not item.positive:
                    negative.add((c.head.pred, item.atom.pred))

    def reaches(start: str, goal: str) -> bool:
        seen, stack = {start}, [start]
        while stack:
            p = stack.pop()
            if p == goal:
                return True
            for q in edges.get(p, ()):
                if q not in seen:
                    seen.add(q)
                    stack.append(q)
        return False

    return not any(reaches(body, head) for head, body in negative)


class Simulator:
    """Predicts transitions from a rule file; construct once, query many times."""

    def __init__(self, rules: RuleFile, signature: Signature):
        self.rules = rules
        self.signature = signature
        self._text = render(rules)
        # Facts of predicates no body mentions cannot change what a part derives: leave them out.
        self._inputs = {_PRE: _body_predicates(rules.precondition), _EFF: _body_predicates(rules.effect) | {signature.subgoal.name}}
        self._multishot = stratified(rules.precondition) and stratified(rules.effect)
        self._heads = {_PRE: frozenset(c.head.pred for c in rules.precondition), _EFF: frozenset(c.head.pred for c in rules.effect)}
        sub = signature.subgoal
        events = [encode.pattern(e.name, e.arity) for e in signature.events]
        self._program = (
            "".join(s + "\n" for s in rules.scripts)
            + encode.facts([Atom(encode.WORLD, (_WORLD,))])
            + encode.tagged(rules.precondition, _PRE)
            + encode.tagged(rules.effect, _EFF)
            + encode.bridge(_EFF, _BRIDGED[_EFF])
            + encode.show_tagged(_PRE, [encode.pattern(sub.name, sub.arity)])
            + encode.show_tagged(_EFF, events + [Atom(DEL, (e,)) for e in events])
        )
        self._property_arity = frozenset((p.name, p.arity) for p in signature.properties)
        self._reads_cur_act = CUR_ACT in self._inputs[_PRE]
        self._sub = signature.subgoal.name
        # By identity (a state object recurs: a search asks every subgoal of one state), not by
        # equality, which compares every atom of two equal states.
        self._states: dict = {}  # id(state) -> (state, its subgoal's object, the rest, part inputs as text)
        self._observed: dict = {}  # id(S') -> (S', the properties effect rules read, as text)
        self._grounded: Optional[Grounded] = None
        self._universe: dict = {_PRE: frozenset(), _EFF: frozenset()}
        self._pre_answers: dict = {}  # live precondition rules -> derived subgoal atoms
        self._eff_answers: dict = {}  # live effect rules -> (added events, deleted events)
        self.groundings = 0  # how many times the universe was grounded (for tests and benchmarks)
        # Growing the grounding, as a rent-or-buy choice: CPU seconds of the last grounding, of
        # one fresh query (a first guess, then measured), and spent fresh since the last grounding.
        self._ground_cost, self._fresh_cost, self._debt = 0.0, 5e-4, 0.0
        self._pending: list = []  # facts answered fresh since the last grounding

    # -- the contract's reading: a fresh Control per part --------------------------------------
    def simulate_fresh(self, state: Iterable[Atom], subgoal: Atom, observed: Optional[Iterable[Atom]] = None) -> Prediction:
        """One query, grounding ``precondition`` and then ``effect`` by name over its facts, in a
        fresh ``clingo.Control`` each (what a user would do with clingo's API; the baseline)."""
        state = frozenset(state)
        pre_model = self._solve_part(PRECONDITION, contract.precondition_facts(state, subgoal, self.signature))
        subgoals = frozenset(a for a in pre_model if a.pred == self.signature.subgoal.name)
        if subgoal not in subgoals:
            return self._predict(state, subgoal, subgoals, None)
        derived = self._solve_part(EFFECT, contract.effect_facts(state, subgoal, self.signature, observed))
        return self._predict(state, subgoal, subgoals, contract.effect_changes(derived, self.signature))

    def simulate_one_control(self, state: Iterable[Atom], subgoal: Atom, observed: Optional[Iterable[Atom]] = None) -> Prediction:
        """One query in one fresh ``clingo.Control``: the shared grounding's program with the
        query's input facts as facts, both parts grounded and solved at once (the leanest use of
        a fresh Control per query; a baseline for benchmarks, answering as :meth:`simulate_fresh`)."""
        q = Query(frozenset(state), subgoal, None if observed is None else frozenset(observed))
        pre, eff = self._fact_atoms(q)
        facts = encode.facts(self._external(_PRE, a) for a in _ordered(pre)) + encode.facts(self._external(_EFF, a) for a in _ordered(eff))
        symbols = asp.solve([("base", self._program + facts)], ["base"], origin=self.rules.path, shown=True, scripts=bool(self.rules.scripts))
        shown = [(sym.name, asp.symbol_to_atom(sym.arguments[-1])) for sym in symbols]
        subgoals = frozenset(a for tag, a in shown if tag == _PRE)
        if subgoal not in subgoals:
            return self._predict(q.state, subgoal, subgoals, None)
        return self._predict(q.state, subgoal, subgoals, contract.effect_changes([a for tag, a in shown if tag == _EFF], self.signature))

    def part_model(self, part: str, facts: Iterable[Atom]) -> list[Atom]:
        """Every atom true when ``part`` is grounded by name over ``facts`` (facts included)."""
        return self._solve_part(part, frozenset(facts))

    def _solve_part(self, part: str, facts: frozenset) -> list[Atom]:
        sources = [("base", encode.facts(_ordered(facts))), ("base", self._text)]
        return asp.solve_atoms(sources, ["base", part], origin=self.rules.path, scripts=bool(self.rules.scripts))

    # -- one grounding, many queries -----------------------------------------------------------
    def simulate(self, state: Iterable[Atom], subgoal: Atom, observed: Optional[Iterable[Atom]] = None) -> Prediction:
        """One query: a solve of the shared grounding, or a cached answer (see the module's notes)."""
        return self.simulate_batch([Query(frozenset(state), subgoal, None if observed is None else frozenset(observed))])[0]

    def simulate_batch(self, queries: Sequence[Query]) -> list[Prediction]:
        """Many queries; the same answers as :meth:`simulate` one by one, and as :meth:`simulate_fresh`."""
        if not self._multishot:
            return [self.simulate_fresh(q.state, q.subgoal, q.observed) for q in queries]
        if max(len(self._pre_answers), len(self._eff_answers)) + len(queries) > MAX_CACHE:
            self._pre_answers.clear()
            self._eff_answers.clear()
        out: list = [None] * len(queries)
        missing = []
        g = self._grounded
        # One pass, each query answered as soon as its facts are read (while they are in the CPU's
        # caches); those with facts outside the grounded universe wait for _cover.
        for i, q in enumerate(queries):
            facts = self._facts(q)
            if g is None or not (facts[2] <= g.universe[_PRE] and facts[3] <= g.universe[_EFF]):
                missing.append(i)
            else:
                out[i] = self._answer(q, *facts)
        if missing:
            grounded = self._cover([queries[i] for i in missing])
            for i in missing:
                q = queries[i]
                if grounded:
                    out[i] = self._answer(q, *self._facts(q))
                else:
                    t0 = time.process_time()
                    out[i] = self.simulate_fresh(q.state, q.subgoal, q.observed)
                    self._fresh_cost = 0.8 * self._fresh_cost + 0.2 * (time.process_time() - t0)
        return out

    def _answer(self, q: Query, state: frozenset, rest: frozenset, pre: frozenset, eff: frozenset) -> Prediction:
        """A query over the grounded universe: cached answers, or one solve."""
        g = self._grounded
        pre_key = g.live(_PRE, pre)
        subgoals = self._pre_answers.get(pre_key)
        if subgoals is None:
            subgoals = self._solve(pre_key, pre, None, None)
        if q.subgoal not in subgoals:
            return Prediction(q.subgoal, False, state, subgoals)
        eff_key = g.live(_EFF, eff)
        changes = self._eff_answers.get(eff_key)
        if changes is None:
            changes = self._solve(None, pre, eff_key, eff)
        added, deleted = changes
        nxt = (rest - deleted) | {q.subgoal} | (added - state)  # contract.next_state, changes computed once
        return Prediction(q.subgoal, True, nxt, subgoals, added - state, deleted & state)

    def _facts(self, q: Query) -> tuple:
        """(state, state without subgoal atoms, precondition input facts, effect input facts) of a
        query, the facts as text: the contract's part facts (:func:`hilp.logic.contract.part_facts`)
        of the predicates rule bodies read. What a state gives is computed once per state."""
        state = q.state if isinstance(q.state, frozenset) else frozenset(q.state)
        known = self._states.get(id(state))
        if known is None or known[0] is not state:
            if len(self._states) > MAX_STATES:
                self._states.clear()
            sub = self._sub
            current = [a for a in state if a.pred == sub]
            if len(current) != 1:
                contract.split_state(state, self.signature)  # raises the contract's error
            rest = state.difference(current)  # contract.split_state, by the name known here
            pre_in, eff_in = self._inputs[_PRE], self._inputs[_EFF]
            pre, eff = [], []
            for a in rest:
                if a.pred in pre_in:
                    pre.append(str(a))
                if a.pred in eff_in:
                    eff.append(str(a))
            # the state is held, so that its id is not reused while the entry lives
            known = self._states[id(state)] = (state, current[0].args[0], rest, frozenset(pre), frozenset(eff))
        _, here, rest, pre, eff = known
        if self._reads_cur_act:
            pre = pre | {f"{CUR_ACT}({here},{q.subgoal.args[0]})"}
        if q.observed is not None:
            eff = eff | self._observed_inputs(q.observed)
        return state, rest, pre, eff | {str(q.subgoal)}

    def _observed_inputs(self, observed) -> frozenset:
        """The properties of S' that effect rule bodies read, as text (the part adds those not in S)."""
        found = self._observed.get(id(observed))
        if found is None or found[0] is not observed:
            if len(self._observed) > MAX_STATES:
                self._observed.clear()
            eff_in = self._inputs[_EFF]
            found = self._observed[id(observed)] = (observed, frozenset([str(a) for a in observed if a.pred in eff_in and (a.pred, len(a.args)) in self._property_arity]))
        return found[1]

    def _fact_atoms(self, q: Query) -> tuple:
        """The input facts of :meth:`_facts` as atoms (for growing the grounding)."""
        current, rest = contract.split_state(q.state, self.signature)
        pre = [a for a in rest if a.pred in self._inputs[_PRE]]
        if self._reads_cur_act:
            pre.append(Atom(CUR_ACT, (current.args[0], q.subgoal.args[0])))
        eff = [a for a in rest if a.pred in self._inputs[_EFF]] + [q.subgoal]
        if q.observed is not None:
            eff += [a for a in q.observed if a.pred in self._inputs[_EFF] and (a.pred, len(a.args)) in self._property_arity]
        return pre, eff

    def _solve(self, pre_key, pre: frozenset, eff_key, eff) -> object:
        """Solve with these facts; cache the precondition's answer and, if asked, the effect's."""
        shown = self._grounded.solve({_PRE: pre} if eff is None else {_PRE: pre, _EFF: eff})
        assert shown is not None, "a stratified program has an answer set"
        if eff is None:
            subgoals = self._pre_answers[pre_key] = frozenset(a for tag, a in shown if tag == _PRE)
            return subgoals
        derived = [a for tag, a in shown if tag == _EFF]
        changes = self._eff_answers[eff_key] = contract.effect_changes(derived, self.signature)
        return changes

    def _cover(self, missing: Sequence[Query]) -> bool:
        """Ground again over a universe that covers these queries' facts, or leave them to a fresh
        Control (False).

        A new grounding is made when the fresh Controls spent since the last one would cost as
        much as it did (and always the first time); until then such queries are answered fresh
        (:meth:`simulate_fresh`), at the cost they always had. A stream of new states so pays at
        most about twice what it would pay fresh.
        """
        if self._grounded is not None and self._debt + len(missing) * self._fresh_cost < self._ground_cost:
            self._debt += len(missing) * self._fresh_cost
            self._pending.extend(missing)
            return False
        seen = {_PRE: set(self._universe[_PRE]), _EFF: set(self._universe[_EFF])}
        for q in itertools.chain(self._pending, missing):
            pre, eff = self._fact_atoms(q)
            seen[_PRE].update(pre)
            seen[_EFF].update(eff)
        t0 = time.process_time()
        universe = self._universe = self._closure(seen)
        inputs = {tag: {str(a): self._external(tag, a) for a in _ordered(universe[tag])} for tag in (_PRE, _EFF)}
        program = self._program + encode.externals(x for tag in (_PRE, _EFF) for x in inputs[tag].values())
        properties = frozenset(p.name for p in self.signature.properties)
        # anchor ground rules on the inputs true in fewest questions: cur_act, the subgoal and
        # events (a few per state) before properties (a world's map, all true at once)
        rank = lambda text: int(text.partition("(")[0] in properties)  # noqa: E731
        self._grounded = Grounded(program, inputs, origin=self.rules.path, scripts=bool(self.rules.scripts), rank=rank)
        if not self._grounded.exact_live:  # pragma: no cover - the contract's rules are normal rules
            raise AssertionError("a rule file grounded to rules other than normal rules")
        self._pre_answers.clear()  # rule numbers are this grounding's
        self._eff_answers.clear()
        self._ground_cost = time.process_time() - t0
        self._debt, self._pending = 0.0, []
        self.groundings += 1
        return True

    def _external(self, tag: str, a: Atom) -> Atom:
        if a.pred in self._heads[tag]:
            assert tag in _BRIDGED, "precondition inputs are never subgoal atoms"
            return Atom(_BRIDGED[tag], (_WORLD, a))
        return Atom(tag, (_WORLD, a))

    def _closure(self, seen: dict) -> dict:
        """The atoms seen, plus every atom of each part's dynamic input predicates (events, the
        subgoal, ``cur_act``) over the constants seen for their argument types: new combinations of
        known objects then need no new grounding. Properties stay as seen (they describe a world,
        and a world's properties are few of all their combinations)."""
        preds = {p.name: p for p in self.signature.predicates}
        preds[CUR_ACT] = self.signature.cur_act()
        by_type: dict = {}
        for a in itertools.chain(seen[_PRE], seen[_EFF]):
            p = preds.get(a.pred)
            if p is not None and p.arity == a.arity:
                for i, t in enumerate(a.args):
                    by_type.setdefault(p.arg_type(i), set()).add(t)
        out = {}
        for tag, atoms in seen.items():
            wanted = [preds[n] for n in sorted(self._inputs[tag]) if n in preds and preds[n].role != PROPERTY]
            size = sum(_product(len(by_type.get(p.arg_type(i), ())) for i in range(p.arity)) for p in wanted)
            extra = () if size > MAX_UNIVERSE else (a for p in wanted for a in _all_atoms(p, by_type))
            out[tag] = frozenset(itertools.chain(atoms, extra))
        return out

    def _predict(self, state: frozenset, subgoal: Atom, subgoals: frozenset, changes: Optional[tuple]) -> Prediction:
        if changes is None:
            return Prediction(subgoal, False, state, subgoals)
        added, deleted = changes
        _, rest = contract.split_state(state, self.signature)
        nxt = (rest - (deleted & rest)) | {subgoal} | (added - state)  # contract.next_state, changes computed once
        return Prediction(subgoal, True, nxt, subgoals, added - state, deleted & state)


def _product(sizes) -> int:
    n = 1
    for s in sizes:
        n *= s
    return n


def _all_atoms(p: Predicate, by_type: dict):
    domains = [sorted(by_type.get(p.arg_type(i), ()), key=str) for i in range(p.arity)]
    for args in itertools.product(*domains):
        yield Atom(p.name, tuple(args))

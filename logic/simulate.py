"""Simulation on the rule-file contract, backed by clingo.

:meth:`Simulator.simulate` grounds the rule file's parts by name over one transition's facts, as a
user would with clingo's API. :meth:`Simulator.simulate_batch` answers many queries from a single
grounding of the same rules rewritten over tagged worlds (:func:`hilp.logic.encode.tagged`); a test
holds the two equal. Facts go to clingo in text order, never in set order, so the programs, and
the order of the atoms :meth:`Simulator.part_model` returns, do not depend on the hash seed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

from . import asp, contract, encode
from .rulefile import EFFECT, PRECONDITION, RuleFile, render
from .signature import DEL, Signature
from .terms import Atom

_PRE, _EFF = "pre", "eff"
# c(K,A): a property set shared by many queries; lp(W,K) / le(W,K): query W's parts have set K.
_CHUNK, _PRE_LINK, _EFF_LINK = "c", "lp", "le"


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


class Simulator:
    """Predicts transitions from a rule file; construct once, query many times."""

    def __init__(self, rules: RuleFile, signature: Signature):
        self.rules = rules
        self.signature = signature
        self._text = render(rules)
        self._property_names = frozenset(p.name for p in signature.properties)
        # Facts of predicates no body mentions cannot change what a part derives: leave them out.
        self._pre_inputs = _body_predicates(rules.precondition)
        self._eff_inputs = _body_predicates(rules.effect) | {signature.subgoal.name}
        scripts = "".join(s + "\n" for s in rules.scripts)
        sub = signature.subgoal
        events = [encode.pattern(e.name, e.arity) for e in signature.events]
        self._batch_rules = (
            scripts
            + encode.tagged(rules.precondition, _PRE)
            + encode.tagged(rules.effect, _EFF)
            + encode.shared_chunk(_PRE, _PRE_LINK, _CHUNK)
            + encode.shared_chunk(_EFF, _EFF_LINK, _CHUNK)
            + encode.show_tagged(_PRE, [encode.pattern(sub.name, sub.arity)])
            + encode.show_tagged(_EFF, events + [Atom(DEL, (e,)) for e in events])
        )

    def simulate(self, state: Iterable[Atom], subgoal: Atom, observed: Optional[Iterable[Atom]] = None) -> Prediction:
        """One query, grounding ``precondition`` and then ``effect`` by name over its facts."""
        state = frozenset(state)
        pre_facts = contract.precondition_facts(state, subgoal, self.signature)
        pre_model = self._solve_part(PRECONDITION, pre_facts)
        subgoals = frozenset(a for a in pre_model if a.pred == self.signature.subgoal.name)
        eff_facts = contract.effect_facts(state, subgoal, self.signature, observed)
        derived = self._solve_part(EFFECT, eff_facts) if subgoal in subgoals else ()
        return self._predict(state, subgoal, subgoals, derived)

    def part_model(self, part: str, facts: Iterable[Atom]) -> list[Atom]:
        """Every atom true when ``part`` is grounded by name over ``facts`` (facts included)."""
        return self._solve_part(part, frozenset(facts))

    def _solve_part(self, part: str, facts: frozenset) -> list[Atom]:
        sources = [("base", encode.facts(_ordered(facts))), ("base", self._text)]
        return asp.solve_atoms(sources, ["base", part], origin=self.rules.path, scripts=bool(self.rules.scripts))

    def simulate_batch(self, queries: Sequence[Query]) -> list[Prediction]:
        """Many queries from one grounding; the same answers as :meth:`simulate` one by one.

        Queries that give both parts the same facts are answered once (logs repeat themselves).
        """
        if not queries:
            return []
        unique: dict[tuple, int] = {}
        slot = []
        for q in queries:
            common, pre_only, eff_only = contract.part_facts(q.state, q.subgoal, self.signature, q.observed)
            key = (
                frozenset(a for a in common if a.pred in self._pre_inputs) | pre_only,
                frozenset(a for a in common | eff_only if a.pred in self._eff_inputs) | {q.subgoal},
            )
            slot.append(unique.setdefault(key, len(unique)))
        chunks = [self._batch_rules]
        # Properties change little within an episode: each distinct property set is written once.
        property_sets: dict[frozenset, int] = {}
        for facts, i in unique.items():
            for tag, link, part_facts in ((_PRE, _PRE_LINK, facts[0]), (_EFF, _EFF_LINK, facts[1])):
                props = frozenset(a for a in part_facts if a.pred in self._property_names)
                k = property_sets.get(props)
                if k is None:
                    k = property_sets[props] = len(property_sets)
                    chunks.append(encode.tagged_facts(_CHUNK, k, _ordered(props), declare=False))
                chunks.append(f"{link}({i},{k}).\n")
                chunks.append(encode.tagged_facts(tag, i, _ordered(part_facts - props), declare=(tag == _PRE)))
        symbols = asp.solve([("base", "".join(chunks))], ["base"], origin=self.rules.path, shown=True, scripts=bool(self.rules.scripts))
        pre: list[set] = [set() for _ in unique]
        eff: list[list] = [[] for _ in unique]
        # One C call per symbol: its text "pre(W,atom)", split in Python; atoms parse from a cache.
        for sym in symbols:
            text = str(sym)
            tag, _, rest = text.partition("(")
            world, _, inner = rest[:-1].partition(",")
            if tag == _PRE:
                pre[int(world)].add(inner)
            else:
                eff[int(world)].append(inner)
        derived_sets: list = [None] * len(unique)
        out = []
        for q, i in zip(queries, slot):
            if derived_sets[i] is None:
                subgoals = frozenset(asp.parse_atom(t) for t in pre[i])
                derived_sets[i] = (subgoals, [asp.parse_atom(t) for t in eff[i]])
            subgoals, derived = derived_sets[i]
            out.append(self._predict(frozenset(q.state), q.subgoal, subgoals, derived if q.subgoal in subgoals else ()))
        return out

    def _predict(self, state: frozenset, subgoal: Atom, subgoals: frozenset, derived) -> Prediction:
        if subgoal not in subgoals:
            return Prediction(subgoal, False, state, subgoals)
        added, deleted = contract.effect_changes(derived, self.signature)
        nxt = contract.next_state(state, subgoal, derived, self.signature)
        return Prediction(subgoal, True, nxt, subgoals, added - state, deleted & state)


"""The rule-file contract as functions: which facts each part sees, and what the next state is.

``docs/rule-files.md`` defines the semantics; this module is its one implementation, used by the
simulator, the scorer and the learner alike.
"""

from __future__ import annotations

from typing import Iterable, Optional

from .errors import InputError
from .signature import CUR_ACT, DEL, EVENT, PROPERTY, SUBGOAL, Signature
from .terms import Atom, as_atom


def split_state(state: Iterable[Atom], signature: Signature) -> tuple[Atom, frozenset]:
    """(the state's one achieved subgoal atom, the state without its subgoal atoms)."""
    name = signature.subgoal.name
    subs, rest = [], []
    for a in state:
        (subs if a.pred == name else rest).append(a)
    if len(subs) != 1:
        found = "no" if not subs else f"{len(subs)}"
        raise InputError("<state>", f"the state holds {found} {signature.subgoal} atoms; it must hold exactly one")
    return subs[0], frozenset(rest)


def cur_act(state: Iterable[Atom], subgoal: Atom, signature: Signature) -> Atom:
    """``cur_act(X,Y)``: X the argument of the state's subgoal atom, Y that of the chosen subgoal."""
    current, _ = split_state(state, signature)
    return Atom(CUR_ACT, (current.args[0], subgoal.args[0]))


def part_facts(state: Iterable[Atom], subgoal: Atom, signature: Signature, observed: Optional[Iterable[Atom]] = None) -> tuple[frozenset, frozenset, frozenset]:
    """(facts both parts see, precondition-only facts, effect-only facts) of one transition.

    Both parts see S minus its subgoal atoms; the precondition part adds ``cur_act(X,Y)``; the
    effect part adds the properties of S' (``observed``; the properties known in S without one) and g.
    """
    current, rest = split_state(state, signature)
    pre_only = frozenset({Atom(CUR_ACT, (current.args[0], subgoal.args[0]))})
    seen = observed_properties(observed, signature) - rest if observed is not None else frozenset()
    return rest, pre_only, seen | {subgoal}


def precondition_facts(state: Iterable[Atom], subgoal: Atom, signature: Signature) -> frozenset:
    """S minus its subgoal atoms, plus ``cur_act(X,Y)``."""
    common, pre_only, _ = part_facts(state, subgoal, signature)
    return common | pre_only


def observed_properties(atoms: Iterable[Atom], signature: Signature) -> frozenset:
    return frozenset(a for a in atoms if signature.role_of(a) == PROPERTY)


def effect_facts(state: Iterable[Atom], subgoal: Atom, signature: Signature, observed: Optional[Iterable[Atom]] = None) -> frozenset:
    """S minus its subgoal atoms, plus the properties of S' (of S when there is no S'), plus g."""
    common, _, eff_only = part_facts(state, subgoal, signature, observed)
    return common | eff_only


def next_state(state: Iterable[Atom], subgoal: Atom, derived: Iterable[Atom], signature: Signature) -> frozenset:
    """(S − subgoal atoms − {e : del(e) derived}) ∪ {g} ∪ {derived event atoms not in S}."""
    state = frozenset(state)
    _, rest = split_state(state, signature)
    added, deleted = effect_changes(derived, signature)
    return (rest - (deleted & rest)) | {subgoal} | (added - state)


def effect_changes(derived: Iterable[Atom], signature: Signature) -> tuple[frozenset, frozenset]:
    """(derived event atoms, atoms e with ``del(e)`` derived where e is an event); the rest is ignored."""
    added, deleted = set(), set()
    for a in derived:
        if a.pred == DEL and a.arity == 1:
            inner = as_atom(a.args[0])
            if inner is not None and signature.role_of(inner) == EVENT:
                deleted.add(inner)
        elif signature.role_of(a) == EVENT:
            added.add(a)
    return frozenset(added), frozenset(deleted)


def dynamic_atoms(atoms: Iterable[Atom], signature: Signature) -> frozenset:
    """The atoms that transitions change: events and subgoals (what next-state accuracy compares)."""
    return frozenset(a for a in atoms if signature.role_of(a) in (EVENT, SUBGOAL))

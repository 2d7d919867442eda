"""One transition's prediction as a self-contained program that plain ``clingo`` answers.

hilp grounds a rule file's two parts apart (``docs/rule-files.md``). For ``python -m clingo
PROGRAM.lp``, which grounds only ``base``, :func:`export_program` writes both parts into one
program that keeps them apart by renaming heads: a precondition rule derives ``pre(G)`` for the
subgoal atom G it would derive, an effect rule ``add(E)`` (or ``del(E)``) for the event E. Then

- ``success`` holds iff ``pre(g)`` does, g the chosen subgoal;
- the effect part sees g only on success (``g :- success.``), besides the state's facts;
- ``next(A)`` lists the predicted next state: S on failure; on success the events of S not
  deleted, the derived events not in S, g, and the properties of S (the contract's S').

Its answer set shows ``success`` (or not) and ``next/1``. :mod:`hilp.commands.export` writes it.
"""

from __future__ import annotations

from typing import Iterable

from .contract import split_state
from .errors import InputError
from .rulefile import RuleFile
from .signature import CUR_ACT, DEL, EVENT, PROPERTY, Signature
from .terms import Atom, Clause, Literal, Var, sorted_atoms

SUCCESS = Atom("success")
RESERVED_NAMES = frozenset({"success", "pre", "add", "next", "in_state"})  # the export's own predicates


def _fact(a: Atom) -> str:
    return f"{a}.\n"


def _rule(head: Atom, *body) -> str:
    return f"{Clause(head, tuple(body))}\n"


def export_program(rules: RuleFile, signature: Signature, state: Iterable[Atom], subgoal: Atom, header: str = "") -> str:
    """The program of the module docstring for ``subgoal`` attempted in ``state``."""
    clash = sorted(RESERVED_NAMES & {p.name for p in signature.predicates})
    if clash:
        raise InputError(signature.path, f"the export's own predicates {', '.join(clash)} are names of this signature; rename them to export")
    state = frozenset(state)
    current, rest = split_state(state, signature)
    out = [f"% {line}\n" for line in header.splitlines()]
    out.append("% The state without its subgoal atom, and cur_act(X,Y): the facts both parts read.\n")
    out += [_fact(a) for a in sorted_atoms(rest)]
    out.append(_fact(Atom(CUR_ACT, (current.args[0], subgoal.args[0]))))
    out.append("\n% Precondition rules: a derived subgoal atom G is pre(G).\n")
    out += [_rule(Atom("pre", (c.head,)), *c.body) for c in rules.precondition]
    out.append(_rule(SUCCESS, Literal(Atom("pre", (subgoal,)))))
    out.append("\n% Effect rules, read on success: a derived event E is add(E), a delete stays del(E).\n")
    out.append(_rule(subgoal, Literal(SUCCESS)))
    for c in rules.effect:
        head = c.head if c.head.pred == DEL else Atom("add", (c.head,))
        out.append(_rule(head, *c.body))
    out.append("\n% The predicted next state.\n")
    for a in sorted_atoms(state):
        out.append(_rule(Atom("next", (a,)), Literal(SUCCESS, False)))
    events = [a for a in sorted_atoms(rest) if signature.role_of(a) == EVENT]
    for a in events:
        out.append(_fact(Atom("in_state", (a,))))
        out.append(_rule(Atom("next", (a,)), Literal(SUCCESS), Literal(Atom(DEL, (a,)), False)))
    for a in sorted_atoms(rest):
        if signature.role_of(a) == PROPERTY:
            out.append(_rule(Atom("next", (a,)), Literal(SUCCESS)))
    e = Var("E")
    out.append(_rule(Atom("next", (e,)), Literal(SUCCESS), Literal(Atom("add", (e,))), Literal(Atom("in_state", (e,)), False)))
    out.append(_rule(Atom("next", (subgoal,)), Literal(SUCCESS)))
    out.append("\n#show success/0.\n#show next/1.\n")
    return "".join(out)

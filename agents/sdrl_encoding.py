"""The ASP program of the ``sdrl`` baseline's planner, and its facts rendered from hilp values.

SDRL (Lyu et al. 2019) plans with clingo over an action description. Here, as in the paper's
comparison, the description holds no transition knowledge: the planner knows only the symbolic
transitions experienced so far (memorised, not generalised), each with the value the
meta-controller learned for it, plus the transitions not learned yet, each with an optimistic
value and an unknown outcome (a plan may end with one: that is how SDRL explores). A plan's
quality is the sum of its transitions' values; the plan-improvement loop asks for a plan better
than a given quality.

:data:`ENCODING` is the fixed program (inputs and outputs in its header comment); :func:`program`
adds the facts of one planning problem, rendered with :func:`hilp.logic.encode.facts`; the call
goes through :func:`hilp.logic.asp.solve`.
"""

from __future__ import annotations

from typing import Iterable, Optional

from hilp.logic import asp, encode
from hilp.logic.terms import Atom, Const

ENCODING = """\
% The sdrl baseline's planner: a plan over memorised symbolic transitions (Lyu et al. 2019,
% with the action description stripped of transition knowledge).
% input: init(S) the start state; goal(S) a state in which the task's goal holds;
%   trans(S,G,S2,V) subgoal G attempted in S led to S2, learned value V; untried(S,G,V) subgoal G
%   not learned from S yet, optimistic value V, outcome unknown; step(T) for T < H; horizon(H);
%   last_quality(Q), optional: the plan must be of higher quality than Q.
% output: take(T,S,G): at step T, in state S, attempt subgoal G.

% What may be attempted where, and at what value.
avail(S,G,V) :- trans(S,G,_,V).
avail(S,G,V) :- untried(S,G,V).

% One attempt per step until the plan is done: at the goal, or after an untried transition.
at(0,S) :- init(S).
done(T) :- at(T,S), goal(S).
done(T+1) :- take(T,S,G), untried(S,G,_).
done(T+1) :- done(T), step(T).
1 { take(T,S,G) : avail(S,G,_) } 1 :- at(T,S), step(T), not done(T).
at(T+1,S2) :- take(T,S,G), trans(S,G,S2,_).
:- horizon(H), not done(H).

% SDRL's plan-improvement loop: a plan better than the last one.
:- last_quality(Q), #sum { V,T : take(T,S,G), avail(S,G,V) } <= Q.

#show take/3.
"""


def _fact(pred: str, *args) -> Atom:
    return Atom(pred, tuple(a if isinstance(a, Atom) else Const(a) for a in args))


def program(init: int, goals: Iterable[int], trans: dict, untried: dict, horizon: int, last_quality: Optional[int] = None) -> str:
    """The facts of one planning problem: ``trans`` maps (S, G) to (S2, V), ``untried`` (S, G) to V."""
    atoms = [_fact("init", init), _fact("horizon", horizon)]
    atoms += [_fact("step", t) for t in range(horizon)]
    atoms += [_fact("goal", s) for s in sorted(goals)]
    atoms += [_fact("trans", s, g, s2, v) for (s, g), (s2, v) in sorted(trans.items(), key=lambda kv: (kv[0][0], str(kv[0][1])))]
    atoms += [_fact("untried", s, g, v) for (s, g), v in sorted(untried.items(), key=lambda kv: (kv[0][0], str(kv[0][1])))]
    if last_quality is not None:
        atoms.append(_fact("last_quality", last_quality))
    return encode.facts(atoms)


def solve(facts: str) -> Optional[list]:
    """The plan as ``[(S, G)]`` in step order, or None when no plan meets the constraints."""
    symbols = asp.solve([("base", ENCODING + facts)], ["base"], origin="<sdrl planner>", shown=True, none_if_unsat=True)
    if symbols is None:
        return None
    steps = sorted((s.arguments[0].number, s.arguments[1].number, asp.symbol_to_atom(s.arguments[2])) for s in symbols)
    return [(s, g) for _, s, g in steps]

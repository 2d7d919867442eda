"""Planning in the learned rules to direct the ``ilp`` agent's real episodes.

The rule model predicts, for any symbolic state and subgoal, whether the subgoal is achievable and
what the next state is (clingo over the ``.lp`` rules, :meth:`RuleModel.predict_many`). A
breadth-first search over those predictions from the current state — every property observed on
this map so far added, since properties are constant (Section 4.1) — gives the shortest subgoal
sequence, in the learned model, to every state the model thinks reachable. States are told apart
by their key in the high-level Q table (subgoal and events, the domain's ignored events left out),
so the search is over a few dozen abstract states.

:func:`direct` turns the search into the next subgoal to attempt:

1. **Toward the goal** when the model reaches a state in which the environment's goal atom holds:
   the first subgoal of the shortest such plan.
2. **Toward the frontier** otherwise: a *frontier object* is an object named by a known property
   (a room named by a corridor or a lock seen from a visited room) whose subgoal was reached in
   fewer than ``visits`` real transitions — more than once, so that a first lock opened is opened
   again and the learner sees the rule confirmed, not one example that an immature option's
   failures at the same lock outweigh. A candidate is a state s of the search and a frontier object F related to the
   object of s's subgoal by a known property (F is next to where the robot would be), where the
   pair (key of s, subgoal F) has had fewer than ``max_tries`` real attempts. A candidate the
   rules predict achievable comes first (a lock with its key in hand before the same lock
   without), then the least tried, the nearest among equals (an early failure may be the
   option's, not the world's, so every candidate gets its second try before any gets a third):
   its plan, then F itself — predicted achievable or not, which is how a first lock gets opened
   with the key in hand: the model plans the walk to the key and back to the lock. When every
   candidate has had its ``max_tries``, one the rules predict achievable is still taken (the
   least tried): it is the only way on, and giving it up leaves the agent nothing to learn from.
3. ``None`` when neither exists (the high level's own ε-greedy choice then decides).

Nothing here knows a domain: objects, properties and keys come from the signature and the state.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Callable, Optional

from hilp.logic.contract import observed_properties
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, Const
from hilp.logic.transitions import current_subgoal


@dataclass(frozen=True)
class Node:
    state: frozenset
    parent: Optional[str]  # key of the state it was reached from
    subgoal: Optional[Atom]  # the subgoal attempted there
    depth: int


def canonical(state: frozenset, ignore: frozenset) -> frozenset:
    """The state without the events the high level ignores (they change no prediction we use)."""
    return frozenset(a for a in state if a.pred not in ignore)


def search(start: frozenset, predict_many: Callable, offered: Callable, key: Callable, ignore: frozenset, skip: frozenset = frozenset(), max_nodes: int = 400) -> dict:
    """Breadth-first search over predicted successes: ``{key: Node}`` in the order found; pairs
    ``(state key, str(subgoal))`` in ``skip`` are left out (predicted, but failed just now)."""
    start = canonical(start, ignore)
    nodes = {key(start): Node(start, None, None, 0)}
    queue = deque([key(start)])
    while queue and len(nodes) < max_nodes:
        k = queue.popleft()
        node = nodes[k]
        subs = offered(node.state)
        for g, p in zip(subs, predict_many(node.state, subs)):
            if not p.success or (k, str(g)) in skip:
                continue
            s2 = canonical(p.next_state, ignore)
            k2 = key(s2)
            if k2 not in nodes:
                nodes[k2] = Node(s2, k, g, node.depth + 1)
                queue.append(k2)
    return nodes


def path_to(nodes: dict, k: str) -> list:
    """The subgoals from the search's start to the state with key ``k``."""
    steps = []
    while nodes[k].parent is not None:
        steps.append(nodes[k].subgoal)
        k = nodes[k].parent
    return steps[::-1]


def frontier_objects(known: frozenset, entered: dict, signature: Signature, offer: Callable, visits: int = 1) -> set:
    """Subgoals the domain offers over objects named by a known property (``offer(state, known)``,
    the domain's :meth:`~hilp.agents.domain.Domain.subgoals`), reached fewer than ``visits`` times."""
    return {g for g in offer(frozenset(), observed_properties(known, signature)) if entered.get(str(g), 0) < visits}


def related(known: frozenset, a: Atom, b: Atom) -> bool:
    """Some known property names the objects of both subgoal atoms (e.g. a corridor between them)."""
    xa = {t for t in a.args if isinstance(t, Const)}
    xb = {t for t in b.args if isinstance(t, Const)}
    return any(xa & set(p.args) and xb & set(p.args) for p in known)


def direct(start: frozenset, goal: frozenset, nodes: dict, known: frozenset, entered: dict, tries: dict, signature: Signature, offer: Callable, max_tries: int = 6, visits: int = 1, target: Optional[tuple] = None,
           predict: Optional[Callable] = None) -> tuple:
    """(next subgoal, why, frontier target) — toward the goal, toward the frontier, or (None, "none", None).

    A frontier subgoal is a candidate from a search state only where the domain offers it in that
    state (``offer(state, known)``): MiniGrid offers no trial toward the object in hand.
    ``target`` is the frontier pair (state key, subgoal) chosen earlier in the episode: it is kept
    while the model still reaches its state, so the walk does not flip between equally good
    frontiers as the search's start moves."""
    for k, node in nodes.items():
        if goal <= node.state:
            steps = path_to(nodes, k)
            if steps:
                return steps[0], "goal", None
    if target is not None and target[0] in nodes:
        k, f = target
        steps = path_to(nodes, k)
        return (steps[0] if steps else f), "frontier", (None if not steps else target)
    frontier = frontier_objects(known, entered, signature, offer, visits)
    if not frontier:
        return None, "none", None
    props = observed_properties(known, signature)
    candidates = []  # (state key, frontier subgoal, tries), breadth-first: nearest first
    for k, node in nodes.items():
        here = current_subgoal(node.state, signature)
        near = [f for f in sorted(frontier, key=str) if f != here and related(props, here, f)]
        if near:
            runnable = set(offer(node.state, props))  # what the domain can run from that state (not an object in hand, say)
            candidates += [(k, f, tries.get((k, str(f)), 0)) for f in near if f in runnable]
    if not candidates:
        return None, "none", None
    expected = set()
    if predict is not None:
        by_state: dict = {}
        for k, f, _ in candidates:
            by_state.setdefault(k, []).append(f)
        for k, fs in by_state.items():
            expected |= {(k, str(f)) for f, p in zip(fs, predict(nodes[k].state, fs)) if p.success}
    fresh = [((k, str(f)) not in expected, n, i, k, f) for i, (k, f, n) in enumerate(candidates) if n < max_tries]  # predicted achievable first, least tried, nearest
    if fresh:
        _, _, _, k, f = min(fresh, key=lambda c: c[:3])
    else:  # every candidate had its tries: keep at one the rules call achievable, the only way on
        left = [(n, i, k, f) for i, (k, f, n) in enumerate(candidates) if (k, str(f)) in expected]
        if not left:
            return None, "none", None
        _, _, k, f = min(left, key=lambda c: c[:2])
    steps = path_to(nodes, k)
    return (steps[0] if steps else f), "frontier", ((k, f) if steps else None)

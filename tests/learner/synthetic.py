"""Synthetic transition logs for learner tests and benchmarks: random worlds, known rules.

Each generator draws random symbolic worlds and runs episodes whose dynamics are written here in
Python, independently of the rule files; the tests hold each generator equal to its reference rule
file (``hilp check`` scores 1.0 on noise-free logs), so "recover the rules that produced the data"
is an honest test. ``noise`` records that fraction of would-be successful transitions as failures
(the robot stays where it is), as ``hilp record --noise`` does.
"""

from __future__ import annotations

import random
from pathlib import Path

from hilp.logic.terms import Atom, Clause, Literal, Var, atom
from hilp.logic.transitions import Transition

DATA = Path(__file__).resolve().parent / "data"
COLOURS = ("red", "green", "blue", "yellow")


# -- room: random graphs of rooms with coloured locks and keys ---------------------------------------
def room_world(rng: random.Random) -> dict:
    n = rng.randint(5, 9)
    rooms = list(range(1, n + 1))
    edges = {}
    for r in rooms[1:]:  # a random spanning tree, then a few extra edges
        edges[tuple(sorted((r, rng.randint(1, r - 1))))] = None
    for _ in range(rng.randint(0, n // 2)):
        a, b = rng.sample(rooms, 2)
        edges.setdefault(tuple(sorted((a, b))), None)
    for e in edges:
        edges[e] = rng.choice(COLOURS) if rng.random() < 0.4 else None
    keys = {r: rng.choice(COLOURS) for r in rooms if rng.random() < 0.4}
    return {"rooms": rooms, "edges": edges, "keys": keys}


def _room_observed(world: dict, visited: set) -> set:
    out = set()
    for (a, b), colour in world["edges"].items():
        if a in visited or b in visited:
            if colour is None:
                out |= {atom("connect", a, b), atom("connect", b, a)}
            else:
                out |= {atom("lock", a, b, colour), atom("lock", b, a, colour)}
    for r, colour in world["keys"].items():
        if r in visited:
            out.add(atom("room_has_key_color", r, colour))
    return out


def _room_state(world: dict, room: int, visited: set, key) -> frozenset:
    s = {atom("reach_room", room)} | {atom("visited", v) for v in visited} | _room_observed(world, visited)
    if key:
        s.add(atom("has_key_color", key))
    return frozenset(s)


def room_log(n: int, seed: int = 0, noise: float = 0.0, steps: int = 20) -> list[Transition]:
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        world = room_world(rng)
        room, visited, key = 1, {1}, None
        for _ in range(steps):
            near = sorted({b for a, b in world["edges"] if a == room} | {a for a, b in world["edges"] if b == room})
            target = rng.choice(near) if rng.random() < 0.8 else rng.choice(world["rooms"])
            edge = tuple(sorted((room, target)))
            ok = edge in world["edges"] and (world["edges"][edge] is None or world["edges"][edge] == key)
            if ok and rng.random() < noise:
                ok = False
            before = _room_state(world, room, visited, key)
            if ok:
                room = target
                visited = visited | {room}
                key = world["keys"].get(room, key)
            after = _room_state(world, room, visited, key)
            out.append(Transition(before, atom("reach_room", target), after, ok, episode=episode, env="room:synthetic"))
            if len(out) == n:
                break
        episode += 1
    return out


# -- robot navigation: coloured circles, reachability, colour-order constraints ---------------------
NAV_COLOURS = ("red", "yellow", "grey", "black", "green", "blue")
NEEDS = {"yellow": "red", "black": "grey"}


def nav_clause(*body: str) -> Clause:
    """``achieve_obj(Y) :- cur_act(X,Y), <body>.`` with body atoms over X and Y (``"is_red(X)"``)."""
    from hilp.logic.asp import parse_atom

    X, Y = Var("X"), Var("Y")
    atoms = [Atom("cur_act", (X, Y))]
    for text in body:
        a = parse_atom(text.replace("X", "x").replace("Y", "y"))
        atoms.append(Atom(a.pred, tuple({"x": X, "y": Y}.get(str(t), t) for t in a.args)))
    return Clause(Atom("achieve_obj", (Y,)), tuple(Literal(a) for a in atoms))


def nav_log(n: int, seed: int = 0, noise: float = 0.0, steps: int = 10) -> list[Transition]:
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        objs = list(range(1, rng.randint(4, 7) + 1))
        colour = {o: rng.choice(NAV_COLOURS) for o in objs}
        places = ["start"] + objs
        reach = {(a, b) for a in places for b in objs if a != b and rng.random() < 0.6}
        props = {atom(f"is_{c}", o) for o, c in colour.items()} | {atom("connect", a, b) for a, b in reach}
        at, seen = "start", set()
        for _ in range(steps):
            target = rng.choice(objs)
            c = colour[target]
            ok = (at, target) in reach and (c not in NEEDS or NEEDS[c] in seen)
            if ok and rng.random() < noise:
                ok = False
            before = frozenset(props | {atom("achieve_obj", at)} | {atom(f"visited_{v}") for v in seen})
            if ok:
                at = target
                seen = seen | {c}
            after = frozenset(props | {atom("achieve_obj", at)} | {atom(f"visited_{v}") for v in seen})
            out.append(Transition(before, atom("achieve_obj", target), after, ok, episode=episode, env="robot_nav:synthetic"))
            if len(out) == n:
                break
        episode += 1
    return out


# -- chain: a precondition of five body literals -----------------------------------------------------
def chain_log(n: int, seed: int = 0, noise: float = 0.0, steps: int = 12) -> list[Transition]:
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        nodes = list(range(1, rng.randint(5, 8) + 1))
        link = {(a, b) for a in nodes for b in nodes if a != b and rng.random() < 0.5}
        tall = {a for a in nodes if rng.random() < 0.6}
        near = {(a, b) for a in nodes for b in nodes if rng.random() < 0.25}
        lit = {a for a in nodes if rng.random() < 0.4}
        props = (
            {atom("link", a, b) for a, b in link}
            | {atom("tall", a) for a in tall}
            | {atom("near", a, b) for a, b in near}
            | {atom("lit", a) for a in lit}
        )
        at, seen = nodes[0], {nodes[0]}
        for _ in range(steps):
            target = rng.choice(nodes)
            ok = (at, target) in link and target in tall and any((target, z) in near and z in lit for z in nodes)
            if ok and rng.random() < noise:
                ok = False
            before = frozenset(props | {atom("at", at)} | {atom("seen", s) for s in seen})
            if ok:
                at = target
                seen = seen | {target}
            after = frozenset(props | {atom("at", at)} | {atom("seen", s) for s in seen})
            out.append(Transition(before, atom("at", target), after, ok, episode=episode, env="chain:synthetic"))
            if len(out) == n:
                break
        episode += 1
    return out


# -- hold: a precondition that asks for two held items at once (one event predicate used twice) ----
def hold_log(n: int, seed: int = 0, noise: float = 0.0, steps: int = 12) -> list[Transition]:
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        boxes = list(range(1, rng.randint(4, 7) + 1))
        items = [f"i{k}" for k in range(1, rng.randint(3, 6) + 1)]
        need_a = {b: rng.choice(items) for b in boxes}
        need_b = {b: rng.choice(items) for b in boxes}
        inside = {b: rng.choice(items) for b in boxes if rng.random() < 0.6}
        props = (
            {atom("needs_a", b, i) for b, i in need_a.items()}
            | {atom("needs_b", b, i) for b, i in need_b.items()}
            | {atom("contains", b, i) for b, i in inside.items()}
        )
        at, held, opened = boxes[0], set(rng.sample(items, rng.randint(1, 2))), {boxes[0]}
        for _ in range(steps):
            target = rng.choice(boxes)
            ok = need_a[target] in held and need_b[target] in held
            if ok and rng.random() < noise:
                ok = False
            before = frozenset(props | {atom("open_box", at)} | {atom("holds", i) for i in held} | {atom("opened", b) for b in opened})
            if ok:
                at = target
                opened = opened | {target}
                if target in inside:
                    held = held | {inside[target]}
            after = frozenset(props | {atom("open_box", at)} | {atom("holds", i) for i in held} | {atom("opened", b) for b in opened})
            out.append(Transition(before, atom("open_box", target), after, ok, episode=episode, env="hold:synthetic"))
            if len(out) == n:
                break
        episode += 1
    return out


# -- random target programs: a signature, fixed effects, random worlds, logs run by the simulator ----
RANDOM_SIGNATURE = """\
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
# effects beside a drawn precondition: an add rule and a delete rule with `!=`
RANDOM_EFFECTS = """\
e(X) :- go(X).
f(C) :- go(X), s(X,C).
del(f(D)) :- go(X), s(X,C), f(D), D != C.
"""
RANDOM_PREDICATES = (("p", 2), ("q", 2), ("r", 1), ("e", 1))  # what a drawn precondition's body may use


def random_world(rng: random.Random) -> tuple[list, frozenset]:
    objs = list(range(1, rng.randint(4, 6) + 1))
    props = {atom("p", a, b) for a in objs for b in objs if rng.random() < 0.35}
    props |= {atom("q", a, b) for a in objs for b in objs if rng.random() < 0.35}
    props |= {atom("r", a) for a in objs if rng.random() < 0.5}
    props |= {atom("s", a, rng.choice(("c1", "c2", "c3"))) for a in objs if rng.random() < 0.5}
    return objs, frozenset(props)


def random_log(rules, sig, n: int, seed: int, noise: float = 0.0, steps: int = 10) -> list[Transition]:
    """Episodes on random worlds (RANDOM_SIGNATURE) run with ``rules`` by the simulator: the
    dynamics are the rule file's own, so any drawn program is the log's reference."""
    from hilp.logic.simulate import Simulator

    sim = Simulator(rules, sig)
    rng = random.Random(seed)
    out: list[Transition] = []
    episode = 0
    while len(out) < n:
        objs, props = random_world(rng)
        at = objs[0]
        events = {atom("e", at)} | {atom("e", o) for o in objs[1:] if rng.random() < 0.3}
        if rng.random() < 0.5:
            events.add(atom("f", rng.choice(("c1", "c2", "c3"))))
        state = frozenset(props | events | {atom("go", at)})
        for _ in range(steps):
            target = atom("go", rng.choice(objs))
            prediction = sim.simulate(state, target)
            ok = prediction.success and not (noise and rng.random() < noise)
            after = prediction.next_state if ok else state
            out.append(Transition(state, target, after, ok, episode=episode, env="random:synthetic"))
            state = after
            if len(out) == n:
                break
        episode += 1
    return out

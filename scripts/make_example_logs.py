"""Writes the small example logs shipped in the rules folders of hilp's domains (``example.jsonl``).

Each comes from a tiny hand-made symbolic world, written here independently of the rule files, so
that `hilp check rules/<domain>/reference.lp rules/<domain>/example.jsonl` tests the rules against
something they did not produce. Logs recorded from the environments (`hilp record`) are larger.

    .venv/bin/python scripts/make_example_logs.py
"""

from __future__ import annotations

import random

from hilp.agents.domain import domain_class
from hilp.logic.terms import atom
from hilp.logic.transitions import Transition, write_log

# Room: 2x3 rooms.  1 - 2 =R= 3        corridors: 1-2, 1-4, 5-6, 3-6; locks: 2-3 red, 4-5 green
#                   |         |        keys: green in 2, red in 5, blue in 6; the target is 3
#                   4 =G= 5 - 6        (locks get tried with the wrong key or none, and keys are
#                                      swapped both beside and away from a lock of their colour)
CORRIDORS = {(1, 2), (1, 4), (5, 6), (3, 6)}
LOCKS = {(2, 3): "red", (4, 5): "green"}
KEYS = {2: "green", 5: "red", 6: "blue"}
TARGET = 3


def room_observed(visited: set) -> set:
    out = set()
    for (a, b) in CORRIDORS:
        if a in visited or b in visited:
            out |= {atom("connect", a, b), atom("connect", b, a)}
    for (a, b), c in LOCKS.items():
        if a in visited or b in visited:
            out |= {atom("lock", a, b, c), atom("lock", b, a, c)}
    for r, c in KEYS.items():
        if r in visited:
            out.add(atom("room_has_key_color", r, c))
    return out


def room_state(room: int, visited: set, key) -> frozenset:
    s = {atom("reach_room", room)} | {atom("visited", v) for v in visited} | room_observed(visited)
    if key:
        s.add(atom("has_key_color", key))
    return frozenset(s)


def room_log(seed: int = 0, episodes: int = 10, steps: int = 20) -> list:
    rng = random.Random(seed)
    out = []
    for ep in range(episodes):
        room, visited, key = 1, {1}, KEYS.get(1)  # a key in the start room is held from the start
        for _ in range(steps):
            near = [b for (a, b) in CORRIDORS | set(LOCKS) if a == room] + [a for (a, b) in CORRIDORS | set(LOCKS) if b == room]
            target = rng.choice(sorted(near)) if rng.random() < 0.7 else rng.randint(1, 6)
            pair = tuple(sorted((room, target)))
            ok = pair in CORRIDORS or (pair in LOCKS and LOCKS[pair] == key)
            before = room_state(room, visited, key)
            if ok:
                room = target
                visited = visited | {room}
                key = KEYS.get(room, key)
            after = room_state(room, visited, key)
            out.append(Transition(before, atom("reach_room", target), after, ok, episode=ep, env="room:example"))
            if room == TARGET:
                break
    return out


# Robot navigation: each episode draws five circles' colours (all four present) and which pairs are
# within reach; start is an object of its own. Yellow counts only after red, black after grey.
PALETTE = ("red", "yellow", "grey", "black")
NEEDS = {"yellow": "red", "black": "grey"}


def nav_state(at, visited: set, colours: dict, reach: set) -> frozenset:
    s = {atom("achieve_obj", at)} | {atom(f"is_{c}", o) for o, c in colours.items()}
    s |= {atom("connect", a, b) for a, b in reach}
    s |= {atom(f"visited_{c}") for c in visited}
    return frozenset(s)


def nav_log(seed: int = 0, episodes: int = 14, steps: int = 10) -> list:
    rng = random.Random(seed)
    out = []
    for ep in range(episodes):
        colours = dict(zip(range(1, 6), rng.sample(PALETTE, 4) + [rng.choice(PALETTE)]))
        places = ["start", *colours]
        reach = {(a, b) for a in places for b in colours if a != b and rng.random() < 0.7}
        at, visited = "start", set()
        for _ in range(steps):
            target = rng.randint(1, 5)
            colour = colours[target]
            ok = (at, target) in reach and (colour not in NEEDS or NEEDS[colour] in visited)
            before = nav_state(at, visited, colours, reach)
            if ok:
                at, visited = target, visited | {colour}
            out.append(Transition(before, atom("achieve_obj", target), nav_state(at, visited, colours, reach), ok, episode=ep, env="robot_nav:example"))
            if len(visited) == 4:
                break
    return out


EXAMPLES = {"room": room_log, "robot_nav": nav_log}  # domain name -> its hand-made example world

if __name__ == "__main__":
    for name, make_log in EXAMPLES.items():
        log = make_log()
        n = write_log(domain_class(name).rules_dir() / "example.jsonl", log)
        print(f"{name}: {n} transitions, {sum(t.success for t in log)} successes")

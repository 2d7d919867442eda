"""What hilp.logic computes does not depend on Python's hash seed (set iteration order of atoms)."""

import json
import os
import random
import subprocess
import sys

from hilp.logic import contract
from hilp.logic.grounding import ground_clauses
from hilp.logic.plan import offered_subgoals, plan
from hilp.logic.resources import shipped
from hilp.logic.terms import Atom, Const
from hilp.logic.transitions import read_log

# Every output of the logic layer whose order could follow a set's: the grounding's vocabulary and
# indices, the atoms of a part's model, batched predictions, a plan and an explanation.
PROBE = """
import json
from hilp.logic.asp import parse_atom
from hilp.logic.contract import precondition_facts
from hilp.logic.explain import describe, explain
from hilp.logic.grounding import ground_clauses
from hilp.logic.plan import offered_subgoals, plan
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Query, Simulator
from hilp.logic.transitions import read_log

sig = Signature.from_file(shipped("room", "signature.lp"))
sim = Simulator(load_rules(shipped("room", "reference.lp"), sig), sig)
log = read_log(shipped("room", "example.jsonl"), sig)[:40]
pre = [precondition_facts(t.state, t.subgoal, sig) for t in log]
g = ground_clauses(list(sim.rules.precondition), pre)
last = log[-1].next_state
goal = parse_atom("reach_room(1)")
found = plan(sim.rules, sig, last, [goal], horizon=6)
print(json.dumps({
    "hash": hash("reach_room"),
    "atoms": [str(a) for a in g.atoms],
    "facts": [f.tolist() for f in g.facts],
    "heads": [c.head.tolist() for c in g.clauses],
    "part_model": [[str(a) for a in sim.part_model("precondition", f)] for f in pre[:10]],
    "batch": [sorted(map(str, p.next_state)) for p in sim.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in log])],
    "offered": [str(a) for a in offered_subgoals(last, sig)],
    "plan": None if found is None else [str(s) for s in found.steps],
    "explain": describe(explain(sim, last, goal), goal, sig),
}))
"""


def _probe(seeds):
    env = {s: dict(os.environ, PYTHONHASHSEED=s) for s in seeds}
    procs = {s: subprocess.Popen([sys.executable, "-c", PROBE], env=env[s], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for s in seeds}
    out = {}
    for s, p in procs.items():
        stdout, stderr = p.communicate(timeout=120)
        assert p.returncode == 0, stderr
        out[s] = json.loads(stdout)
    return out


def test_logic_outputs_are_the_same_under_two_hash_seeds():
    one, two = _probe(["1", "2"]).values()
    assert one.pop("hash") != two.pop("hash")  # the two processes really iterate sets differently
    assert one == two


def test_grounding_does_not_depend_on_the_order_of_a_worlds_facts(room_sim):
    log = read_log(shipped("room", "example.jsonl"), room_sim.signature)[:20]
    worlds = [sorted(contract.precondition_facts(t.state, t.subgoal, room_sim.signature), key=str) for t in log]
    shuffled = [random.Random(i).sample(w, len(w)) for i, w in enumerate(worlds)]
    a = ground_clauses(list(room_sim.rules.precondition), worlds)
    b = ground_clauses(list(room_sim.rules.precondition), shuffled)
    assert a.atoms == b.atoms
    assert [f.tolist() for f in a.facts] == [f.tolist() for f in b.facts]
    assert [(c.world.tolist(), c.head.tolist(), c.body.tolist()) for c in a.clauses] == [(c.world.tolist(), c.head.tolist(), c.body.tolist()) for c in b.clauses]


def test_a_name_is_offered_before_the_string_of_the_same_text(room_sig):
    here = Atom("reach_room", (Const(1),))
    state = frozenset({here, Atom("connect", (Const(1), Const("a", string=True))), Atom("connect", (Const(1), Const("a")))})
    assert [str(a) for a in offered_subgoals(state, room_sig)] == ["reach_room(1)", "reach_room(a)", 'reach_room("a")']


def test_a_plan_does_not_depend_on_the_order_of_its_goal(nav_sim):
    places = ["start", 1, 2, 3, 4]
    state = frozenset(
        {Atom("achieve_obj", (Const("start"),))}
        | {Atom(f"is_{c}", (Const(i),)) for i, c in enumerate(["red", "yellow", "grey", "black"], 1)}
        | {Atom("connect", (Const(a), Const(b))) for a in places for b in places[1:] if a != b}
    )
    goal = [Atom("visited_yellow"), Atom("visited_black"), Atom("visited_red")]
    plans = {tuple(plan(nav_sim.rules, nav_sim.signature, state, g).steps) for g in (goal, goal[::-1], frozenset(goal))}
    assert len(plans) == 1 and len(next(iter(plans))) == 4

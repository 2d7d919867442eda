"""hilp export: plain clingo, on the exported program, predicts what hilp's simulator predicts."""

import subprocess
import sys

import clingo
import pytest

from hilp.logic.asp import parse_atom
from hilp.logic.contract import dynamic_atoms
from hilp.logic.export import export_program
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator
from hilp.logic.transitions import read_log


def clingo_answer(program: str) -> tuple:
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program)
    ctl.ground([("base", [])])
    shown = []
    ctl.solve(on_model=lambda m: shown.extend(str(s) for s in m.symbols(shown=True)))
    return "success" in shown, frozenset(parse_atom(s[5:-1]) for s in shown if s.startswith("next("))


@pytest.mark.parametrize("domain", ["room", "robot_nav"])
def test_exported_program_answers_as_the_simulator_on_every_example_transition(domain):
    sig = Signature.from_file(shipped(domain, "signature.lp"))
    rules = load_rules(shipped(domain, "reference.lp"), sig)
    sim = Simulator(rules, sig)
    distinct = {(t.state, t.subgoal): t for t in read_log(shipped(domain, "example.jsonl"), sig)}
    assert len(distinct) > 20
    for state, subgoal in distinct:
        p = sim.simulate(state, subgoal)
        success, nxt = clingo_answer(export_program(rules, sig, state, subgoal))
        assert success == p.success
        assert dynamic_atoms(nxt, sig) == dynamic_atoms(p.next_state, sig)


def test_clingo_cli_prints_the_prediction(cli, tmp_path):
    out = tmp_path / "one.lp"
    ref = str(shipped("room", "reference.lp"))
    state = "reach_room(1). visited(1). connect(1,2). connect(2,1). has_key_color(green). room_has_key_color(2,red)."
    rc, _, err = cli("export", ref, "--state", state, "--subgoal", "reach_room(2)", "-o", str(out))
    assert rc == 0, err
    done = subprocess.run([sys.executable, "-m", "clingo", str(out)], capture_output=True, text=True)
    answer = done.stdout.split("Answer: 1")[1].splitlines()[1].split()
    assert "success" in answer and "next(has_key_color(red))" in answer and "next(has_key_color(green))" not in answer
    assert "next(visited(2))" in answer and "next(reach_room(2))" in answer and "next(reach_room(1))" not in answer
    rc, _, _ = cli("export", ref, "--state", "reach_room(1). lock(1,3,red). lock(3,1,red).", "--subgoal", "reach_room(3)", "-o", str(out))
    done = subprocess.run([sys.executable, "-m", "clingo", str(out)], capture_output=True, text=True)
    answer = done.stdout.split("Answer: 1")[1].splitlines()[1].split()
    assert "success" not in answer and "next(reach_room(1))" in answer

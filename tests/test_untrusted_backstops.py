"""The backstops behind the static bounds: a grounding that passes every static check but runs too
long or too large ends in one error line and exit 2 (issue 15, part 2). They bound the whole
process, so these tests run hilp as a process of its own."""

import subprocess
import sys

from hilp.logic.resources import shipped

SIG = str(shipped("room", "signature.lp"))
# Four independent connect/2 literals: a cross product of 64**4 instantiations (no function term,
# nothing recursive), which the static checks let through once rule_vars is raised.
CROSS = "#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\nvisited(X) :- reach_room(X), connect(A,B), connect(C,D), connect(E,F), connect(G,H).\n"
STATE = " ".join(f"connect({i},{j})." for i in range(1, 9) for j in range(1, 9)) + " reach_room(1)."


def hilp(*argv):
    return subprocess.run([sys.executable, "-m", "hilp", *argv], capture_output=True, text=True, timeout=60)


def test_a_grounding_past_the_time_limit_stops_with_one_line(tmp_path):
    rules = tmp_path / "cross.lp"
    rules.write_text(CROSS)
    r = hilp("simulate", str(rules), "--signature", SIG, "--state", STATE, "--subgoal", "reach_room(2)", "--limit", "rule_vars=9", "--limit", "seconds=1")
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == "hilp simulate: error: stopped after 1 s, the limit seconds=1 (raise it with --limit seconds=N)\n"


def test_running_out_of_the_memory_limit_is_one_line():
    r = hilp("check", str(shipped("room", "reference.lp")), str(shipped("room", "example.jsonl")), "--limit", "memory_mb=30")
    assert r.returncode == 2
    assert r.stderr == "hilp check: error: out of memory (the limit memory_mb=30; raise it with --limit memory_mb=N)\n"


def test_the_default_rule_size_refuses_the_cross_product(tmp_path):
    rules = tmp_path / "cross.lp"
    rules.write_text(CROSS)
    r = hilp("simulate", str(rules), "--signature", SIG, "--state", STATE, "--subgoal", "reach_room(2)")
    assert r.returncode == 2 and "the number of variables of this rule is 9, over the limit rule_vars=8" in r.stderr

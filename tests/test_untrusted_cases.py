"""The hostile inputs of issue 15, each through the command line: one error line and exit 2 (or a
documented warning), never a traceback, never a file read that was not named."""

import json
import logging

import pytest

from hilp.logic.resources import shipped

REF = str(shipped("room", "reference.lp"))
SIG = str(shipped("room", "signature.lp"))
LOG = str(shipped("room", "example.jsonl"))
PRE = "#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n"
STATE = "reach_room(1). connect(1,2). connect(2,1)."


def bad(cli, *argv):
    rc, out, err = cli(*argv)
    assert rc == 2, (out, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    return err.strip()


def write(tmp_path, name, data):
    path = tmp_path / name
    (path.write_bytes if isinstance(data, bytes) else path.write_text)(data)
    return str(path)


@pytest.fixture
def other(tmp_path):
    return write(tmp_path, "other.lp", "#program effect.\nhas_key_color(red) :- reach_room(X).\n")


@pytest.mark.parametrize("how", ["nested comments", "stdin"])
def test_include_never_merges_or_blocks(cli, tmp_path, other, how):
    target = other if how == "nested comments" else "/dev/stdin"
    rules = write(tmp_path, "inc.lp", PRE + f'%* %* *% *% #include "{target}".\n')
    for argv in (["check", rules, LOG, "--signature", SIG], ["simulate", rules, "--signature", SIG, "--state", STATE, "--subgoal", "reach_room(2)"]):
        assert "inc.lp:3:13: #include is refused" in bad(cli, *argv)


def test_include_in_state_facts_is_refused(cli, tmp_path, other):
    facts = write(tmp_path, "s.lp", f'reach_room(1).\n%* %* *% *% #include "{other}".\n')
    assert "s.lp:2:13: #include is refused" in bad(cli, "simulate", REF, "--state", f"@{facts}", "--subgoal", "reach_room(2)")


@pytest.mark.parametrize("command", ["check", "simulate", "plan", "explain"])
def test_a_recursive_function_term_is_refused_before_grounding(cli, tmp_path, command):
    rules = write(tmp_path, "r.lp", PRE + "#program effect.\nvisited(f(X)) :- visited(X).\n")
    argv = {
        "check": ["check", rules, LOG],
        "simulate": ["simulate", rules, "--state", STATE + " visited(1).", "--subgoal", "reach_room(2)"],
        "plan": ["plan", rules, "--state", STATE, "--goal", "reach_room(2)"],
        "explain": ["explain", rules, "--state", STATE, "--subgoal", "reach_room(2)"],
    }[command]
    assert "r.lp:4: the function term f(X)" in bad(cli, *argv, "--signature", SIG)


def test_a_search_too_large_is_refused_before_learning(cli, tmp_path):
    sig = write(tmp_path, "sig.lp", open(SIG).read().replace("max_body(4).", "max_body(8).").replace("max_vars(4).", "max_vars(8)."))
    err = bad(cli, "induce", LOG, "--signature", sig, "-o", str(tmp_path / "o.lp"), "--quiet")
    assert "max_body is 8, over the limit max_body=6 (raise it with --limit max_body=8)" in err
    assert not (tmp_path / "o.lp").exists()


def test_numbers_past_32_bits_are_refused_not_wrapped(cli, tmp_path):
    err = bad(cli, "simulate", REF, "--state", "reach_room(1). connect(1,4294967298).", "--subgoal", "reach_room(2)")
    assert "--state:1:26: the number 4294967298 is outside clingo's range" in err
    line = json.dumps({"state": ["reach_room(1)", "connect(1,4294967298)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(1)", "connect(1,4294967298)"], "success": False})
    assert "log.jsonl:1: in atom 'connect(1,4294967298)': the number" in bad(cli, "check", REF, write(tmp_path, "log.jsonl", line + "\n"))


@pytest.mark.parametrize(
    "data, fragment",
    [
        (b"#program effect.\nvisited(X) :- reach_room(X).\x00 has_key_color(red) :- reach_room(X).\n", "r.lp:2:29: a NUL byte"),
        (b"\xef\xbb\xbf" + PRE.encode(), "r.lp:1:1: a byte-order mark"),
        (PRE.encode() + "#program effect.\nvisited(X) :- reach_room(X), X != \u00e9t\u00e9.\n".encode(), "r.lp:4:35: non-ASCII character"),
        (PRE.encode() + b"% \xe9\n", "r.lp:3:3: not UTF-8 text"),
        (PRE.encode() + b"#program effect.\nvisited(X) :- reach_room(X), connect(X," + b"(" * 500 + b"1" + b")" * 500 + b").\n", "over the limit depth=64"),
        (b"#program precondition.\nreach_room(_) :- cur_act(X,Y).\n", "r.lp:2: the anonymous variable _ in the head is unsafe"),
    ],
)
def test_broken_rule_files_are_one_error_line(cli, tmp_path, data, fragment):
    rules = write(tmp_path, "r.lp", data)
    assert fragment in bad(cli, "check", rules, LOG, "--signature", SIG)


def log_line(**changes):
    t = {"state": ["reach_room(1)", "connect(1,2)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(2)", "connect(1,2)", "visited(2)"], "success": True}
    t.update(changes)
    return json.dumps(t)


@pytest.mark.parametrize(
    "line, fragment",
    [
        (b'{"state": ["reach_room(1)"], "state": [], "subgoal": "reach_room(2)", "next_state": [], "success": true}', "log.jsonl:1: key 'state' appears twice"),
        (log_line(reward=None).replace("null", "NaN").encode(), "log.jsonl:1: NaN is not a number"),
        (log_line(reward=None).replace("null", "Infinity").encode(), "log.jsonl:1: Infinity is not a number"),
        (log_line(reward=None).replace("null", "1e999").encode(), "'reward' must be a finite number"),
        (log_line(subgoal="reach_room(" + "f(" * 5000 + "1" + ")" * 5001).encode(), "over the limit depth=64"),
        (log_line(state=["reach_room(1)", "connect(1,#sup)"]).encode(), "log.jsonl:1: not an atom of a state"),
        (log_line(state=["reach_room(1)", "connect(1,#inf)"]).encode(), "log.jsonl:1: not an atom of a state"),
        (log_line(state=["reach_room(1)", "connect(1,-a)"]).encode(), "log.jsonl:1: not an atom of a state"),
        (log_line(state=["reach_room(1)", "connect(1,2)\u0000x"]).encode(), "log.jsonl:1"),
        (b'{"state": ["reach_room(1)"], "subgoal": "reach_room(\xff)"}', "log.jsonl:1:53: not UTF-8 text"),
    ],
)
def test_broken_logs_are_one_error_line(cli, tmp_path, line, fragment):
    log = write(tmp_path, "log.jsonl", line + b"\n")
    assert fragment in bad(cli, "check", REF, log)


def test_an_overlong_log_line_meets_the_line_bound(cli, tmp_path):
    log = write(tmp_path, "log.jsonl", log_line(env="x" * 5000) + "\n")
    assert "log.jsonl:1: the length of this line in bytes is at least 1001, over the limit line_bytes=1000 (raise it with --limit line_bytes=N)" in bad(cli, "check", REF, log, "--limit", "line_bytes=1000")
    assert cli("check", REF, log)[0] == 0


def test_an_overlarge_rule_file_meets_the_size_bound(cli, tmp_path):
    rules = write(tmp_path, "r.lp", PRE + "% " + "x" * 3000 + "\n")
    assert "over the limit text_bytes=2000" in bad(cli, "check", rules, LOG, "--signature", SIG, "--limit", "text_bytes=2000")


def test_inconsistent_transitions_are_warned_with_a_count(cli, tmp_path, caplog):
    failed_but_changed = log_line(success=False)
    succeeded_unchanged = log_line(next_state=["reach_room(1)", "connect(1,2)"], subgoal="reach_room(1)")
    log = write(tmp_path, "log.jsonl", "\n".join([failed_but_changed, failed_but_changed, succeeded_unchanged]) + "\n")
    with caplog.at_level(logging.WARNING):
        rc, _, _ = cli("check", REF, log)
    assert rc == 0
    messages = [r.getMessage() for r in caplog.records]
    assert any("2 failed transition(s) whose next state differs from the state" in m and "(first on line 1)" in m for m in messages), messages
    assert any("1 successful transition(s) whose next state equals the state" in m and "(first on line 3)" in m for m in messages), messages


def test_script_in_a_signature_is_one_short_line(cli, tmp_path):
    sig = write(tmp_path, "s.lp", open(SIG).read() + "#script (python)\n" + "x = 1\n" * 50 + "#end.\n")
    err = bad(cli, "check", REF, LOG, "--signature", sig)
    assert "#script is refused" in err and "x = 1" not in err


def test_unknown_limit_is_one_line(cli):
    assert "--limit takes NAME=N" in bad(cli, "check", REF, LOG, "--limit", "everything=1")


def test_a_rule_file_of_too_many_statements_stops_at_the_bound(cli, tmp_path):
    rules = write(tmp_path, "r.lp", "#program effect.\n" + "% why\nvisited(X) :- reach_room(X).\n" * 30)
    err = bad(cli, "check", rules, LOG, "--signature", SIG, "--limit", "statements=20")
    assert "r.lp:39:1: the number of statements is at least 21, over the limit statements=20 (raise it with --limit statements=N)" in err
    assert cli("check", rules, LOG, "--signature", SIG)[0] == 0

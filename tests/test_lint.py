"""hilp lint: singleton variables, duplicate, subsumed and never-firing clauses, each at
file:line:column; errors stay one line, exit 2."""

from hilp.logic.resources import shipped

RULES = """\
#program precondition.
reach_room(Y) :- cur_act(X,Y), connect(X,Y).
reach_room(B) :- connect(A,B), cur_act(A,B).
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C), visited(X).
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C).
#program effect.
visited(X) :- reach_room(X), room_has_key_color(X,C).
"""


def test_shipped_reference_rules_lint_clean(cli):
    for domain in ("room", "robot_nav"):
        rc, out, err = cli("lint", str(shipped(domain, "reference.lp")), "--strict")
        assert rc == 0 and out.strip().endswith(": 0 warning(s)"), out + err


def test_lint_warns_of_singletons_duplicates_and_subsumed_clauses(cli, tmp_path):
    path = tmp_path / "r.lp"
    path.write_text(RULES)
    rc, out, _ = cli("lint", str(path), "--signature", "room")
    assert rc == 0
    lines = out.splitlines()
    assert f"{path}:3:1: warning: duplicate of the clause at line 2: reach_room(B) :- connect(A,B), cur_act(A,B)." in lines
    assert any(line.startswith(f"{path}:4:1: warning: subsumed by the clause at line 5") for line in lines)
    assert f"{path}:7:51: warning: singleton variable C in visited(X) :- reach_room(X), room_has_key_color(X,C)." in lines
    assert not any(line.startswith(f"{path}:5:") or line.startswith(f"{path}:2:") for line in lines)
    assert lines[-1] == f"{path}: 3 warning(s)"
    assert cli("lint", str(path), "--signature", "room", "--strict")[0] == 1


def test_lint_errors_are_one_line_exit_2(cli, tmp_path):
    path = tmp_path / "bad.lp"
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), conect(X,Y).\n#program effect.\n")
    rc, out, err = cli("lint", str(path), "--signature", "room")
    assert rc == 2 and out == f"{path}:2:32: error: unknown predicate conect/2 (not in {shipped('room', 'signature.lp')}); did you mean connect?\n"


def test_a_predicate_typo_is_placed_at_its_column_by_every_command(cli, tmp_path):
    path = tmp_path / "bad.lp"
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y),\n    lock(X,Y,C), has_key(C).\n#program effect.\n")
    rc, _, err = cli("check", str(path), str(shipped("room", "example.jsonl")), "--signature", "room")
    assert rc == 2 and f"{path}:3:18: unknown predicate has_key/1" in err and "did you mean has_key_color?" in err
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C, X).\n")
    rc, _, err = cli("check", str(path), str(shipped("room", "example.jsonl")), "--signature", "room")
    assert rc == 2 and f"{path}:2:45: has_key_color(C,X) has 2 arguments" in err


def test_a_missing_period_is_reported_at_the_end_of_its_line(cli, tmp_path):
    path = tmp_path / "bad.lp"
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y)   % no period\n\n"
                    "reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C).\n")
    rc, out, _ = cli("lint", str(path), "--signature", "room")
    assert rc == 2 and out.startswith(f"{path}:2:44: error: syntax error: missing '.' at the end of this rule (clingo: ")
    assert "at 4:1)" in out
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y) connect(X,Y).\n")  # inside one line: clingo's own words
    rc, out, _ = cli("lint", str(path), "--signature", "room")
    assert rc == 2 and out.startswith(f"{path}:2:31: error: syntax error, unexpected")


NEVER = """\
#program precondition.
reach_room(Y) :- cur_act(X,Y), connect(X,Y), not connect(X,Y).
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), X = C.
reach_room(Y) :- cur_act(X,Y), connect(X,Y), Y != Y.
reach_room(Y) :- cur_act(X,Y), cur_act(Z,Y), connect(X,Y), X != Z.
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), lock(X,Y,D), C != D.
#program effect.
visited(X) :- reach_room(X), reach_room(Y), X != Y.
visited(X) :- reach_room(X), 1 > 2.
visited(X) :- reach_room(X), 1 < 2, a != b.
"""


def test_lint_warns_of_clauses_that_never_fire(cli, tmp_path):
    path = tmp_path / "never.lp"
    path.write_text(NEVER)
    rc, out, _ = cli("lint", str(path), "--signature", "room")
    never = {int(line.split(":")[1]): line.split("never fires: ", 1)[1] for line in out.splitlines() if "never fires" in line}
    assert never[2].startswith("it asks for connect(X,Y) and for not connect(X,Y)")
    assert never[3].startswith("X = C equates a room and a color")
    assert never[4].startswith("Y != Y holds for no binding")
    assert never[5].startswith("cur_act(X,Y) and cur_act(Z,Y) must differ, but a transition has one cur_act atom")
    assert never[8].startswith("reach_room(X) and reach_room(Y) must differ")
    assert never[9].startswith("1 > 2 is false")
    assert set(never) == {2, 3, 4, 5, 8, 9}  # two locks of different colours may fire; so may true comparisons
    assert rc == 0 and cli("lint", str(path), "--signature", "room", "--strict")[0] == 1

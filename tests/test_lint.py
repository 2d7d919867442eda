"""hilp lint: singleton variables, duplicate and subsumed clauses; errors stay one line, exit 2."""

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
    assert f"{path}:3: warning: duplicate of the clause at line 2: reach_room(B) :- connect(A,B), cur_act(A,B)." in lines
    assert any(line.startswith(f"{path}:4: warning: subsumed by the clause at line 5") for line in lines)
    assert f"{path}:7: warning: singleton variable C in visited(X) :- reach_room(X), room_has_key_color(X,C)." in lines
    assert not any(line.startswith(f"{path}:5:") or line.startswith(f"{path}:2:") for line in lines)
    assert lines[-1] == f"{path}: 3 warning(s)"
    assert cli("lint", str(path), "--signature", "room", "--strict")[0] == 1


def test_lint_errors_are_one_line_exit_2(cli, tmp_path):
    path = tmp_path / "bad.lp"
    path.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), conect(X,Y).\n#program effect.\n")
    rc, _, err = cli("lint", str(path), "--signature", "room")
    assert rc == 2 and err.count("\n") == 1 and "did you mean connect?" in err

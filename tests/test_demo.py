"""`make demo`'s job runs end to end: record, induce, check, plan, train (a short run here)."""

from hilp.cli import main


def test_demo_records_induces_checks_and_plans(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--train-episodes", "2"]) == 0
    out = capsys.readouterr().out
    learned = (tmp_path / "room_learned.lp").read_text()
    assert "reach_room(Y) :- cur_act(X,Y), connect(X,Y)." in learned
    assert "visited(X) :- reach_room(X)." in learned
    # every check the demo runs scores the rules 1.0: each shipped domain's example, the recorded
    # room log against the reference rules and against the learned ones
    from hilp.logic.resources import domains

    assert out.count("precondition accuracy: 1.0000") == out.count("precondition accuracy:") == len(domains()) + 2
    assert "1. reach_room(2)" in out and "3. reach_room(3)" in out
    assert (tmp_path / "train_ilp" / "metrics.csv").is_file() and (tmp_path / "train_ilp" / "rules.lp").is_file()

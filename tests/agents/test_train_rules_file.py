"""``hilp train --rules FILE``: the run's rules.lp keeps what the person wrote, names the start
file, and rule-changes.txt logs every change of the rules, clause by clause."""

from hilp.agents.rule_model import RuleModel
from hilp.agents.train import _trim_rule_changes
from hilp.cli import main
from hilp.logic.resources import shipped
from hilp.logic.rulefile import clause_key, compare_rules, render_keeping, rules_from_text, signature_hash
from hilp.logic.signature import Signature

FAST = ["--trials", "2", "--room-budget", "8", "--t-max", "6", "--option-learning-starts", "16", "--no-progress"]

START = """\
% my notes on these rules
% signature: room

#program precondition.
% corridors: written by hand, body in my order
reach_room(Y) :- connect(X,Y),
                 cur_act(X,Y).

% a guess that the data will not bear out
reach_room(Y) :- cur_act(X,Y), lock(X,Y,C).

#program effect.
visited(X) :- reach_room(X).   % every room reached
"""


def sig():
    return Signature.from_file(shipped("room", "signature.lp"))


def test_kept_clauses_print_as_the_start_file_wrote_them_and_learned_ones_follow():
    s = sig()
    learned = rules_from_text("""#program precondition.
reach_room(Z) :- cur_act(W,Z), lock(W,Z,K), has_key_color(K).
reach_room(B) :- cur_act(A,B), connect(A,B).
#program effect.
has_key_color(C) :- reach_room(X), room_has_key_color(X,C).
visited(Y) :- reach_room(Y).
""", s)
    text = render_keeping(START, learned, "header line")
    assert text.startswith("% header line\n\n#program precondition.\n")
    pre, eff = text.split("#program effect.\n")
    # the hand-written corridor clause: its comment, its two lines, its body order; first, as in the file
    assert pre.index("% corridors: written by hand, body in my order\nreach_room(Y) :- connect(X,Y),\n                 cur_act(X,Y).\n") \
        < pre.index("reach_room(Z) :- cur_act(W,Z), lock(W,Z,K), has_key_color(K).")
    assert "a guess" not in text and "lock(X,Y,C)." not in text  # the dropped clause goes with its comment
    assert eff.startswith("visited(X) :- reach_room(X).   % every room reached\n")
    assert "has_key_color(C) :- reach_room(X), room_has_key_color(X,C)." in eff
    same = compare_rules(rules_from_text(text, s), learned)  # what is printed is the learned program
    assert all(not a and not b for a, b, _ in same.values())


def test_a_clause_sharing_its_line_is_printed_rendered():
    s = sig()
    text = "#program precondition. reach_room(Y) :- connect(X,Y), cur_act(X,Y).\n#program effect.\n"
    rules = rules_from_text(text, s)
    out = render_keeping(text, rules)
    assert "#program precondition.\nreach_room(Y) :- connect(X,Y), cur_act(X,Y).\n" in out
    assert rules_from_text(out, s) == rules


def test_the_rule_model_keeps_the_start_files_writing_across_refits():
    s = sig()
    start = rules_from_text(START, s, "start.lp")
    model = RuleModel(s, start, start_text=START)
    assert "% corridors: written by hand" in model.text and "% a guess" in model.text
    fewer = rules_from_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\nvisited(X) :- reach_room(X).\n", s)
    model._set_rules(fewer)
    assert "cur_act(X,Y).\n" in model.text and "% a guess" not in model.text
    copy = RuleModel(s)
    copy.load_json(model.to_json())  # a resumed run keeps the start file's writing
    assert copy.start_text == START and copy.text == model.text
    copy._set_rules(start)
    assert "% a guess that the data will not bear out\nreach_room(Y) :- cur_act(X,Y), lock(X,Y,C).\n" in copy.text


def test_train_with_rules_names_the_start_file_and_logs_each_change(tmp_path):
    start = tmp_path / "start.lp"
    start.write_text(START)
    out = tmp_path / "run"  # on the paper's train map, whose first episode already changes the rules
    assert main(["train", "--world", "train", "--agent", "ilp", "--episodes", "2", "--rules", str(start), "--out", str(out), "--seed", "0", "--no-progress"]) == 0
    rules = (out / "rules.lp").read_text()
    assert f"% Started from the rule file {start.resolve()}." in rules.splitlines()[1]
    assert "% signature: room" in rules
    log = (out / "rule-changes.txt").read_text().splitlines()
    assert log[0] == f"% rule changes of this run, by real episode; started from {start.resolve()} (3 clauses)"
    # replaying the log on the start file gives the run's final rules
    s = sig()
    current = {p: {clause_key(c) for c in rules_from_text(START, s).part(p)} for p in ("precondition", "effect")}
    assert log[1].startswith("after real episode ")
    for line in log[1:]:
        if line[:2] in ("- ", "+ "):
            part, clause = line[2:].split(": ", 1)
            key = clause_key(rules_from_text(f"#program {part}.\n{clause}\n", s).part(part)[0])
            (current[part].discard if line[0] == "-" else current[part].add)(key)
    final = rules_from_text(rules, s)
    assert current == {p: {clause_key(c) for c in final.part(p)} for p in ("precondition", "effect")}
    # the start file's clauses still in the rules are printed as the file wrote them
    assert "\nvisited(X) :- reach_room(X).   % every room reached\n" in rules
    corridor = clause_key(rules_from_text(START, s).precondition[0])
    if corridor in current["precondition"]:
        assert "% corridors: written by hand, body in my order\nreach_room(Y) :- connect(X,Y),\n                 cur_act(X,Y).\n" in rules


def test_train_from_the_reference_keeps_it_byte_for_byte_while_it_explains(locked_map, tmp_path):
    ref = shipped("room", "reference.lp")
    out = tmp_path / "run"
    assert main(["train", "--map", locked_map, "--agent", "ilp", "--episodes", "1", "--rules", str(ref), "--out", str(out), *FAST]) == 0
    body = ref.read_text().split("#program precondition.", 1)[1]
    assert (out / "rules.lp").read_text().endswith("#program precondition." + body.rstrip("\n") + "\n")
    assert (out / "rule-changes.txt").read_text().count("\n") == 1  # no change logged


def test_resume_drops_changes_logged_after_the_checkpoint(tmp_path):
    path = tmp_path / "rule-changes.txt"
    path.write_text("% rule changes\nafter real episode 2 (9 env steps): precondition +1 -0; effect +0 -0\n+ precondition: a.\n"
                    "after real episode 5 (20 env steps): precondition +0 -1; effect +0 -0\n- precondition: a.\n")
    _trim_rule_changes(path, 4)
    assert path.read_text() == "% rule changes\nafter real episode 2 (9 env steps): precondition +1 -0; effect +0 -0\n+ precondition: a.\n"


def test_headers_carry_the_signatures_hash_and_a_changed_signature_is_warned_of(tmp_path, capsys):
    import shutil

    sig_copy = tmp_path / "sig.lp"
    shutil.copy(shipped("room", "signature.lp"), sig_copy)
    out = tmp_path / "learned.lp"
    assert main(["induce", str(shipped("room", "example.jsonl")), "--signature", str(sig_copy), "-o", str(out), "--quiet"]) == 0
    header = [line for line in out.read_text().splitlines() if line.startswith("% signature")]
    assert header == [f"% signature: {sig_copy.resolve()}", f"% signature-sha256: {signature_hash(sig_copy)}"]
    capsys.readouterr()
    assert main(["lint", str(out)]) == 0
    assert "has changed" not in capsys.readouterr().err
    sig_copy.write_text(sig_copy.read_text() + "\n% an edit\n")
    main(["lint", str(out)])
    err = capsys.readouterr().err
    assert f"{out}: warning: the signature {sig_copy.resolve()} has changed since these rules were written" in err

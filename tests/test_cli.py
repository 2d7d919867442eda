"""The command line: help, check, simulate, and every bad-input case (one line, exit code 2)."""

import json
import shutil

import pytest

from hilp.cli import main
from hilp.logic.resources import shipped

REF = str(shipped("room", "reference.lp"))
SIG = str(shipped("room", "signature.lp"))
LOG = str(shipped("room", "example.jsonl"))


def test_help_lists_commands_with_text(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    out = capsys.readouterr().out
    assert e.value.code == 0
    for name, words in [("check", "score a rule file"), ("simulate", "predict success"), ("record", "record a transition log")]:
        assert name in out and words in out


def test_check_scores_reference_rules(cli):
    rc, out, _ = cli("check", REF, LOG)
    assert rc == 0
    assert "precondition accuracy: 1.0000" in out and "next-state accuracy:   1.0000" in out


def test_check_lists_what_wrong_rules_predict(cli, tmp_path):
    rules = tmp_path / "rules.lp"
    rules.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\nvisited(X) :- reach_room(X).\n")
    rc, out, _ = cli("check", str(rules), LOG, "--signature", SIG, "--show", "2")
    assert rc == 0
    assert "wrong transitions:" in out and "(first 2)" in out
    assert "next state missing has_key_color(" in out or "predicted failure, logged success" in out


def test_simulate_prints_prediction(cli):
    rc, out, _ = cli("simulate", REF, "--state", "reach_room(1). connect(1,2). has_key_color(red).", "--subgoal", "reach_room(2)", "--observed", "room_has_key_color(2,green).")
    assert rc == 0
    assert out.splitlines()[0] == "success: yes"
    assert "added: has_key_color(green). visited(2)." in out
    assert "deleted: has_key_color(red)." in out


def test_simulate_reads_facts_from_file(cli, tmp_path):
    facts = tmp_path / "s.lp"
    facts.write_text("reach_room(1).\nlock(1,2,red).\n")
    rc, out, _ = cli("simulate", REF, "--state", f"@{facts}", "--subgoal", "reach_room(2)")
    assert rc == 0 and out.startswith("success: no")


def bad(cli, *argv):
    rc, out, err = cli(*argv)
    assert rc == 2, (out, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    return err


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_malformed_rule_file_names_line_and_column(cli, tmp_path):
    rules = write(tmp_path, "r.lp", "#program precondition.\nreach_room(Y) :- cur_act(X,Y) connect(X,Y).\n")
    err = bad(cli, "check", rules, LOG, "--signature", SIG)
    assert f"{rules}:2:" in err and "syntax error" in err


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("reach_room(1).\n", "outside '#program precondition.'"),
        ("#program foo.\na.\n", "unknown part '#program foo.'"),
        ("#program precondition.\nvisited(Y) :- cur_act(X,Y).\n", "derives the subgoal"),
        ("#program effect.\nconnect(X,X) :- reach_room(X).\n", "derives an event"),
        ("#program precondition.\nreach_room(Y) :- cur_act(X,Y), teleport(X,Y).\n", "unknown predicate teleport/2"),
        ("#program precondition.\nreach_room(Y) :- cur_act(X,Y), lock(X,Y).\n", "lock(X,Y) has 2 arguments"),
        ("#program precondition.\nreach_room(Z) :- cur_act(X,Y).\n", "unsafe rule"),
    ],
)
def test_rule_file_mistakes_are_named(cli, tmp_path, text, fragment):
    rules = write(tmp_path, "r.lp", text)
    err = bad(cli, "check", rules, LOG, "--signature", SIG)
    assert fragment in err and f"{rules}:" in err


def test_script_and_include_are_refused_without_allow_scripts(cli, tmp_path):
    marker = tmp_path / "ran"
    rules = write(tmp_path, "s.lp", f'#script (python)\nimport pathlib\npathlib.Path("{marker}").write_text("x")\n#end.\n#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\n')
    err = bad(cli, "simulate", rules, "--signature", SIG, "--state", "reach_room(1). connect(1,2).", "--subgoal", "reach_room(2)")
    assert "#script is refused" in err and not marker.exists()
    rc, out, _ = cli("simulate", rules, "--signature", SIG, "--state", "reach_room(1). connect(1,2).", "--subgoal", "reach_room(2)", "--allow-scripts")
    assert rc == 0 and marker.exists() and out.startswith("success: yes")
    inc = write(tmp_path, "i.lp", f'#include "{rules}".\n')
    assert "#include is refused" in bad(cli, "check", inc, LOG, "--signature", SIG)


def test_missing_signature_is_an_error(cli, tmp_path):
    rules = write(tmp_path, "r.lp", shipped("room", "reference.lp").read_text())
    err = bad(cli, "check", rules, LOG)
    assert "--signature" in err and "signature.lp" in err


def test_signature_beside_rule_file_is_the_default(cli, tmp_path):
    rules = write(tmp_path, "r.lp", shipped("room", "reference.lp").read_text())
    shutil.copy(SIG, tmp_path / "signature.lp")
    rc, _, _ = cli("check", rules, LOG)
    assert rc == 0


def test_malformed_signature_names_its_line(cli, tmp_path):
    sig = write(tmp_path, "sig.lp", "subgoal(reach_room, 1).\nproperty(connect 2).\n")
    err = bad(cli, "check", REF, LOG, "--signature", sig)
    assert f"{sig}:2:" in err


def log_with(tmp_path, lines):
    return write(tmp_path, "log.jsonl", "".join(lines))


GOOD = json.dumps({"state": ["reach_room(1)", "connect(1,2)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(2)", "connect(1,2)", "visited(2)"], "success": True}) + "\n"


@pytest.mark.parametrize(
    "line, fragment",
    [
        ("{not json\n", "not valid JSON"),
        (json.dumps({"state": ["connect(1,2)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(2)"], "success": True}) + "\n", "state has no subgoal atoms"),
        (json.dumps({"state": ["reach_room(1)", "portal(1,2)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(2)"], "success": True}) + "\n", "unknown predicate portal/2"),
        (json.dumps({"state": ["reach_room(1)"], "subgoal": "visited(2)", "next_state": ["reach_room(1)"], "success": False}) + "\n", "expected a subgoal atom"),
        (json.dumps({"state": ["reach_room(1)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(1)"]}) + "\n", "missing key 'success'"),
        (json.dumps({"state": ["reach_room(1)"], "subgoal": "reach_room(2", "next_state": ["reach_room(1)"], "success": False}) + "\n", "not a ground atom"),
        (json.dumps({"state": ["reach_room(1)"], "subgoal": "reach_room(2)", "next_state": ["reach_room(1)"], "success": "yes"}) + "\n", "'success' must be a bool"),
    ],
)
def test_bad_log_lines_are_named(cli, tmp_path, line, fragment):
    log = log_with(tmp_path, [GOOD, "\n", line])
    err = bad(cli, "check", REF, log)
    assert f"{log}:3" in err and fragment in err, err


def test_empty_log_is_an_error(cli, tmp_path):
    err = bad(cli, "check", REF, log_with(tmp_path, ["\n"]))
    assert "holds no transitions" in err


def test_missing_files_are_errors_not_tracebacks(cli, tmp_path):
    assert "cannot read log" in bad(cli, "check", REF, str(tmp_path / "none.jsonl"))
    assert "cannot read rule file" in bad(cli, "check", str(tmp_path / "none.lp"), LOG, "--signature", SIG)


def test_simulate_rejects_state_without_subgoal_atom(cli):
    err = bad(cli, "simulate", REF, "--state", "connect(1,2).", "--subgoal", "reach_room(2)")
    assert "--state" in err and "no subgoal atoms" in err


def test_simulate_rejects_non_ground_facts(cli):
    assert "expected ground facts" in bad(cli, "simulate", REF, "--state", "reach_room(X) :- connect(X,Y).", "--subgoal", "reach_room(2)")


def test_signature_travels_with_induced_and_trained_rules(cli, tmp_path):
    learned = tmp_path / "learned.lp"
    example = str(shipped("room", "example.jsonl"))
    rc, _, err = cli("induce", example, "--signature", "room", "-o", str(learned), "--quiet")
    assert rc == 0, err
    assert "% signature: " in learned.read_text()
    rc, out, err = cli("check", str(learned), example)
    assert rc == 0 and "precondition accuracy: 1.0000" in out, err
    rc, _, err = cli("check", str(learned), example, "--signature", "robot_nav")  # the wrong domain's signature
    assert rc == 2 and err.count("\n") == 1
    rc, _, err = cli("check", str(learned), example, "--signature", "no_such_domain")
    assert rc == 2 and "neither a signature file nor a registered domain" in err


def test_cli_rough_edges(cli, capsys):
    ref = str(shipped("room", "reference.lp"))
    example = str(shipped("room", "example.jsonl"))
    rc, out, _ = cli("simulate", ref, "--state", "reach_room(1). connect(1,2). connect(2,1).", "--subgoal", "reach_room(2).")
    assert rc == 0 and "reach_room(2)" in out  # a trailing period, as --goal and ASP facts have it
    rc, _, err = cli("check", example, ref)
    assert rc == 2 and "the order is hilp check RULES LOG" in err
    with pytest.raises(SystemExit) as stop:
        main(["check", ref, example, "--sig", "x"])  # no abbreviations of long options
    assert stop.value.code == 2
    usage = capsys.readouterr().err
    assert usage.startswith("usage: hilp check") and "unrecognized arguments: --sig" in usage


def test_version_and_help_import_no_torch():
    import subprocess
    import sys

    code = "import sys; from hilp.cli import main\ntry: main(['--version'])\nexcept SystemExit: pass\nprint('torch' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.stdout.split()[-1] == "False" and done.stdout.startswith("hilp "), done.stderr


def test_a_closed_pipe_ends_quietly(cli, tmp_path):
    import subprocess
    import sys

    log, empty = tmp_path / "log.jsonl", tmp_path / "empty.lp"
    assert cli("record", "--env", "room", "--world", "train", "--episodes", "40", "-o", str(log))[0] == 0
    empty.write_text("#program precondition.\n#program effect.\n")
    sig = shipped("room", "signature.lp")
    # every success is a mistake: far more output than a pipe buffer holds, so head closes it early
    cmd = f"{sys.executable} -m hilp check {empty} {log} --signature {sig} --show 100000 | head -1"
    done = subprocess.run(cmd, shell=True, capture_output=True, text=True)
    assert done.stdout.startswith("rules: ") and done.stderr == ""


def test_a_predicate_typo_suggests_the_declared_name(cli, tmp_path):
    typo = tmp_path / "typo.lp"
    typo.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), conect(X,Y).\n#program effect.\n")
    rc, _, err = cli("check", str(typo), str(shipped("room", "example.jsonl")), "--signature", "room")
    assert rc == 2 and f"{typo}:2:" in err and "did you mean connect?" in err


def test_show_prints_rules_as_the_paper_does_with_their_comments(cli):
    ref = str(shipped("room", "reference.lp"))
    rc, out, err = cli("show", ref)
    assert rc == 0, err
    lines = out.splitlines()
    assert lines[0] == "Preconditions:" and "Effects:" in lines
    assert "  1: reach_room(Y) ← cur_act(X,Y) ∧ connect(X,Y)" in lines
    assert "  3: del(has_key_color(D)) ← reach_room(X) ∧ room_has_key_color(X,C) ∧ has_key_color(D) ∧ D ≠ C" in lines
    i = lines.index("  1: reach_room(Y) ← cur_act(X,Y) ∧ connect(X,Y)")
    assert lines[i - 1] == "  % An open corridor leads straight to the next room."
    rc, md, _ = cli("show", ref, "--format", "markdown")
    assert rc == 0 and "## Preconditions" in md and "1. `visited(X) ← reach_room(X)` — Every room reached counts as visited." in md
    rc, tex, _ = cli("show", ref, "--format", "latex")
    assert rc == 0 and tex.startswith("\\begin{itemize}") and tex.rstrip().endswith("\\end{itemize}")
    assert "$reach\\_room(Y) \\leftarrow cur\\_act(X,Y) \\wedge connect(X,Y)$" in tex and "D \\neq C" in tex


def test_show_writes_negation_and_comparisons_as_symbols(cli, tmp_path):
    rules = tmp_path / "neg.lp"
    rules.write_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y), not visited(Y).\n#program effect.\n")
    rc, out, err = cli("show", str(rules), "--signature", "room")
    assert rc == 0, err
    assert "  1: reach_room(Y) ← cur_act(X,Y) ∧ connect(X,Y) ∧ ¬visited(Y)" in out.splitlines()
    assert "Effects:" in out and "  (none)" in out


def test_a_domain_option_flag_sets_the_domain_dqn_and_keeps_the_base_help(capsys):
    """Settings flags come from the dataclasses: a MiniGrid option field redeclared with another
    default shows that default and the base class's help text; the flag reaches the option."""
    pytest.importorskip("minigrid")
    import argparse

    from hilp.agents.config import add_config_arguments, config_from_arguments, field_comments
    from hilp.agents.domains.minigrid import MiniGridOptionConfig, MiniGridSettings
    from hilp.agents.options import OptionConfig

    assert field_comments(MiniGridOptionConfig)["eps_end"] == field_comments(OptionConfig)["eps_end"]
    assert field_comments(MiniGridOptionConfig)["hidden"].startswith("units in each")
    p = argparse.ArgumentParser()
    add_config_arguments(p, MiniGridSettings, "minigrid")
    text = p.format_help()
    assert "--minigrid-option-hidden" in text and "(default 128)" in text and "option ε after eps_steps" in text
    got = config_from_arguments(p.parse_args(["--minigrid-option-hidden", "64", "--minigrid-shaping", "0"]), MiniGridSettings, "minigrid")
    assert got.option.hidden == 64 and got.option.lr == MiniGridOptionConfig.lr and got.shaping == 0.0

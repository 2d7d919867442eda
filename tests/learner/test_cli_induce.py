"""`hilp induce` end to end: the shipped example, bad input named by file:line, no file on failure."""

import json

from hilp.logic.resources import shipped

SIG = str(shipped("room", "signature.lp"))
LOG = str(shipped("room", "example.jsonl"))


def test_induce_writes_a_rule_file_that_check_scores_perfect_on_the_log(tmp_path, cli):
    out = tmp_path / "learned.lp"
    rc, text, _ = cli("induce", LOG, "--signature", SIG, "-o", str(out), "--quiet")
    assert rc == 0 and out.is_file()
    assert "precondition accuracy on training part" in text and "held out (" in text and "del(visited/1): no positive example" in text
    assert "clause(s) pruned" in text
    body = out.read_text()
    assert body.startswith("% Transition rules learned by `hilp induce`")
    assert "reach_room(Y) :- cur_act(X,Y), connect(X,Y)." in body
    rc, text, _ = cli("check", str(out), LOG, "--signature", SIG)
    assert rc == 0 and "next-state accuracy:   1.0000" in text


def test_bad_log_line_is_named_and_no_output_is_written(tmp_path, cli):
    bad = tmp_path / "bad.jsonl"
    lines = open(LOG).read().splitlines()[:3]
    obj = json.loads(lines[1])
    obj["subgoal"] = "reach_rom(2)"
    bad.write_text("\n".join([lines[0], json.dumps(obj), lines[2]]) + "\n")
    out = tmp_path / "out.lp"
    rc, _, err = cli("induce", str(bad), "--signature", SIG, "-o", str(out), "--quiet")
    assert rc == 2 and f"{bad}:2:" in err and "reach_rom" in err
    assert not out.exists()


def test_bad_signature_is_named(tmp_path, cli):
    sig = tmp_path / "sig.lp"
    sig.write_text("subgoal(reach_room, 1).\nproperty(connect, 2).\nfoo(1).\n")
    rc, _, err = cli("induce", LOG, "--signature", str(sig), "-o", str(tmp_path / "o.lp"), "--quiet")
    assert rc == 2 and f"{sig}:3" in err


def test_subgoal_without_successes_is_reported_and_gets_no_rule(tmp_path, cli):
    log = tmp_path / "fail.jsonl"
    failures = [l for l in open(LOG).read().splitlines() if '"success": false' in l]
    log.write_text("\n".join(failures) + "\n")
    out = tmp_path / "o.lp"
    rc, text, _ = cli("induce", str(log), "--signature", SIG, "-o", str(out), "--quiet")
    assert rc == 0 and "reach_room/1: no positive example: no rule" in text
    assert ":-" not in out.read_text()


def test_in_process_induce_leaves_the_callers_collector_as_it_was(tmp_path, cli):
    """`hilp induce` reads the log with the cycle collector off; called in-process (not as `hilp`
    itself) it turns it back on only if it was on, and freezes nothing of the caller's."""
    import gc
    import subprocess
    import sys

    frozen = gc.get_freeze_count()
    for enabled in (True, False):
        (gc.enable if enabled else gc.disable)()
        try:
            rc, _, _ = cli("induce", LOG, "--signature", SIG, "-o", str(tmp_path / f"{enabled}.lp"), "--quiet")
            assert rc == 0 and gc.isenabled() == enabled
        finally:
            gc.enable()
    assert gc.get_freeze_count() == frozen
    # as `hilp` itself it freezes what it read
    code = (
        "import gc, sys; import hilp.logic.transitions as t; read = t.read_log\n"
        "def spy(*a, **k):\n    out = read(*a, **k); print('before', gc.get_freeze_count(), file=sys.stderr); return out\n"
        "t.read_log = spy\nsys.argv = ['hilp'] + sys.argv[1:]\nfrom hilp.cli import main\nrc = main()\n"
        "print('after', gc.get_freeze_count(), file=sys.stderr); raise SystemExit(rc)"
    )
    proc = subprocess.run([sys.executable, "-c", code, "induce", LOG, "--signature", SIG, "-o", str(tmp_path / "own.lp"), "--quiet"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    counts = {line.split()[0]: int(line.split()[1]) for line in proc.stderr.splitlines() if line.split()[:1] in (["before"], ["after"])}
    assert counts["after"] > counts["before"]

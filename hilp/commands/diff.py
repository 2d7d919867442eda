"""``hilp diff``: two rule files compared clause by clause, and by their predictions on a log."""

from __future__ import annotations

from hilp.commands._common import add_allow_scripts, add_signature, at_least, load_domain

NAME = "diff"
HELP = "compare two rule files clause by clause (modulo variable names and body order), and on a log"
DESCRIPTION = """\
Compares rule file A with rule file B part by part. Clauses are equal when one is the other with
its variables renamed and its body reordered; each part lists the clauses only A has (-) and only
B has (+), with their lines. With --log, both rule files predict every transition of the log and
the transitions whose predictions differ (success, or the next state's events and subgoal) are
counted and listed. Exit code 0 when the files are the same, 1 when they differ, 2 on an error.

examples:
  hilp diff rules/room/reference.lp runs/ilp/rules.lp
  hilp diff before.lp after.lp --log room.jsonl --show 10
"""


def add_arguments(p) -> None:
    p.add_argument("a", metavar="A", help="rule file (.lp)")
    p.add_argument("b", metavar="B", help="rule file (.lp) compared with A")
    p.add_argument("--log", metavar="LOG", help="also compare the two files' predictions on this transition log")
    p.add_argument("--show", type=at_least(0), default=5, metavar="N", help="how many differing transitions to list (default 5)")
    add_signature(p)
    add_allow_scripts(p)


def compare(a, b) -> dict:
    """``{part: (only in a, only in b, shared count)}``, clauses in file order."""
    from hilp.logic.rulefile import compare_rules

    return compare_rules(a, b)


def run(args) -> int:
    sig, a = load_domain(args.a, args.signature, args.allow_scripts)
    _, b = load_domain(args.b, args.signature if args.signature is not None else str(sig.path), args.allow_scripts)
    different = False
    for part, (only_a, only_b, same) in compare(a, b).items():
        print(f"{part}: {same} the same, {len(only_a)} only in A, {len(only_b)} only in B")
        for c in only_a:
            print(f"- {args.a}:{c.line}: {c}")
        for c in only_b:
            print(f"+ {args.b}:{c.line}: {c}")
        different = different or bool(only_a or only_b)
    if args.log is not None:
        from hilp.logic.check import predict
        from hilp.logic.contract import dynamic_atoms
        from hilp.logic.simulate import Simulator
        from hilp.logic.transitions import read_log

        first: dict = {}
        for t in read_log(args.log, sig):
            first.setdefault((t.state, t.subgoal, t.next_state), t)  # each distinct transition at its first line
        transitions = list(first.values())
        pa, pb = predict(Simulator(a, sig), transitions), predict(Simulator(b, sig), transitions)
        differ = [(t, x, y) for t, x, y in zip(transitions, pa, pb)
                  if x.success != y.success or dynamic_atoms(x.next_state, sig) != dynamic_atoms(y.next_state, sig)]
        print(f"predictions on {args.log}: {len(differ)} of {len(transitions)} distinct transitions differ")
        for t, x, y in differ[: args.show]:
            where = f"{args.log}:{t.line}" if t.line else args.log
            print(f"  {where}: {t.subgoal}: A {'succeeds' if x.success else 'fails'}, B {'succeeds' if y.success else 'fails'}"
                  + ("" if x.success != y.success else "; next states differ"))
        different = different or bool(differ)
    return 1 if different else 0

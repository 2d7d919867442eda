"""``hilp check``: score a rule file against a transition log."""

from __future__ import annotations

from hilp.commands._common import add_allow_scripts, add_signature, at_least, load_domain

NAME = "check"
HELP = "score a rule file against a transition log"
DESCRIPTION = """\
Loads RULES (a rule file in the contract of docs/rule-files.md) and replays every transition of LOG
through it: precondition accuracy (the rules derive exactly the attempted subgoal on a success and
no subgoal on a failure) and next-state accuracy (events and subgoal after each success), then the
first transitions it gets wrong, with what it predicted. Exit code 0 when it ran, 2 on bad input.

example:
  hilp check rules/room/reference.lp rules/room/example.jsonl
"""


def add_arguments(p) -> None:
    p.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    p.add_argument("log", metavar="LOG", help="transition log (.jsonl)")
    add_signature(p)
    add_allow_scripts(p)
    p.add_argument("--show", type=at_least(0), default=5, metavar="N", help="how many wrong transitions to list (default 5)")


def run(args) -> int:
    from hilp.logic.check import score
    from hilp.logic.simulate import Simulator
    from hilp.logic.transitions import read_log

    from hilp.logic.errors import InputError

    if args.rules.endswith(".jsonl") and not args.log.endswith(".jsonl"):
        raise InputError(args.rules, "this looks like a transition log, not a rule file: the order is hilp check RULES LOG")
    sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    transitions = read_log(args.log, sig)
    report = score(Simulator(rules, sig), transitions)
    print(f"rules: {args.rules} ({len(rules.precondition)} precondition, {len(rules.effect)} effect rules)")
    print(f"log: {args.log} ({report.transitions} transitions, {report.successes} successful)")
    print(f"precondition accuracy: {report.precondition_accuracy:.4f} ({report.precondition_correct}/{report.transitions})")
    print(f"next-state accuracy:   {report.next_state_accuracy:.4f} ({report.next_state_correct}/{report.successes})")
    if report.mistakes:
        print(f"wrong transitions: {len(report.mistakes)} distinct" + (f" (first {args.show})" if len(report.mistakes) > args.show else ""))
        for m in report.mistakes[: args.show]:
            print("  " + m.describe(sig))
    return 0

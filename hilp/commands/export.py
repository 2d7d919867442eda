"""``hilp export``: one transition's prediction as a program that plain clingo answers."""

from __future__ import annotations

from hilp.commands._common import add_rule_query, load_query

NAME = "export"
HELP = "write a self-contained clingo program that predicts one subgoal attempt"
DESCRIPTION = """\
Writes PROGRAM.lp: the state's facts, cur_act(X,Y), the rule file's precondition and effect rules
(kept apart by renaming their heads) and the contract's next-state construction, so that plain
`python -m clingo PROGRAM.lp` prints `success` when the subgoal is predicted achievable and
`next(A)` for every atom of the predicted next state — the same answer as `hilp simulate`
(docs/rule-files.md). The properties of the next state are those known in the state.

examples:
  hilp export rules/room/reference.lp --state "reach_room(1). connect(1,2). connect(2,1)." --subgoal "reach_room(2)" -o one.lp
  python -m clingo one.lp
"""


def add_arguments(p) -> None:
    add_rule_query(p, "the subgoal to attempt, e.g. reach_room(2)", observed=False)
    p.add_argument("-o", "--output", required=True, metavar="PROGRAM", help="the program to write (.lp)")


def run(args) -> int:
    from hilp.logic.export import export_program
    from hilp.logic.fileio import atomic_write_text, check_output

    check_output(args.output, [args.rules, args.signature])
    sig, rules, state, subgoal, _ = load_query(args)
    header = f"Exported by hilp export from {args.rules}: is {subgoal} achievable, and what follows?\nRun: python -m clingo {args.output}"
    atomic_write_text(args.output, export_program(rules, sig, state, subgoal, header))
    print(f"wrote {args.output}; run: python -m clingo {args.output}")
    return 0

"""``hilp simulate``: predict one transition from a rule file."""

from __future__ import annotations

from hilp.commands._common import add_rule_query, load_query

NAME = "simulate"
HELP = "predict success and next state of one subgoal attempt"
DESCRIPTION = """\
Grounds the rule file's precondition part over the state and cur_act(X,Y), and, when the subgoal is
predicted to succeed, its effect part; prints the prediction and the next state (docs/rule-files.md).
FACTS are ASP facts inline or @file.lp.

examples:
  hilp simulate rules/room/reference.lp --state "reach_room(1). connect(1,2). connect(2,1)." --subgoal "reach_room(2)"
  hilp simulate rules/room/reference.lp --state @state.lp --subgoal "reach_room(3)" --observed @seen.lp
"""


def add_arguments(p) -> None:
    add_rule_query(p, "the subgoal to attempt, e.g. reach_room(2)")


def run(args) -> int:
    from hilp.logic.simulate import Simulator
    from hilp.logic.terms import sorted_atoms

    sig, rules, state, subgoal, observed = load_query(args)
    p = Simulator(rules, sig).simulate(state, subgoal, observed)
    print(f"success: {'yes' if p.success else 'no'}")
    if p.wrong_subgoals:
        print("also derived: " + " ".join(f"{a}." for a in sorted_atoms(p.wrong_subgoals)))
    print("next state: " + " ".join(f"{a}." for a in sorted_atoms(p.next_state)))
    if p.success:
        print("added: " + (" ".join(f"{a}." for a in sorted_atoms(p.added)) or "-"))
        print("deleted: " + (" ".join(f"{a}." for a in sorted_atoms(p.deleted)) or "-"))
    return 0

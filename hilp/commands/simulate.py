"""``hilp simulate``: predict one transition from a rule file."""

from __future__ import annotations

from hilp.commands._common import add_allow_scripts, add_signature, load_domain, read_facts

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
    p.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    p.add_argument("--state", required=True, metavar="FACTS", help="the current state: ASP facts, or @file.lp")
    p.add_argument("--subgoal", required=True, metavar="ATOM", help="the subgoal to attempt, e.g. reach_room(2)")
    p.add_argument("--observed", metavar="FACTS", help="what is observed on arrival (properties of S'); default: the properties known in the state")
    add_signature(p)
    add_allow_scripts(p)


def run(args) -> int:
    from hilp.logic.asp import parse_atom
    from hilp.logic.signature import SUBGOAL
    from hilp.logic.simulate import Simulator
    from hilp.logic.terms import sorted_atoms
    from hilp.logic.transitions import check_state

    sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    state = read_facts(args.state, "--state")
    check_state(state, sig, "--state")
    subgoal = parse_atom(args.subgoal, "--subgoal")
    sig.check_atom(subgoal, "--subgoal", roles=(SUBGOAL,))
    observed = None
    if args.observed is not None:
        observed = read_facts(args.observed, "--observed")
        for a in observed:
            sig.check_atom(a, "--observed")
    p = Simulator(rules, sig).simulate(state, subgoal, observed)
    print(f"success: {'yes' if p.success else 'no'}")
    if p.wrong_subgoals:
        print("also derived: " + " ".join(f"{a}." for a in sorted_atoms(p.wrong_subgoals)))
    print("next state: " + " ".join(f"{a}." for a in sorted_atoms(p.next_state)))
    if p.success:
        print("added: " + (" ".join(f"{a}." for a in sorted_atoms(p.added)) or "-"))
        print("deleted: " + (" ".join(f"{a}." for a in sorted_atoms(p.deleted)) or "-"))
    return 0

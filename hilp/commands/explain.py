"""``hilp explain``: which rules make a subgoal achievable, with which facts, or where they fail."""

from __future__ import annotations

from hilp.commands._common import add_allow_scripts, add_signature, load_domain, read_facts

NAME = "explain"
HELP = "say which rules and facts make a subgoal achievable (or which literal fails)"
DESCRIPTION = """\
For each precondition rule: the facts it fires with, or how far its body holds and the literal
where it stops; when the subgoal is achievable, the effect rules that fire and what they derive.

example:
  hilp explain rules/room/reference.lp --subgoal "reach_room(3)" \\
      --state "reach_room(1). lock(1,3,red). has_key_color(green)."
"""


def add_arguments(p) -> None:
    p.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    p.add_argument("--state", required=True, metavar="FACTS", help="the current state: ASP facts, or @file.lp")
    p.add_argument("--subgoal", required=True, metavar="ATOM", help="the subgoal to explain, e.g. reach_room(3)")
    p.add_argument("--observed", metavar="FACTS", help="what is observed on arrival (properties of S'); default: those known in the state")
    add_signature(p)
    add_allow_scripts(p)


def run(args) -> int:
    from hilp.logic.asp import parse_atom
    from hilp.logic.explain import describe, explain
    from hilp.logic.signature import SUBGOAL
    from hilp.logic.simulate import Simulator
    from hilp.logic.transitions import check_state

    sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    state = read_facts(args.state, "--state")
    check_state(state, sig, "--state")
    subgoal = parse_atom(args.subgoal, "--subgoal")
    sig.check_atom(subgoal, "--subgoal", roles=(SUBGOAL,))
    observed = read_facts(args.observed, "--observed") if args.observed else None
    for a in observed or ():
        sig.check_atom(a, "--observed")
    print(describe(explain(Simulator(rules, sig), state, subgoal, observed), subgoal, sig))
    return 0

"""``hilp plan``: the shortest subgoal sequence to a goal over a rule file, found with clingo."""

from __future__ import annotations

from hilp.commands._common import add_rule_query, load_query, read_facts

NAME = "plan"
HELP = "find a shortest subgoal sequence to a goal with clingo"
DESCRIPTION = """\
Generates a multi-step encoding from the rule file (each step: the precondition part must derive
the chosen subgoal; the effect part gives the next state) and searches plans of 0, 1, ... steps up
to --horizon with clingo; prints the first, which is shortest, and the state it leads to. The
subgoals on offer are those over objects named in the state. Exit code 1 when no plan exists
within the horizon.

examples:
  hilp plan rules/room/reference.lp --goal "reach_room(3)" \\
      --state "reach_room(1). connect(1,2). connect(2,1). lock(1,3,red). room_has_key_color(2,red)."
  hilp plan rules/robot_nav/reference.lp --state @state.lp --goal "visited_yellow. visited_black."
"""


def add_arguments(p) -> None:
    add_rule_query(p, "", subgoal=False)
    p.add_argument("--goal", required=True, metavar="ATOM", help="atom(s) that must hold at the end, as facts: 'reach_room(16).' (several: a conjunction)")
    p.add_argument("--horizon", type=int, default=10, metavar="H", help="most steps to search (default 10; at most the limit horizon, 100 unless raised with --limit horizon=N)")
    p.add_argument("--quiet", action="store_true", help="print only the plan's subgoals, one per line")


def run(args) -> int:
    from hilp.logic import limits
    from hilp.logic.errors import HilpError
    from hilp.logic.plan import plan
    from hilp.logic.terms import sorted_atoms

    sig, rules, state, _, _ = load_query(args)
    goal = read_facts(args.goal if args.goal.rstrip().endswith(".") or args.goal.startswith("@") else args.goal + ".", "--goal")
    for a in goal:
        sig.check_atom(a, "--goal")
    if args.horizon < 0:
        raise HilpError(f"--horizon must be at least 0, got {args.horizon}")
    limits.check("horizon", args.horizon, "--horizon", "the horizon")
    found = plan(rules, sig, state, sorted_atoms(goal), horizon=args.horizon)
    if found is None:
        print(f"no plan within {args.horizon} steps")
        return 1
    if args.quiet:
        print("\n".join(str(g) for g in found.steps))
        return 0
    print(f"plan ({len(found.steps)} steps):")
    for i, g in enumerate(found.steps, 1):
        print(f"  {i}. {g}")
    print("final state: " + " ".join(f"{a}." for a in sorted_atoms(found.states[-1])))
    return 0

"""``hilp explain``: which rules make a subgoal achievable, with which facts, or where they fail."""

from __future__ import annotations

from hilp.commands._common import add_rule_query, load_query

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
    add_rule_query(p, "the subgoal to explain, e.g. reach_room(3)")


def run(args) -> int:
    from hilp.logic.explain import describe, explain
    from hilp.logic.simulate import Simulator

    sig, rules, state, subgoal, observed = load_query(args)
    print(describe(explain(Simulator(rules, sig), state, subgoal, observed), subgoal, sig))
    return 0

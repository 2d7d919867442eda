"""``hilp lint``: what is wrong or suspicious in a rule file, without a log."""

from __future__ import annotations

import itertools

from hilp.commands._common import add_allow_scripts, add_signature, load_domain

NAME = "lint"
HELP = "report what is wrong or suspicious in a rule file, without a log"
DESCRIPTION = """\
Loads the rule file as every command does (syntax, the contract's parts, predicates and arities of
the signature, safety, types, bounds: any of these is an error, one line, exit 2), then warns,
one `file:line: warning: message` line each, of:

  singleton variables   a variable that occurs once in a clause (connect(X,Z) where Y was meant)
  duplicate clauses     a clause equal to an earlier one up to variable names and body order
  subsumed clauses      a clause that an earlier-or-later clause of the same part makes redundant
                        (its body is a specialisation of the other's, with the same head)

Exit code 0, or 1 with --strict when there are warnings.

examples:
  hilp lint rules/room/reference.lp
  hilp lint runs/ilp/rules.lp --strict
"""


def add_arguments(p) -> None:
    p.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    p.add_argument("--strict", action="store_true", help="exit 1 when there are warnings")
    add_signature(p)
    add_allow_scripts(p)


def singletons(clause) -> list:
    """Variables occurring exactly once in ``clause`` (head and body; ``_`` is never one)."""
    from hilp.logic.terms import variables_of

    counts: dict = {}
    for v in variables_of(clause.head):
        counts[v] = counts.get(v, 0) + 1
    for item in clause.body:
        for v in variables_of(item):
            counts[v] = counts.get(v, 0) + 1
    return [v for v, n in counts.items() if n == 1]


def subsumes(general, special, max_vars: int = 8) -> bool:
    """θ-subsumption: some substitution of ``general``'s variables by ``special``'s terms maps its
    head onto ``special``'s head and every body item into ``special``'s body (brute force: rules
    are short)."""
    from hilp.logic.terms import substitute, variables_of

    gvars = list(dict.fromkeys(itertools.chain(variables_of(general.head), *(variables_of(b) for b in general.body))))
    terms = list(dict.fromkeys(itertools.chain(variables_of(special.head), *(variables_of(b) for b in special.body))))
    if len(gvars) > max_vars or len(general.body) > len(special.body):
        return False
    body = set(special.body)
    for image in itertools.product(terms, repeat=len(gvars)):
        m = dict(zip(gvars, image))
        if substitute(general.head, m) == special.head and all(substitute(b, m) in body for b in general.body):
            return True
    return False


def warnings(rules) -> list:
    """(line, message) for every warning of the module docstring, in file order."""
    from hilp.commands.diff import clause_key

    out = []
    for part in ("precondition", "effect"):
        clauses = list(rules.part(part))
        seen: dict = {}
        for i, c in enumerate(clauses):
            for v in singletons(c):
                out.append((c.line, f"singleton variable {v} in {c}"))
            key = clause_key(c)
            if key in seen:
                out.append((c.line, f"duplicate of the clause at line {seen[key].line}: {c}"))
                continue
            seen[key] = c
            for j, d in enumerate(clauses):
                if j != i and clause_key(d) != key and subsumes(d, c):
                    out.append((c.line, f"subsumed by the clause at line {d.line} ({d}): {c} adds nothing"))
                    break
    return sorted(out, key=lambda w: w[0] or 0)


def run(args) -> int:
    _, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    found = warnings(rules)
    for line, message in found:
        print(f"{args.rules}:{line}: warning: {message}")
    print(f"{args.rules}: {len(found)} warning(s)")
    return 1 if found and args.strict else 0

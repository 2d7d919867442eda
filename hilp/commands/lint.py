"""``hilp lint``: what is wrong or suspicious in a rule file, without a log."""

from __future__ import annotations

import itertools

from hilp.commands._common import add_allow_scripts, add_signature, load_domain

NAME = "lint"
HELP = "report what is wrong or suspicious in a rule file, without a log"
DESCRIPTION = """\
Loads the rule file as every command does (syntax, the contract's parts, predicates and arities of
the signature, safety, types, bounds: any of these is an error, one `file:line:column: error:
message` line, exit 2), then warns, one `file:line:column: warning: message` line each, of:

  singleton variables   a variable that occurs once in a clause (connect(X,Z) where Y was meant)
  duplicate clauses     a clause equal to an earlier one up to variable names and body order
  subsumed clauses      a clause that an earlier-or-later clause of the same part makes redundant
                        (its body is a specialisation of the other's, with the same head)
  clauses that never fire
                        whatever the state: an atom both asked for and negated, a comparison
                        false for every binding (X != X, 1 = 2, X = Y where the signature's
                        types make X and Y of different types), or two atoms of the part's one
                        input atom (cur_act/2 in preconditions, the subgoal reached in effects)
                        required to differ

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


def never_fires(clause, part: str, signature) -> str:
    """Why ``clause`` can fire in no state under the contract and the signature's types ("" if it can)."""
    from hilp.logic.signature import CUR_ACT
    from hilp.logic.terms import Comparison, Const, Literal, Var

    positive = {item.atom for item in clause.body if isinstance(item, Literal) and item.positive}
    for item in clause.body:
        if isinstance(item, Literal) and not item.positive and item.atom in positive:
            return f"it asks for {item.atom} and for not {item.atom}"
    types = variable_types(clause, signature)
    for item in clause.body:
        if not isinstance(item, Comparison):
            continue
        left, right, op = item.left, item.right, item.op
        if left == right and op in ("!=", "<", ">"):
            return f"{item} holds for no binding"
        if isinstance(left, Const) and isinstance(right, Const) and not _compare(left, op, right):
            return f"{item} is false"
        if op == "=" and isinstance(left, Var) and isinstance(right, Var) and types.get(left.name, "any") != types.get(right.name, "any") \
                and "any" not in (types.get(left.name, "any"), types.get(right.name, "any")):
            return f"{item} equates a {types[left.name]} and a {types[right.name]} (type/2 in {signature.path})"
    one = CUR_ACT if part == "precondition" else signature.subgoal.name
    inputs = [item.atom for item in clause.body if isinstance(item, Literal) and item.positive and item.atom.pred == one]
    differ = {frozenset((item.left, item.right)) for item in clause.body if isinstance(item, Comparison) and item.op == "!="}
    for a, b in itertools.combinations(inputs, 2):
        for x, y in zip(a.args, b.args):
            if frozenset((x, y)) in differ or (isinstance(x, Const) and isinstance(y, Const) and x != y):
                return f"{a} and {b} must differ, but a transition has one {one} atom"
    return ""


def _compare(left, op: str, right) -> bool:
    """Whether a comparison of two constants holds (True where hilp does not decide it: an order
    between terms of different kinds, which is clingo's to define)."""
    if op in ("=", "!="):
        return (left == right) == (op == "=")
    a, b = left.value, right.value
    if type(a) is not type(b) or getattr(left, "string", False) != getattr(right, "string", False):
        return True
    return {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op]


def variable_types(clause, signature) -> dict:
    """Each variable's type by the signature's ``type/2`` (its first typed place), by name."""
    from hilp.logic.signature import CUR_ACT, DEL
    from hilp.logic.terms import Atom, Var

    out: dict = {}
    for a in [clause.head, *clause.body_atoms()]:
        if a.pred == DEL and a.arity == 1 and isinstance(a.args[0], Atom):
            a = a.args[0]
        p = signature.cur_act() if a.pred == CUR_ACT else signature.get(a.pred)
        if p is None or not p.types:
            continue
        for i, t in enumerate(a.args):
            if isinstance(t, Var) and i < len(p.types):
                out.setdefault(t.name, p.types[i])
    return out


def warnings(rules, signature=None, text: str = "") -> list:
    """(line, column, message) for every warning of the module docstring, in file order; the
    column is the singleton's place, else the clause's head (None without the file's ``text``)."""
    from hilp.logic.errors import Where
    from hilp.logic.rulefile import clause_key, locate

    def at(c, name: str) -> tuple:
        w = locate(text, Where(rules.path, c.line), name) if text and c.line else Where(rules.path, c.line)
        return w.line, w.column

    out = []
    for part in ("precondition", "effect"):
        clauses = list(rules.part(part))
        seen: dict = {}
        for i, c in enumerate(clauses):
            head = c.head.args[0].pred if c.head.pred == "del" and c.head.args and hasattr(c.head.args[0], "pred") else c.head.pred
            for v in singletons(c):
                out.append((*at(c, v.name), f"singleton variable {v} in {c}"))
            why = never_fires(c, part, signature) if signature is not None else ""
            if why:
                out.append((*at(c, c.head.pred), f"never fires: {why}: {c}"))
            key = clause_key(c)
            if key in seen:
                out.append((*at(c, head), f"duplicate of the clause at line {seen[key].line}: {c}"))
                continue
            seen[key] = c
            for j, d in enumerate(clauses):
                if j != i and clause_key(d) != key and subsumes(d, c):
                    out.append((*at(c, head), f"subsumed by the clause at line {d.line} ({d}): {c} adds nothing"))
                    break
    return sorted(out, key=lambda w: (w[0] or 0, w[1] or 0))


def run(args) -> int:
    from pathlib import Path

    from hilp.logic.errors import InputError

    try:
        sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    except InputError as err:
        if not str(err.where.path).startswith(str(args.rules)):
            raise
        print(f"{err.where}: error: {err.message}")
        return 2
    found = warnings(rules, sig, Path(args.rules).read_text(encoding="utf-8"))
    for line, column, message in found:
        place = f"{line}:{column}" if column else f"{line}"
        print(f"{args.rules}:{place}: warning: {message}")
    print(f"{args.rules}: {len(found)} warning(s)")
    return 1 if found and args.strict else 0

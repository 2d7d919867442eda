"""``hilp show``: a rule file as the paper prints its rules, grouped by part, with their comments."""

from __future__ import annotations

from hilp.commands._common import add_allow_scripts, add_signature, load_domain

NAME = "show"
HELP = "print a rule file's rules as the paper writes them (text, markdown or latex)"
DESCRIPTION = """\
Prints the rules of a rule file as the paper writes them, head ← body joined by ∧, negation as ¬
and comparisons as ≠ ≤ ≥, grouped by part (preconditions, then effects), each rule under the
comment lines written directly above it in the file.

examples:
  hilp show rules/room/reference.lp
  hilp show runs/ilp/rules.lp --format markdown > rules.md
  hilp show rules/robot_nav/reference.lp --format latex
"""

FORMATS = ("text", "markdown", "latex")
_OPS = {"!=": "≠", "<=": "≤", ">=": "≥", "=": "=", "<": "<", ">": ">"}
_LATEX_OPS = {"!=": r"\neq", "<=": r"\leq", ">=": r"\geq", "=": "=", "<": "<", ">": ">"}
_TITLES = {"precondition": "Preconditions", "effect": "Effects"}


def add_arguments(p) -> None:
    p.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    p.add_argument("--format", choices=FORMATS, default="text", help="text (default), markdown or latex")
    add_signature(p)
    add_allow_scripts(p)


def comments_above(lines: list, line: int) -> list:
    """The text of the ``%`` comment lines directly above 1-based ``line`` (a contiguous block)."""
    from hilp.logic.rulefile import comment_block_above

    return [c.lstrip()[1:].strip() for c in comment_block_above(lines, line)]


def formula(clause, fmt: str) -> str:
    """``head ← b1 ∧ b2`` (or its LaTeX) for one clause."""
    from hilp.logic.terms import Comparison, Literal

    def name(text: str) -> str:
        return text.replace("_", r"\_") if fmt == "latex" else text

    parts = []
    for item in clause.body:
        if isinstance(item, Literal):
            neg = (r"\neg " if fmt == "latex" else "¬") if not item.positive else ""
            parts.append(neg + name(str(item.atom)))
        elif isinstance(item, Comparison):
            ops = _LATEX_OPS if fmt == "latex" else _OPS
            parts.append(f"{item.left} {ops[item.op]} {item.right}")
        else:
            raise ValueError(f"unexpected body item {item!r}")
    head = name(str(clause.head))
    if not parts:
        return head
    if fmt == "latex":
        return f"{head} \\leftarrow " + r" \wedge ".join(parts)
    return f"{head} ← " + " ∧ ".join(parts)


def render(rules, lines: list, fmt: str) -> str:
    out = []
    if fmt == "latex":
        out.append(r"\begin{itemize}")
    for part in ("precondition", "effect"):
        clauses = rules.part(part)
        if fmt == "markdown":
            out += [f"## {_TITLES[part]}", ""]
        elif fmt == "latex":
            out.append(f"  \\item[] \\textbf{{{_TITLES[part]}}}")
        else:
            out.append(f"{_TITLES[part]}:")
        for i, c in enumerate(clauses, 1):
            notes = comments_above(lines, c.line) if c.line else []
            text = formula(c, fmt)
            if fmt == "markdown":
                out.append(f"{i}. `{text}`" + (f" — {' '.join(n for n in notes if n)}" if notes else ""))
            elif fmt == "latex":
                note = f" \\quad % {' '.join(notes)}" if notes else ""
                out.append(f"  \\item ${text}${note}")
            else:
                out += [f"  % {n}" for n in notes]
                out.append(f"  {i}: {text}")
        if not clauses:
            out.append("  (none)" if fmt == "text" else ("_none_" if fmt == "markdown" else r"  \item (none)"))
        out.append("")
    if fmt == "latex":
        out[-1] = r"\end{itemize}"
    return "\n".join(out).rstrip() + "\n"


def run(args) -> int:
    from pathlib import Path

    _, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    lines = Path(args.rules).read_text(encoding="utf-8").splitlines()
    print(render(rules, lines, args.format), end="")
    return 0

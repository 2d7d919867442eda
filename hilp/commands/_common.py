"""Argument and loading helpers shared by the subcommands."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Optional

from hilp.logic.errors import InputError
from hilp.logic.parse import parse_program
from hilp.logic.rulefile import RuleFile, default_signature_path, load_rules
from hilp.logic.signature import Signature

ENVS = ("room", "robot_nav")


def add_signature(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--signature", metavar="SIG", help="signature file (default: signature.lp beside the rule file)")


def add_allow_scripts(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--allow-scripts",
        action="store_true",
        help="let rule files use #script and #include (clingo would run the code; off by default)",
    )


def add_rule_query(parser: argparse.ArgumentParser, subgoal_help: str, *, subgoal: bool = True) -> None:
    """RULES, --state, and (for one-step commands) --subgoal and --observed; plus --signature and --allow-scripts."""
    parser.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    parser.add_argument("--state", required=True, metavar="FACTS", help="the current state: ASP facts, or @file.lp")
    if subgoal:
        parser.add_argument("--subgoal", required=True, metavar="ATOM", help=subgoal_help)
        parser.add_argument("--observed", metavar="FACTS", help="what is observed on arrival (properties of S'); default: the properties known in the state")
    add_signature(parser)
    add_allow_scripts(parser)


def load_query(args) -> tuple:
    """(signature, rules, state, subgoal, observed) from :func:`add_rule_query`'s arguments, all checked."""
    from hilp.logic.asp import parse_atom
    from hilp.logic.signature import SUBGOAL
    from hilp.logic.transitions import check_state

    sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    state = read_facts(args.state, "--state")
    check_state(state, sig, "--state")
    subgoal = observed = None
    if getattr(args, "subgoal", None) is not None:
        subgoal = parse_atom(args.subgoal, "--subgoal")
        sig.check_atom(subgoal, "--subgoal", roles=(SUBGOAL,))
    if getattr(args, "observed", None) is not None:
        observed = read_facts(args.observed, "--observed")
        for a in observed:
            sig.check_atom(a, "--observed")
    return sig, rules, state, subgoal, observed


def add_env_source(parser: argparse.ArgumentParser) -> None:
    """--env, and --map (room) or --layout (robot_nav): read back with :func:`env_source`."""
    parser.add_argument("--env", choices=ENVS, required=True, help="which environment")
    parser.add_argument("--map", help="room map: a built-in name (train, test1, test2) or a map file")
    parser.add_argument("--layout", help="robot_nav layout: a built-in name (train, test1, test2) or a JSON file")


def env_source(args) -> str:
    """The --map (room) or --layout (robot_nav) argument of an environment command."""
    from hilp.logic.errors import HilpError

    source = args.map if args.env == "room" else args.layout
    if source is None:
        raise HilpError(f"--env {args.env} needs --{'map' if args.env == 'room' else 'layout'}")
    return source


def load_domain(rules_path: str, signature: Optional[str], allow_scripts: bool = False) -> tuple[Signature, RuleFile]:
    sig = Signature.from_file(default_signature_path(rules_path, signature))
    return sig, load_rules(rules_path, sig, allow_scripts=allow_scripts)


def read_facts(spec: str, what: str = "--state"):
    """ASP facts given inline (``"connect(1,2). reach_room(1)."``) or as ``@file.lp``."""
    if spec.startswith("@"):
        path = Path(spec[1:])
        try:
            text, origin = path.read_text(encoding="utf-8"), str(path)
        except OSError as err:
            raise InputError(str(path), f"cannot read facts: {err.strerror}") from None
    else:
        text, origin = spec, what
    parsed = parse_program(text, origin)
    atoms = []
    for part, clauses in parsed.parts.items():
        for c in clauses:
            if c.body or not c.head.is_ground():
                raise InputError(f"{origin}:{c.line}" if c.line else origin, f"expected ground facts, got {c}")
            atoms.append(c.head)
        if part != "base":
            raise InputError(origin, "facts take no #program parts")
    return frozenset(atoms)

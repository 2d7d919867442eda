"""Argument and loading helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional

from hilp.logic.errors import HilpError, InputError
from hilp.logic.parse import parse_program
from hilp.logic.rulefile import SIGNATURE_HASH, RuleFile, load_rules, signature_hash
from hilp.logic.signature import Signature

SEED_MAX = 2**32 - 1


def seed(text: str) -> int:
    """argparse type of ``--seed``: a whole number in [0, 2**32 - 1] (what every generator takes)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a seed is a whole number, got {text!r}") from None
    if not 0 <= value <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"a seed lies in [0, {SEED_MAX}], got {text if len(text) < 40 else text[:37] + '...'}")
    return value


def at_least(low: int):
    """argparse type: a whole number no smaller than ``low``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {value}")
        return value

    return parse


def between(low: float, high: float):
    """argparse type: a number in [low, high]."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"a number in [{low:g}, {high:g}], got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"a number in [{low:g}, {high:g}], got {text!r}")
        return value

    return parse


def world_inputs(world) -> list:
    """The file a --world names, if it names one (an output must never be it)."""
    return [world] if isinstance(world, str) and Path(world).exists() else []


def add_signature(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--signature", metavar="SIG", help="signature file (default: signature.lp beside the rule file)")


def add_allow_scripts(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--allow-scripts",
        action="store_true",
        help="let rule files use #script and #include (clingo would run the code; off by default)",
    )


def add_rule_query(parser: argparse.ArgumentParser, subgoal_help: str, *, subgoal: bool = True, observed: bool = True) -> None:
    """RULES, --state, and (for one-step commands) --subgoal and --observed; plus --signature and --allow-scripts."""
    parser.add_argument("rules", metavar="RULES", help="rule file (.lp)")
    parser.add_argument("--state", required=True, metavar="FACTS", help="the current state: ASP facts, or @file.lp")
    if subgoal:
        parser.add_argument("--subgoal", required=True, metavar="ATOM", help=subgoal_help)
    if subgoal and observed:
        parser.add_argument("--observed", metavar="FACTS", help="what is observed on arrival (properties of S'); default: the properties known in the state")
    add_signature(parser)
    add_allow_scripts(parser)


def load_query(args) -> tuple:
    """(signature, rules, state, subgoal, observed) from :func:`add_rule_query`'s arguments, all checked."""
    from hilp.logic.errors import Where
    from hilp.logic.signature import PROPERTY, SUBGOAL
    from hilp.logic.transitions import check_state, read_atom

    sig, rules = load_domain(args.rules, args.signature, args.allow_scripts)
    state = read_facts(args.state, "--state")
    check_state(state, sig, "--state")
    subgoal = observed = None
    if getattr(args, "subgoal", None) is not None:
        text = args.subgoal.strip()
        subgoal = read_atom(text[:-1] if text.endswith(".") else text, Where("--subgoal"))  # "reach_room(2)." as --goal takes it
        sig.check_atom(subgoal, "--subgoal", roles=(SUBGOAL,))
    if getattr(args, "observed", None) is not None:
        observed = read_facts(args.observed, "--observed")
        for a in observed:
            sig.check_atom(a, "--observed", roles=(PROPERTY,))
    return sig, rules, state, subgoal, observed


def add_env_source(parser: argparse.ArgumentParser, *, required: bool = True, default: Optional[str] = None) -> None:
    """--env (any registered domain) and --world (aliases --map, --layout): read back with :func:`env_source`."""
    from hilp.agents import domain

    help_env = "the domain (environment): " + ", ".join(domain.names()) + (f" (default {default})" if default else "")
    parser.add_argument("--env", required=required and default is None, default=default, metavar="NAME", help=help_env)
    parser.add_argument("--world", "--map", "--layout", dest="world", metavar="NAME|FILE", help="the world inside the domain: " + "; ".join(_world_help()) + " (default: the domain's default world)")


def _world_help() -> list:
    from hilp.agents import domain

    out = []
    for name in domain.names():
        try:
            out.append(domain.domain_class(name).world_help)
        except HilpError as err:  # a broken plug-in must not break every command's --help
            out.append(f"{name}: cannot be loaded ({err})")
    return out


def env_source(args):
    """The domain class of ``--env`` and the world of ``--world`` (the domain's default when not given)."""
    from hilp.agents import domain

    cls = domain.domain_class(args.env)
    return cls, cls.default_world if args.world is None else args.world


def load_domain(rules_path: str, signature: Optional[str], allow_scripts: bool = False) -> tuple[Signature, RuleFile]:
    sig = Signature.from_file(signature_path(rules_path, signature))
    return sig, load_rules(rules_path, sig, allow_scripts=allow_scripts)


SIGNATURE_LINE = "% signature: "
"""How a rule file names its signature in its header comment: a path (absolute, or relative to the
rule file's folder) or the name of a registered domain. ``hilp induce`` and ``hilp train`` write it."""


def resolve_signature(spec: str, what: str = "--signature", base: Optional[Path] = None) -> Path:
    """A signature file, or the shipped signature of the registered domain ``spec``."""
    from hilp.agents import domain

    path = Path(spec)
    if path.is_file():
        return path
    if base is not None and not path.is_absolute() and (base / path).is_file():
        return base / path
    names = domain.names()
    if spec in names:
        return domain.domain_class(spec).rules_dir() / "signature.lp"
    raise InputError(what, f"{spec!r} is neither a signature file nor a registered domain ({', '.join(names)})")


def signature_path(rules_path: str, given: Optional[str] = None) -> Path:
    """``--signature`` (a file or a domain name), else ``signature.lp`` beside the rule file, else the
    signature its header names (:data:`SIGNATURE_LINE`); an error naming all three if none."""
    if given is not None:
        return resolve_signature(given)
    beside = Path(rules_path).with_name("signature.lp")
    if beside.is_file():
        return beside
    spec, digest = _header_signature(Path(rules_path))
    if spec is not None:
        path = resolve_signature(spec, f"{rules_path}: its header's signature line", Path(rules_path).parent)
        if digest is not None and digest != signature_hash(path):
            print(f"{rules_path}: warning: the signature {path} has changed since these rules were written "
                  f"(sha256 {digest[:12]}… in the header); pass --signature to choose one", file=sys.stderr)
        return path
    raise InputError(str(rules_path), f"no signature: pass --signature SIG (a file or a domain name), put signature.lp beside the rule file, or name it in the header ('{SIGNATURE_LINE}SIG')")


def _header_signature(path: Path, max_lines: int = 40) -> tuple:
    """(SPEC, sha256) of the first ``% signature: SPEC`` line among the file's leading comments and
    the ``% signature-sha256: HEX`` line after it (None where there is none)."""
    spec = digest = None
    try:
        with path.open("r", encoding="utf-8", errors="replace") as h:
            for _ in range(max_lines):
                line = h.readline(4096)
                if not line or not line.startswith("%"):
                    break
                if spec is None and line.startswith(SIGNATURE_LINE):
                    spec = line[len(SIGNATURE_LINE):].strip() or None
                elif spec is not None and line.startswith("% " + SIGNATURE_HASH):
                    digest = line[len(SIGNATURE_HASH) + 2:].strip().lower() or None
                    break
    except OSError:
        return None, None
    return spec, digest


def read_facts(spec: str, what: str = "--state"):
    """ASP facts given inline (``"connect(1,2). reach_room(1)."``) or as ``@file.lp``."""
    if spec.startswith("@"):
        from hilp.logic.fileio import read_text

        path = Path(spec[1:])
        text, origin = read_text(path, "facts file"), str(path)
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

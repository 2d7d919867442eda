"""The ``hilp`` command line: one subcommand per module in :mod:`hilp.commands`.

Each command module defines ``NAME``, ``HELP`` (one line), ``DESCRIPTION``, ``add_arguments(parser)``
and ``run(args) -> int``. User mistakes (:class:`hilp.logic.errors.HilpError`) print as one line on
stderr with exit code 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import pkgutil
import sys
from typing import Optional, Sequence

from hilp import __version__

# The order `hilp --help` lists subcommands in; any other module of hilp.commands comes after.
ORDER = ("induce", "check", "simulate", "plan", "explain", "record", "render", "train", "demo")


def command_names() -> list[str]:
    import hilp.commands

    found = {m.name for m in pkgutil.iter_modules(hilp.commands.__path__) if not m.name.startswith("_")}
    return [n for n in ORDER if n in found] + sorted(found - set(ORDER))


def build_parser(only: Optional[str] = None) -> argparse.ArgumentParser:
    """The whole parser; with ``only``, the arguments of that one subcommand alone are built (the
    others keep their one-line help), so a command imports what it needs and nothing more —
    ``hilp record`` never imports torch."""
    parser = argparse.ArgumentParser(
        prog="hilp",
        description=(
            "Interpretable model-based hierarchical RL: learn symbolic transition rules (clingo .lp "
            "files) from transition logs, check and simulate them, and train agents that use them."
        ),
        epilog="Rule files follow docs/rule-files.md; logs follow docs/transition-logs.md. "
        "Run 'hilp COMMAND --help' for a command's options.",
    )
    parser.add_argument("--version", action="version", version=f"hilp {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress details on stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands")
    for name in command_names():
        module = importlib.import_module(f"hilp.commands.{name}")
        p = sub.add_parser(name, help=module.HELP, description=module.DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter)
        if only is None or name == only:
            module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    from hilp.logic.errors import HilpError

    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(next((a for a in argv if not a.startswith("-")), None))
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args._run(args) or 0)
    except HilpError as err:
        print(f"hilp {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hilp {args.command}: interrupted", file=sys.stderr)
        return 130

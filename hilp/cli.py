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
ORDER = ("induce", "check", "lint", "show", "diff", "simulate", "export", "plan", "explain", "record", "render", "train", "sweep", "report", "eval", "demo")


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
        allow_abbrev=False,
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
    commands = parser.commands = {}  # name -> its parser, for errors in the command's own usage
    for name in command_names():
        module = importlib.import_module(f"hilp.commands.{name}")
        p = sub.add_parser(name, help=module.HELP, description=module.DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter, allow_abbrev=False)
        commands[name] = p
        if only is None or name == only:
            module.add_arguments(p)
            p.add_argument("--limit", action="append", default=[], metavar="NAME=N", help=_LIMIT_HELP)
        p.set_defaults(_run=module.run)
    return parser


_LIMIT_HELP = "raise (or lower) a bound on what the inputs may ask for; repeatable; see docs/untrusted-input.md"
# Commands that ground programs over user input in this process: they run under the memory bound.
GROUNDING = ("check", "simulate", "plan", "explain")


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run one command; ``argv`` None means this process is ``hilp`` itself (then the memory bound
    applies: it is process-wide and cannot be lifted again, so in-process callers go without)."""
    from hilp.logic import limits
    from hilp.logic.errors import HilpError

    own_process = argv is None
    argv = list(sys.argv[1:] if argv is None else argv)
    # Build only the named command's arguments ("": none, for --help and --version): a command
    # imports what it needs and nothing more.
    parser = build_parser(next((a for a in argv if not a.startswith("-")), ""))
    given = frozenset(a.split("=", 1)[0] for a in argv if a.startswith("--"))  # flags on the command line, for --config
    for p in parser.commands.values():
        p.given = given
    args, unknown = parser.parse_known_args(argv)
    if unknown:
        (parser.commands.get(args.command) or parser).error(f"unrecognized arguments: {' '.join(unknown)}")
    if args.command is None:
        parser.print_help()
        return 2
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    before = limits.current()
    try:
        limits.configure(limits.from_flags(args.limit))
        if own_process and args.command in GROUNDING:
            _bound_time(args.command, limits.current().seconds)  # its thread first: it needs memory to start
            _bound_memory(limits.current().memory_mb)
        args.own_process = own_process  # process-wide choices (the collector) are a command's only then
        code = int(args._run(args) or 0)
        sys.stdout.flush()  # here, not at exit, so that a closed pipe is caught below
        return code
    except HilpError as err:
        print(f"hilp {args.command}: error: {_one_line(str(err))}", file=sys.stderr)
        return 2
    except MemoryError:
        bound = limits.current().memory_mb
        print(f"hilp {args.command}: error: out of memory (the limit memory_mb={bound}; raise it with --limit memory_mb=N)", file=sys.stderr)
        return 2
    except RecursionError:
        print(f"hilp {args.command}: error: the input is nested too deeply to read", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hilp {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (hilp check ... | head -1): stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    finally:
        limits.configure(before)


def _one_line(text: str) -> str:
    return " ".join(text.split()) if "\n" in text else text


def _bound_time(command: str, seconds: int) -> None:
    """End this process with one line and exit 2 after ``seconds``: clingo grounds in C with the
    interpreter lock released, so a watchdog thread runs even while a grounding never returns.
    Only commands that write nothing run under it (nothing can be left half-written)."""
    if seconds <= 0:
        return
    import os
    import threading

    def stop() -> None:
        print(f"hilp {command}: error: stopped after {seconds} s, the limit seconds={seconds} (raise it with --limit seconds=N)", file=sys.stderr, flush=True)
        os._exit(2)

    timer = threading.Timer(seconds, stop)
    timer.daemon = True
    timer.start()


def _bound_memory(megabytes: int) -> None:
    """Cap this process's address space, so that a grounding too large ends in MemoryError."""
    if megabytes <= 0:
        return
    try:
        import resource
    except ImportError:  # not on this platform
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    want = megabytes * 2**20
    if hard != resource.RLIM_INFINITY:
        want = min(want, hard)
    if soft == resource.RLIM_INFINITY or soft > want:
        resource.setrlimit(resource.RLIMIT_AS, (want, hard))

"""``hilp induce``: learn a rule file from a transition log."""

from __future__ import annotations

import gc
import sys
import time

NAME = "induce"
HELP = "learn transition rules (a rule file) from a transition log"
DESCRIPTION = """\
Reads LOG (JSON Lines, docs/transition-logs.md) and learns, by refinement-based differentiable ILP
(docs/induce.md), a rule file in the contract of docs/rule-files.md: precondition rules for the
subgoal predicate and effect rules (adds and deletes) for each event predicate of the signature.
Each learned clause carries a comment with its trained weight and coverage on the log. A seeded share
of the log (--holdout, by episode) is kept out of training and decides between the programs the
trained weights say; the rules are then replayed (as `hilp check` does) on the training part and on
the held-out part, and both accuracies printed. A target with no positive
example is reported and gets no rule. The output is written atomically, and not at all on failure.
The same log, signature and seed give the same file, byte for byte.

examples:
  hilp induce rules/room/example.jsonl --signature rules/room/signature.lp -o learned.lp
  hilp induce room_train.jsonl --signature rules/room/signature.lp -o room.lp --seed 3
"""


def add_arguments(p) -> None:
    from hilp.commands._common import at_least, between, seed

    p.add_argument("log", metavar="LOG", help="transition log (.jsonl)")
    p.add_argument("--signature", metavar="SIG", required=True, help="signature of the domain: a .lp file, or a registered domain's name (room, robot_nav, ...) for its shipped one")
    p.add_argument("-o", "--output", metavar="RULES", required=True, help="rule file to write (.lp)")
    p.add_argument("--seed", type=seed, default=0, help="random seed of the search sample and the weights (default 0)")
    p.add_argument("--rounds", type=at_least(1), default=None, metavar="N", help="refine-and-retrain rounds per target (default 3)")
    p.add_argument("--holdout", type=between(0.0, 0.9), default=0.2, metavar="F", help="share of the log kept out of training, by episode when it has five or more, to choose between programs and report held-out accuracy (default 0.2; 0: none)")
    p.add_argument("--tolerance", type=between(0.0, 0.5), default=None, metavar="F", help="a precondition clause drops a body item whose only use is to exclude failures weighing at most this share of its positives, and no more of them than the clause's own failure rate makes likely (a logged failure may be noise: docs/induce.md); 0: only items that change nothing (default 0.05)")
    p.add_argument("--workers", type=at_least(1), default=None, metavar="N", help="processes the learning uses: targets learned side by side, a search's sample grounded in parts, a long log's coverage in chunks; the rules do not depend on it (default: every core)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def run(args) -> int:
    from dataclasses import replace

    from tqdm import tqdm

    from hilp.commands._common import resolve_signature
    from hilp.learner.induce import Settings, induce
    from hilp.logic.fileio import check_output
    from hilp.logic.rulefile import signature_header, write_rules
    from hilp.logic.signature import Signature
    from hilp.logic.transitions import read_log

    signature = resolve_signature(args.signature)
    check_output(args.output, [args.log, str(signature)])
    start = time.perf_counter()
    sig = Signature.from_file(signature)
    # The log's objects (millions on a long log) live until the command ends and hold no cycles:
    # the cycle collector is kept from walking them while they are read, and, when this process is
    # `hilp` itself, ever after (freeze; an in-process caller's objects are left as they are).
    collecting = gc.isenabled()
    gc.disable()
    try:
        transitions = read_log(args.log, sig)
    finally:
        if collecting:
            gc.enable()
    if getattr(args, "own_process", False):
        gc.freeze()
    import os

    workers = args.workers or os.cpu_count() or 1
    settings = Settings(seed=args.seed, holdout=args.holdout, workers=workers)
    if args.rounds is not None:
        settings = replace(settings, rounds=args.rounds)
    if args.tolerance is not None:
        settings = replace(settings, tolerance=args.tolerance)
    bar = tqdm(total=1 + 2 * len(sig.events), desc="targets", unit="target", file=sys.stderr, disable=True if args.quiet else None, leave=False)

    def progress(message: str) -> None:
        if " clauses from " in message or message.endswith("no rule"):
            bar.update(1)
        bar.set_postfix_str(message[:60])

    try:
        result = induce(transitions, sig, settings, progress)
    finally:
        bar.close()
    header = (
        f"Transition rules learned by `hilp induce` from {args.log} ({len(transitions)} transitions),\n"
        f"seed {args.seed}. Contract: docs/rule-files.md.\n"
        f"{signature_header(str(signature.resolve()), signature)}"
        "Each clause: its trained weight, and the positives it covers / the negatives it wrongly covers in the\n"
        f"training part of the log{'' if result.held_out is None else f' ({result.held_transitions} transitions held out)'}."
    )
    write_rules(args.output, result.rules, header)
    c = result.check
    print(f"log: {args.log} ({len(transitions)} transitions, {c.successes} successful)")
    for t in result.tasks:
        if t.note:
            print(f"  {t.target}: {t.note}")
        else:
            print(
                f"  {t.target}: {len(t.clauses)} clause(s); {t.examples} examples in {t.worlds} distinct worlds, {t.candidates} candidates, "
                f"{t.epochs} epochs, {t.rounds} refinement round(s); after training {t.pruned} clause(s) pruned, {t.reduced} body item(s) dropped"
                + (f", {t.rewritten} clause(s) swapped for a simpler one deriving the same" if t.rewritten else "")
            )
            if t.search:
                print(f"    widened search: {t.search}")
    print(f"candidates generated: {result.candidates}; epochs: {result.epochs}")
    h = result.held_out
    where = f"training part ({c.transitions})" if h is not None else "the log"
    print(f"precondition accuracy on {where}: {c.precondition_accuracy:.4f} ({c.precondition_correct}/{c.transitions})", end="")
    print(f"; held out ({h.transitions}): {h.precondition_accuracy:.4f} ({h.precondition_correct}/{h.transitions})" if h is not None else "")
    print(f"next-state accuracy on {where}:   {c.next_state_accuracy:.4f} ({c.next_state_correct}/{c.successes})", end="")
    print(f"; held out: {h.next_state_accuracy:.4f} ({h.next_state_correct}/{h.successes})" if h is not None else "")
    print(f"wrote {args.output} ({len(result.rules.precondition)} precondition, {len(result.rules.effect)} effect rules) in {time.perf_counter() - start:.1f} s (learning {result.seconds:.1f} s)")
    return 0

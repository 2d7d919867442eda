"""``hilp report``: steps to a success criterion per agent and world, with plots, from sweep folders."""

from __future__ import annotations

NAME = "report"
HELP = "tables (Markdown, CSV) and plots of env steps to 90 %% success per agent and world, from hilp sweep folders"
DESCRIPTION = """\
Reads the runs of one or more hilp sweep folders and writes, into --out (default: the first DIR):
report.md (the table, also printed), report.csv (one row per run), and curves.png / curves.svg
(success against env steps, mean ± sd band per agent, one panel per world).

The criterion RATE@WINDOW (default 0.9@20) is met at the first real episode after which the last
WINDOW real episodes succeeded at a rate of at least RATE; a run's env steps to it are its
cumulative env steps there (option pre-training included). A run that never meets it is censored:
its total steps stand as a bound ("> N"), means that include one are marked "≥", and ratios to the
--baseline agent are "≤" or "≥" accordingly (none when both sides are censored).

examples:
  hilp report runs/room --baseline hdqn --baseline sdrl
  hilp report runs/room runs/room-transfer --world test1 --world test2 --baseline ilp
  hilp report runs/room-subtasks --metric subtask_success_rate
  hilp report runs/nav --metric eval            # runs trained with --eval-every 10
  hilp report runs/room --criterion 0.8@10 --out runs/room/report-80
"""


def add_arguments(p) -> None:
    from hilp.agents.report import METRICS

    p.add_argument("dirs", nargs="+", metavar="DIR", help="hilp sweep output folders")
    p.add_argument("--criterion", default="0.9@20", metavar="RATE@WINDOW", help="success criterion (default 0.9@20: 90 %% of the last 20 real episodes)")
    p.add_argument("--baseline", action="append", default=[], metavar="AGENT", help="an agent (a cell name, as the table shows it) whose mean the others are divided by (repeatable: a column each)")
    p.add_argument("--world", action="append", default=[], metavar="WORLD", help="only these worlds, as ENV:WORLD or WORLD (repeatable; default all)")
    p.add_argument("--agent", action="append", default=[], metavar="AGENT", help="only these agents (repeatable; default all)")
    p.add_argument("--metric", choices=METRICS, default="success", help="what the plot shows: success (windowed over the real episodes, the default), subtask_success_rate, or eval (the greedy evaluation episodes of runs trained with --eval-every: the paper's form)")
    p.add_argument("--out", "-o", metavar="DIR", help="where the files go (default: the first DIR)")


def run(args) -> int:
    from hilp.agents import report
    from hilp.logic.errors import InputError
    from hilp.logic.fileio import atomic_write_text, check_output_folder

    c = report.Criterion.parse(args.criterion)
    out = check_output_folder(args.out or args.dirs[0])
    runs, missing = report.load_runs(args.dirs)
    known = sorted({r.world for r in runs})
    worlds = set()
    for w in args.world:  # ENV:WORLD, or WORLD alone
        match = [k for k in known if k == w or k.split(":", 1)[1] == w]
        if not match:
            raise InputError("--world", f"no runs on {w!r}; the worlds are {', '.join(known)}")
        worlds.update(match)
    wanted = lambda world, group: (not worlds or world in worlds) and (not args.agent or group in args.agent)  # noqa: E731
    runs = [r for r in runs if wanted(r.world, r.group)]
    missing = [m for m in missing if wanted(m[1], m[2])]
    if not runs:
        raise InputError(args.dirs[0], "no run has logged a real episode yet" + (" (among the worlds and agents asked for)" if args.world or args.agent else ""))
    rows = report.summarise(runs, c, tuple(args.baseline))
    text = report.markdown(rows, c, tuple(args.baseline), missing)
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / "report.md", text)
    atomic_write_text(out / "report.csv", report.csv_text(rows, c))
    figures = report.plot(rows, c, args.metric, out / "curves")
    print(text, end="")
    print(f"\nwrote {out / 'report.md'}, {out / 'report.csv'}, " + ", ".join(str(f) for f in figures))
    return 0

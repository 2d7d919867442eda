"""``hilp sweep``: a grid of ``hilp train`` runs (worlds, agents, seeds, settings) from one TOML file."""

from __future__ import annotations

import time
from pathlib import Path

NAME = "sweep"
HELP = "run a grid of hilp train runs (worlds, agents, seeds, any setting) from a TOML config; resumable"
DESCRIPTION = """\
Runs every cell of a sweep configuration as a hilp train run in a folder of its own under DIR:
DIR/<env>-<world>/<name>/seed-<seed> (more levels when the grid varies other settings), and writes
DIR/sweep.json (the cells) and each cell's cell.json (its settings) and train.log. Finished cells are
skipped and unfinished ones resumed from their checkpoints, so a killed sweep completes on restart
with the same files as an uninterrupted one. hilp report DIR makes the tables and plots.

CONFIG is a TOML file or the name of a configuration shipped with hilp (--list shows them):

  description = "ilp against the baselines on three maps"
  [train]                        # settings every cell shares: hilp train's flags without "--"
  env = "room"
  episodes = 150
  [grid]                         # one cell per combination
  world = ["train", "test1", "test2"]
  agent = ["ilp", "hdqn", "sdrl"]
  seed = [0, 1, 2, 3, 4]
  [[variant]]                    # optional named settings, crossed with the grid
  name = "ilp+rules"
  agent = "ilp"
  rules = { sweep = "room", world = "train", name = "ilp" }   # that sweep's cell, same seed

A reference { sweep = DIR, ... } names another sweep's folder, relative to the parent of --out, and
the values that pick one of its cells (the seed is the cell's own); that cell must have finished.
docs/experiments.md describes the format and the shipped experiments.

examples:
  hilp sweep room --out runs/room --jobs 2
  hilp sweep room-transfer --out runs/room-transfer        # after runs/room (beside it)
  hilp sweep my.toml --out runs/my --set episodes=20 --dry-run
  hilp sweep room --out /shared/runs/room --ray auto        # cells as Ray tasks on a running cluster
"""


def add_arguments(p) -> None:
    from hilp.commands._common import at_least

    p.add_argument("config", nargs="?", metavar="CONFIG", help="sweep configuration: a .toml file or a shipped name (see --list)")
    p.add_argument("--out", "-o", metavar="DIR", help="output folder of the sweep (required unless --list)")
    p.add_argument("--jobs", "-j", type=at_least(1), default=1, metavar="N", help="cells run at the same time on this machine (default 1)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run the cells as Ray tasks, one CPU each, on the cluster at ADDRESS ('auto': the running one; none: a local Ray); needs pip install 'hilp[ray]'")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a [train] setting for every cell (repeatable), e.g. --set episodes=20")
    p.add_argument("--dry-run", action="store_true", help="list the cells and their hilp train commands; run nothing")
    p.add_argument("--list", action="store_true", help="list the configurations shipped with hilp")


def shipped() -> dict:
    """{name: path} of the configurations in hilp's experiments folder."""
    from importlib import resources

    try:
        root = resources.files("hilp.experiments")
    except ModuleNotFoundError:
        return {}
    return {Path(str(f)).stem: Path(str(f)) for f in root.iterdir() if str(f).endswith(".toml")}


def config_path(spec: str):
    from hilp.logic.errors import InputError

    path = Path(spec)
    if path.is_file():
        return path
    found = shipped()
    if spec in found:
        return found[spec]
    raise InputError(spec, f"no such file, nor a shipped configuration ({', '.join(sorted(found)) or 'none'})")


def parse_set(items: list) -> dict:
    """``--set KEY=VALUE``: the value read as TOML (numbers, true/false, "strings"), else as text."""
    import sys

    from hilp.logic.errors import InputError

    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    out = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise InputError("--set", f"expected KEY=VALUE, got {item!r}")
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            value = text
        out[key.strip()] = value
    return out


def run(args) -> int:
    import sys

    from hilp.agents import sweep as runner
    from hilp.agents import sweep_config
    from hilp.logic.errors import InputError

    if args.list:
        for name, path in sorted(shipped().items()):
            desc = sweep_config.load(path, strict=False).description
            print(f"{name:22s} {desc}")
        return 0
    if args.config is None:
        raise InputError("CONFIG", "name a sweep configuration (a .toml file, or one of hilp sweep --list)")
    if args.out is None:
        raise InputError("--out", "name the sweep's output folder")
    from hilp.logic.fileio import check_output_folder

    out = check_output_folder(args.out)
    sweep = sweep_config.load(config_path(args.config), str(out), parse_set(args.set), strict=not args.dry_run)
    if args.dry_run:
        for cell in sweep.cells:
            state = "finished" if sweep_config.finished(out / cell.dir, cell.episodes) else f"{sweep_config.progress_of(out / cell.dir)}/{cell.episodes}"
            print(f"{cell.dir}  [{state}]  hilp train {' '.join(cell.argv())} --out {out / cell.dir}")
        print(f"{len(sweep.cells)} cells")
        return 0
    t0 = time.monotonic()

    def say(line: str) -> None:
        print(f"hilp sweep: {line}", file=sys.stderr, flush=True)

    codes = runner.run(sweep, out, jobs=args.jobs, ray_address=args.ray or None, use_ray=args.ray is not None, report=say)
    failed = sorted(d for d, rc in codes.items() if rc != 0)
    minutes = (time.monotonic() - t0) / 60
    if failed:
        print(f"{len(failed)} of {len(sweep.cells)} cells failed ({minutes:.1f} min): {', '.join(failed)}; each cell's train.log says why; run the same command again to resume")
        return 1
    print(f"{len(sweep.cells)} cells finished in {out} ({len(codes)} run now, {minutes:.1f} min); hilp report {out} makes the tables and plots")
    return 0

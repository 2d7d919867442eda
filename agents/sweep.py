"""Running a sweep: every cell a ``hilp train`` process in its own folder, locally or as Ray tasks.

:func:`run` writes ``OUT/sweep.json`` (the configuration resolved into cells), then for each cell
``OUT/<cell>/cell.json`` (its settings and ``hilp train`` argv) and starts ``hilp train ...
--out OUT/<cell> --resume`` in a process of its own, at most ``jobs`` at a time. A cell whose
checkpoint holds all its episodes is skipped; any other resumes from its checkpoint (``hilp train
--resume`` cuts its logs back to it), so a sweep killed at any moment completes on restart with
the same files as one never interrupted.

Safety against a kill of the sweep itself: each cell process asks the kernel to be killed when its
parent dies (Linux ``PR_SET_PDEATHSIG``), and holds an exclusive lock on ``OUT/<cell>/.lock`` while
it trains, so a restarted sweep never trains a cell while a stray process of the old one still
writes there; ``OUT/.sweep.lock`` keeps two sweeps off one folder. A cell's stdout and stderr go
to ``OUT/<cell>/train.log``.

``ray``: the same cells, each the same process started by a Ray task (one CPU each) on the cluster
at ``address`` (``ray.init(address=...)``; None: a local Ray). The output folder must be one every
node sees (a shared file system). No scheduler of hilp's own beyond the local pool.
"""

from __future__ import annotations

import fcntl
import json
import logging
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable, Optional

from hilp.logic.errors import HilpError, OutputError
from hilp.logic.fileio import atomic_write_text

from .sweep_config import Cell, Sweep, finished, progress_of

log = logging.getLogger(__name__)

BOOT = "import sys; from hilp.agents.sweep import cell_main; sys.exit(cell_main(sys.argv[1:]))"
RAY_HINT = "Ray is an optional extra: pip install 'hilp[ray]' (or pip install ray)"


def cell_main(argv: list) -> int:
    """The process of one cell: ``PARENT_PID CELL_DIR TRAIN_ARGV...``. Dies with its parent, locks
    the cell folder, then runs ``hilp train``."""
    parent, folder, rest = int(argv[0]), Path(argv[1]), argv[2:]
    _die_with_parent()
    if os.getppid() != parent:  # the sweep died before the line above took effect
        return 1
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / ".lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # waits for a stray process of a killed sweep to be gone
        from hilp.cli import main

        return main(["train", *rest, "--out", str(folder), "--resume", "--no-progress"])


def _die_with_parent() -> None:
    if not sys.platform.startswith("linux"):
        return
    import ctypes
    import signal

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # no prctl: the cell lock still keeps two writers apart
        pass


def command(cell: Cell, out: Path) -> list:
    return [sys.executable, "-c", BOOT, str(os.getpid()), str(out / cell.dir), *cell.argv()]


def prepare(sweep: Sweep, out: Path) -> list:
    """Write ``sweep.json`` and every cell's ``cell.json``; refuse a folder whose cells ran with
    other settings. The cells still to run, in order."""
    for cell in sweep.cells:  # every check first: a refused sweep writes nothing
        folder = out / cell.dir
        spec = folder / "cell.json"
        mine = cell.to_json()
        if spec.is_file():
            try:
                old = json.loads(spec.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                old = None
            if old is not None and _comparable(old) != _comparable(mine):
                raise OutputError(f"{folder}: was run with other settings ({_diff(old, mine)}); choose another --out or remove it")
        elif folder.exists() and any(folder.iterdir()):
            raise OutputError(f"{folder}: holds files that no sweep wrote; choose another --out")
    todo = []
    for cell in sweep.cells:
        folder = out / cell.dir
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(folder / "cell.json", json.dumps(cell.to_json(), indent=1) + "\n")
        if not finished(folder, cell.episodes):
            todo.append(cell)
    atomic_write_text(out / "sweep.json", json.dumps(sweep.to_json(), indent=1) + "\n")
    return todo


def _comparable(spec: dict) -> dict:
    """A cell's settings (episodes included: the ε schedules run over the whole run)."""
    return dict(spec.get("settings", {}))


def _diff(old: dict, new: dict) -> str:
    a, b = _comparable(old), _comparable(new)
    keys = sorted(set(a) | set(b))
    return ", ".join(f"{k}: {a.get(k)!r} then, {b.get(k)!r} now" for k in keys if a.get(k) != b.get(k))[:300]


class _Lock:
    def __init__(self, path: Path):
        self.path = path

    def __enter__(self):
        self.handle = open(self.path, "a+")
        try:
            fcntl.flock(self.handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self.handle.close()
            raise HilpError(f"{self.path.parent}: another hilp sweep is running on this folder") from None
        return self

    def __exit__(self, *exc):
        self.handle.close()


def run(sweep: Sweep, out, jobs: int = 1, ray_address: Optional[str] = None, use_ray: bool = False,
        report: Optional[Callable[[str], None]] = None) -> dict:
    """Run every unfinished cell of ``sweep`` into ``out``; {cell dir: exit code} of those run.
    ``report`` gets one line per event (a cell started, finished, failed; progress now and then)."""
    out = Path(out)
    say = report or (lambda line: None)
    if use_ray:
        try:
            import ray  # noqa: F401
        except ImportError:
            raise HilpError(f"--ray: {RAY_HINT}") from None
    out.mkdir(parents=True, exist_ok=True)
    with _Lock(out / ".sweep.lock"):
        todo = prepare(sweep, out)
        skipped = len(sweep.cells) - len(todo)
        say(f"{len(sweep.cells)} cells: {skipped} finished already, {len(todo)} to run" + (f" ({sum(progress_of(out / c.dir) > 0 for c in todo)} to resume)" if todo else ""))
        if not todo:
            return {}
        if use_ray:
            return _run_ray(todo, out, ray_address, say, len(sweep.cells), skipped)
        return _run_local(todo, out, jobs, say, len(sweep.cells), skipped)


def _finished_line(cell: Cell, out: Path, rc: int, seconds: float) -> str:
    if rc != 0:
        tail = _tail(out / cell.dir / "train.log")
        return f"{cell.dir}: FAILED (exit {rc}) after {seconds:.0f} s; {out / cell.dir / 'train.log'}: {tail}"
    return f"{cell.dir}: done in {seconds:.0f} s ({_summary(out / cell.dir)})"


def _summary(folder: Path) -> str:
    from .train import read_metrics

    try:
        rows = [r for r in read_metrics(folder / "metrics.csv") if r["model_episode"] == "0"]
    except (OSError, KeyError):
        return "no metrics"
    if not rows:
        return "no episode"
    last = rows[-1]
    return f"{last['real_episode']} real episodes, {int(last['env_steps']):,} env steps, success over the last {min(20, len(rows))} {float(last['success_rate_20']):.2f}"


def _tail(path: Path) -> str:
    try:
        lines = [l for l in path.read_text(encoding="utf-8", errors="replace").splitlines() if l.strip()]
    except OSError:
        return "no log"
    return lines[-1][:300] if lines else "empty log"


def _start(cell: Cell, out: Path) -> subprocess.Popen:
    folder = out / cell.dir
    logf = open(folder / "train.log", "a", encoding="utf-8")
    try:
        return subprocess.Popen(command(cell, out), stdout=logf, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    finally:
        logf.close()


def _run_local(todo: list, out: Path, jobs: int, say, total: int, skipped: int) -> dict:
    pending = list(todo)
    running: dict = {}  # Popen -> (cell, start time)
    codes: dict = {}
    last_note = time.monotonic()
    try:
        while pending or running:
            while pending and len(running) < max(1, jobs):
                cell = pending.pop(0)
                running[_start(cell, out)] = (cell, time.monotonic())
                say(f"[{skipped + len(codes) + len(running)}/{total}] {cell.dir}: started" + (f" (resuming after {progress_of(out / cell.dir)} episodes)" if progress_of(out / cell.dir) else ""))
            time.sleep(0.05)
            for proc in [p for p in running if p.poll() is not None]:
                cell, t0 = running.pop(proc)
                codes[cell.dir] = proc.returncode
                say(_finished_line(cell, out, proc.returncode, time.monotonic() - t0))
            if time.monotonic() - last_note > 60 and running:
                last_note = time.monotonic()
                say("running: " + "; ".join(f"{c.dir} {progress_of(out / c.dir)}/{c.episodes}" for c, _ in running.values()))
    finally:
        for proc in running:  # interrupted (Ctrl-C): the cells stop too; their checkpoints stay
            proc.kill()
            proc.wait()
    return codes


def _run_ray(todo: list, out: Path, address: Optional[str], say, total: int, skipped: int) -> dict:
    import ray

    started_here = not ray.is_initialized()
    if started_here:
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    try:
        task = ray.remote(num_cpus=1)(_ray_cell)
        refs = {task.remote(c.to_json(), str(out)): c for c in todo}
        say(f"{len(refs)} cells submitted to Ray ({'cluster ' + address if address else 'local Ray'})")
        codes: dict = {}
        left = list(refs)
        while left:
            ready, left = ray.wait(left, num_returns=1)
            for ref in ready:
                cell = refs[ref]
                rc, seconds = ray.get(ref)
                codes[cell.dir] = rc
                say(f"[{skipped + len(codes)}/{total}] " + _finished_line(cell, out, rc, seconds))
        return codes
    finally:
        if started_here:
            ray.shutdown()


def _ray_cell(spec: dict, out: str) -> tuple:
    """A Ray task: the cell's ``hilp train`` process, as the local pool starts it. (rc, seconds)."""
    cell = Cell(spec["dir"], spec["name"], spec["env"], spec["world"], spec["seed"], spec["episodes"],
                tuple(tuple(e) for e in spec["extra"]), spec["settings"])
    t0 = time.monotonic()
    proc = _start(cell, Path(out))
    return proc.wait(), time.monotonic() - t0

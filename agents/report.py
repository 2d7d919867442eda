"""``hilp report``: environment steps to a success criterion, per agent and world, from sweep folders.

The criterion (:class:`Criterion`, default ``0.9@20``): the first real episode after which the real
episodes of the last ``window`` (a full window: never fewer) succeeded at a rate of at least
``rate``; a run's *steps to criterion* are its cumulative env steps at that episode. A run that
never meets it is *censored*: its total steps are a lower bound on its steps to criterion.

Per (world, group) — a group is a sweep cell's name with its extra grid settings — the table gives
the runs that met it, their mean ± sd (sample sd), each run's figure, and the mean over all runs
with censored ones counted at their total steps, marked ``≥`` when any is censored. The ratio to the
baseline agent (same world) divides those means: ``=`` when neither side is censored, ``≤`` when only
the baseline is (its true mean is larger), ``≥`` when only this group is, no figure when both are.

The plot has one panel per world: the curve of each run (its windowed success against env steps,
starting at its ``window``-th real episode; with ``--metric eval``, the paper's form: the success
rate of its greedy evaluation episodes, ``eval.csv`` of ``hilp train --eval-every``, against the
env steps of training at each point), averaged over a group's runs with a band of ± one sd
(clipped to [0, 1]); a run that has ended (its episodes played in fewer steps than another's) stays
at its last value.
"""

from __future__ import annotations

import csv
import io
import json
import re
import statistics
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from hilp.logic.errors import InputError

METRICS = ("success", "subtask_success_rate", "eval")


@dataclass(frozen=True)
class Criterion:
    rate: float = 0.9
    window: int = 20

    @classmethod
    def parse(cls, text: str) -> "Criterion":
        m = re.fullmatch(r"\s*([0-9.]+)(%?)\s*@\s*([0-9]+)\s*", text)
        if not m:
            raise InputError("--criterion", f"expected RATE@WINDOW (0.9@20: 90 % of the last 20 real episodes), got {text!r}")
        rate = float(m.group(1)) / (100 if m.group(2) else 1)
        window = int(m.group(3))
        if not 0 < rate <= 1 or window < 1:
            raise InputError("--criterion", f"the rate lies in (0, 1] and the window is at least 1, got {text!r}")
        return cls(rate, window)

    def __str__(self) -> str:
        return f"{self.rate:.0%} of the last {self.window} real episodes"


@dataclass
class RunResult:
    sweep: str
    dir: str
    world: str  # env:world
    group: str
    seed: int
    steps: list  # cumulative env steps after each real episode
    success: list  # 0/1 per real episode
    subtask: list  # subtask success rate after each real episode
    episodes: int  # real episodes the cell was to play
    evals: list = field(default_factory=list)  # (env steps, greedy evaluation success rate) of eval.csv (hilp train --eval-every)
    stopped: bool = False  # its checkpoint says it ended before its episodes (--stop-at, --max-env-steps)

    @property
    def complete(self) -> bool:
        return self.stopped or len(self.steps) >= self.episodes

    @property
    def first_success(self) -> Optional[int]:
        """The first real episode (1-based) that reached the goal, or None."""
        return next((i + 1 for i, s in enumerate(self.success) if s), None)

    def reached(self, c: Criterion) -> Optional[tuple]:
        """(env steps, real episode) where the criterion was first met, or None."""
        for i in range(c.window - 1, len(self.success)):
            if sum(self.success[i - c.window + 1:i + 1]) >= c.rate * c.window - 1e-9:
                return self.steps[i], i + 1
        return None

    def curve(self, c: Criterion, metric: str) -> tuple:
        if metric == "subtask_success_rate":
            return self.steps, self.subtask
        if metric == "eval":
            return [x for x, _ in self.evals], [y for _, y in self.evals]
        xs, ys = [], []
        for i in range(c.window - 1, len(self.success)):
            xs.append(self.steps[i])
            ys.append(sum(self.success[i - c.window + 1:i + 1]) / c.window)
        return xs, ys


def load_runs(dirs: list) -> tuple:
    """(runs, missing): every cell of the sweeps in ``dirs`` that has logged a real episode, and
    (folder, world, group) of those that have not — the cells of ``sweep.json`` and of every ``cell.json`` below DIR."""
    from .sweep_config import finished
    from .train import read_eval, read_metrics

    runs, missing = [], []
    for d in dirs:
        index = Path(d) / "sweep.json"
        if not index.is_file():
            raise InputError(str(d), "not a sweep folder (no sweep.json): hilp report reads what hilp sweep wrote")
        try:
            cells = {c["dir"]: c for c in json.loads(index.read_text(encoding="utf-8"))["cells"]}
        except (ValueError, KeyError, TypeError):
            raise InputError(str(index), "not a sweep index (invalid JSON or no 'cells')") from None
        for spec in sorted(Path(d).rglob("cell.json")):  # cells an earlier configuration ran here too
            try:
                cell = json.loads(spec.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                raise InputError(str(spec), "not a sweep cell file (invalid JSON)") from None
            cells.setdefault(cell.get("dir", ""), cell)
        for cell in cells.values():
            folder = Path(d) / cell["dir"]
            metrics = folder / "metrics.csv"
            rows = []
            if metrics.is_file():
                try:
                    rows = [r for r in read_metrics(metrics) if r["model_episode"] == "0"]
                    rows = [(int(r["env_steps"]), int(r["success"]), float(r["subtask_success_rate"])) for r in rows]
                except (KeyError, ValueError, TypeError):
                    raise InputError(str(metrics), "not a hilp train metrics file") from None
            if not rows:
                missing.append((str(folder), f"{cell['env']}:{cell['world']}", cell.get("group", cell["name"])))
                continue
            evals = []
            if (folder / "eval.csv").is_file():
                evals = [(int(r["env_steps"]), float(r["success_rate"])) for r in read_eval(folder / "eval.csv")]
            runs.append(RunResult(str(d), cell["dir"], f"{cell['env']}:{cell['world']}", cell.get("group", cell["name"]), int(cell["seed"]),
                                  [r[0] for r in rows], [r[1] for r in rows], [r[2] for r in rows], int(cell["episodes"]), evals,
                                  finished(folder, int(cell["episodes"]))))
    return runs, missing


@dataclass
class Row:
    world: str
    group: str
    runs: list
    reached: list  # (seed, steps, episode) of runs that met the criterion
    censored: list  # (seed, total steps) of the others
    ratio: dict = field(default_factory=dict)  # baseline -> (relation, value); value None: both censored

    @property
    def mean_reached(self) -> Optional[float]:
        return statistics.mean(s for _, s, _ in self.reached) if self.reached else None

    @property
    def sd_reached(self) -> Optional[float]:
        return statistics.stdev(s for _, s, _ in self.reached) if len(self.reached) > 1 else (0.0 if self.reached else None)

    @property
    def bound(self) -> float:
        """Mean over all runs, censored ones at their total steps (a lower bound when any is)."""
        return statistics.mean([s for _, s, _ in self.reached] + [s for _, s in self.censored])


def summarise(runs: list, c: Criterion, baselines: tuple = ()) -> list:
    groups: dict = {}
    for r in runs:
        groups.setdefault((r.world, r.group), []).append(r)
    rows = []
    order = list(dict.fromkeys(g for _, g in groups))  # groups in the order the sweeps list them, per world
    for (world, group), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], order.index(kv[0][1]))):
        rs.sort(key=lambda r: r.seed)
        reached, censored = [], []
        for r in rs:
            hit = r.reached(c)
            if hit is None:
                censored.append((r.seed, r.steps[-1]))
            else:
                reached.append((r.seed, hit[0], hit[1]))
        rows.append(Row(world, group, rs, reached, censored))
    for baseline in baselines:
        if not any(r.group == baseline for r in rows):
            raise InputError("--baseline", f"no runs of {baseline!r}; the groups are {', '.join(sorted({r.group for r in rows}))}")
        base = {r.world: r for r in rows if r.group == baseline}
        for row in rows:
            b = base.get(row.world)
            if b is None or b is row:
                continue
            mine, theirs = bool(row.censored), bool(b.censored)
            if mine and theirs:
                row.ratio[baseline] = ("", None)
            else:
                row.ratio[baseline] = ("≤" if theirs else "≥" if mine else "=", row.bound / b.bound)
    return rows


def _n(x: Optional[float]) -> str:
    return "—" if x is None else f"{x:,.0f}"


def markdown(rows: list, c: Criterion, baselines: tuple, missing: list) -> str:
    head = f"Env steps to {c}" + (f"; ratios of means (all runs) to {' and '.join(baselines)} on the same world" if baselines else "")
    lines = [head, "", "| world | agent | reached | env steps to criterion (per seed) | mean ± sd (reached) | mean, all runs | real episodes to criterion | first success (real episode) |"
             + "".join(f" ratio to {b} |" for b in baselines),
             "|---|---|---|---|---|---|---|---|" + "---|" * len(baselines)]
    for row in rows:
        per = {s: f"{st:,}" for s, st, _ in row.reached}
        per.update({s: f"> {st:,}" for s, st in row.censored})
        seeds = " · ".join(per[s] for s in sorted(per))
        eps = " · ".join(str(e) for _, _, e in sorted(row.reached)) or "—"
        first = " · ".join("—" if r.first_success is None else str(r.first_success) for r in row.runs)
        ms = f"{_n(row.mean_reached)} ± {_n(row.sd_reached)}" if row.reached else "—"
        allm = ("≥ " if row.censored else "") + _n(row.bound)
        running = sum(not r.complete for r in row.runs)
        note = f" ({running} unfinished)" if running else ""
        line = f"| {row.world} | {row.group} | {len(row.reached)}/{len(row.runs)}{note} | {seeds} | {ms} | {allm} | {eps} | {first} |"
        for baseline in baselines:
            if baseline not in row.ratio:
                line += " — |" if row.group != baseline else " 1 |"
            else:
                rel, v = row.ratio[baseline]
                line += " no bound (both censored) |" if v is None else f" {rel} {v:.2f} |"
        lines.append(line)
    if any(not r.complete for row in rows for r in row.runs):
        lines += ["", "Unfinished runs (still running, or killed) are included with the episodes they logged."]
    if missing:
        names = [m[0] for m in missing]
        lines += ["", f"{len(names)} cells have no episode yet: " + ", ".join(names[:6]) + (" ..." if len(names) > 6 else "")]
    return "\n".join(lines) + "\n"


def csv_text(rows: list, c: Criterion) -> str:
    h = io.StringIO()
    w = csv.writer(h, lineterminator="\n")
    w.writerow(["world", "agent", "seed", "reached", "env_steps_to_criterion", "real_episodes_to_criterion", "env_steps_total", "real_episodes", "first_success", "criterion"])
    for row in rows:
        hits = {s: (st, e) for s, st, e in row.reached}
        for r in row.runs:
            st, e = hits.get(r.seed, ("", ""))
            w.writerow([row.world, row.group, r.seed, int(r.seed in hits), st, e, r.steps[-1], len(r.steps), r.first_success or "", f"{c.rate}@{c.window}"])
    return h.getvalue()


def plot(rows: list, c: Criterion, metric: str, stem: Path) -> list:
    """One panel per world, mean ± sd per group; ``stem``.png and ``stem``.svg. The files written."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from hilp.logic.fileio import atomic_open

    worlds = sorted({r.world for r in rows})
    fig, axes = plt.subplots(1, len(worlds), figsize=(4.2 * len(worlds), 3.4), squeeze=False, sharey=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    groups = list(dict.fromkeys(r.group for r in rows))  # the sweeps' order: the same color in every panel
    for ax, world in zip(axes[0], worlds):
        for row in (r for r in rows if r.world == world):
            curves = [r.curve(c, metric) for r in row.runs]
            curves = [(np.asarray(x), np.asarray(y)) for x, y in curves if len(x)]
            if not curves:
                continue
            top = max(x[-1] for x, _ in curves)
            grid = np.linspace(0, top, 200)
            vals = np.full((len(curves), len(grid)), np.nan)
            for i, (x, y) in enumerate(curves):
                idx = np.searchsorted(x, grid, side="right") - 1
                ok = idx >= 0  # a run that has ended stays at its last value
                vals[i, ok] = y[idx[ok]]
            have = ~np.isnan(vals).all(axis=0)
            mean = np.nanmean(vals[:, have], axis=0)
            sd = np.nanstd(vals[:, have], axis=0)
            color = colors[groups.index(row.group) % len(colors)]
            ax.plot(grid[have], mean, color=color, label=f"{row.group} (n={len(curves)})")
            ax.fill_between(grid[have], np.clip(mean - sd, 0, 1), np.clip(mean + sd, 0, 1), color=color, alpha=0.2, lw=0)
        if metric == "success":
            ax.axhline(c.rate, color="grey", lw=0.8, ls="--")
        ax.set_title(world, fontsize=10)
        ax.set_xlabel("environment steps")
        ax.set_ylim(-0.02, 1.02)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="lower right")
        else:
            ax.text(0.5, 0.5, "no run has an evaluation (hilp train --eval-every)" if metric == "eval" else f"no run has {c.window} real episodes yet",
                    transform=ax.transAxes, ha="center", fontsize=8, color="grey")
    label = {"success": f"success, last {c.window} real episodes", "subtask_success_rate": "subtask success rate", "eval": "greedy evaluation success rate"}
    axes[0][0].set_ylabel(label[metric])
    fig.tight_layout()
    written = []
    for fmt in ("png", "svg"):
        path = stem.with_suffix(f".{fmt}")
        with atomic_open(path, "wb") as h:
            fig.savefig(h, format=fmt, dpi=110, metadata={"Date": None} if fmt == "svg" else None)
        written.append(path)
    plt.close(fig)
    return written

"""What a ``hilp train`` run logs besides ``metrics.csv``: metrics under the field's names, real and
model episodes apart, TensorBoard event files, and the resolved configuration.

- ``episodes.csv`` (real episodes) and ``model_episodes.csv`` (ilp's episodes in its learned
  model), one row per episode, under SB3/CleanRL-style names (:data:`COLUMNS`): ``global_step`` is
  the cumulative env steps (pre-training included), ``episode`` the count of episodes of the file's
  kind, ``charts/episodic_return`` the episode's return, ``charts/episodic_length`` its env steps
  (every option step; 0 in a model episode), ``charts/high_level_steps`` its subgoal steps,
  ``charts/success`` 1 or 0, ``charts/success_rate`` the success
  rate over the last 20 real episodes (over the episodes so far before the 20th),
  ``charts/SPS`` env steps per wall-clock second of training so far. The same values as
  ``metrics.csv``'s row of the episode (``env_steps``, ``return``, ``high_steps``,
  ``success_rate_20``, ...); ``metrics.csv`` stays as it was.
- With ``--tensorboard``, the same scalars as TensorBoard event files in ``DIR/tb`` (real episodes
  at ``global_step``; model episodes as ``model/...`` at their running count), written with
  ``torch.utils.tensorboard`` — the optional extra ``hilp[tensorboard]``.
- ``losses.csv``: after each real episode (and the model episodes after it), the mean of every loss
  statistic of the updates since the one before, one row per statistic (``global_step``,
  ``episode``, ``name``, ``value``; names as SB3/CleanRL have them): ``losses/option_td_loss`` (a
  DQN option's Huber TD loss), ``losses/policy_loss``, ``losses/value_loss``, ``losses/entropy``,
  ``losses/clipfrac``, ``losses/approx_kl``, ``losses/explained_variance`` (a PPO option's, per
  update), ``losses/high_td_loss`` (the DQN high level's). No row for what did not update (the
  tabular high level, an oracle low level); steps of option pre-training come with episode 1. With
  ``--tensorboard`` the same scalars at ``global_step``.
- ``config.json``: every setting of the run, resolved (defaults included), as ``{flag: value}``
  with hilp train's flag names; ``hilp train --config DIR/config.json`` runs it again.
"""

from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path

from hilp.logic.errors import HilpError, InputError
from hilp.logic.fileio import atomic_write_text

COLUMNS = ("global_step", "episode", "charts/episodic_return", "charts/episodic_length", "charts/high_level_steps", "charts/success",
           "charts/success_rate", "charts/subtask_success_rate", "charts/epsilon", "charts/rules", "charts/SPS", "time/seconds")
REAL, MODEL, LOSSES = "episodes.csv", "model_episodes.csv", "losses.csv"
LOSS_COLUMNS = ("global_step", "episode", "name", "value")

TB_HINT = "TensorBoard logging is an optional extra: pip install 'hilp[tensorboard]' (or pip install tensorboard)"


class LossMeans:
    """The loss statistics of the updates since the last :meth:`take`, by ``losses/`` name."""

    def __init__(self):
        self._sum: dict = {}
        self._n: dict = {}

    def add(self, stats: dict) -> None:
        for name, value in stats.items():
            if value == value:  # NaN (a PPO rollout with no variance to explain) is left out
                self._sum[name] = self._sum.get(name, 0.0) + float(value)
                self._n[name] = self._n.get(name, 0) + 1

    def take(self) -> dict:
        """``{name: mean}`` since the last call, and forget them."""
        out = {name: self._sum[name] / self._n[name] for name in sorted(self._sum)}
        self._sum, self._n = {}, {}
        return out


class EpisodeLog:
    """``episodes.csv`` and ``model_episodes.csv`` (and TensorBoard events) of one run folder."""

    def __init__(self, out, tensorboard: bool = False):
        self.out = Path(out)
        self.tensorboard = tensorboard
        self._writer = None
        self.model_episodes = 0

    def start(self) -> None:
        self.model_episodes = 0
        for name in (REAL, MODEL):
            atomic_write_text(self.out / name, ",".join(COLUMNS) + "\n")
        atomic_write_text(self.out / LOSSES, ",".join(LOSS_COLUMNS) + "\n")

    def resume(self, real: int, model: int) -> None:
        """Cut the files back to what a checkpoint after ``real`` real and ``model`` model episodes had
        logged; files a run of an older hilp never wrote are rebuilt from ``metrics.csv``."""
        if not (self.out / REAL).exists() or not (self.out / MODEL).exists():
            self._rebuild()
        for name, keep in ((REAL, real), (MODEL, model)):
            path = self.out / name
            lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
            if len(lines) < keep + 1:
                raise HilpError(f"{path}: holds {len(lines) - 1} episodes, the checkpoint expects {keep}")
            if len(lines) > keep + 1:
                atomic_write_text(path, "".join(lines[:keep + 1]))
        self.model_episodes = model
        losses = self.out / LOSSES
        if not losses.exists():  # a run of an older hilp: its losses were never logged
            atomic_write_text(losses, ",".join(LOSS_COLUMNS) + "\n")
            return
        lines = losses.read_text(encoding="utf-8").splitlines(keepends=True)
        kept = lines[:1] + [line for line in lines[1:] if _episode_of(line) <= real]
        if len(kept) < len(lines):
            atomic_write_text(losses, "".join(kept))

    def write_losses(self, global_step: int, episode: int, losses: dict) -> None:
        """Append one row per loss statistic (and TensorBoard scalars at ``global_step``)."""
        if not losses:
            return
        with (self.out / LOSSES).open("a", encoding="utf-8", newline="") as h:
            w = csv.writer(h, lineterminator="\n")
            for name, value in losses.items():
                w.writerow([global_step, episode, name, repr(float(value))])
        if self.tensorboard:
            self._writer_or_fail()
            for name, value in losses.items():
                self._writer.add_scalar(name, float(value), global_step)
            self._writer.flush()

    def _rebuild(self) -> None:
        from .train import read_metrics

        self.start()
        rows, last = read_metrics(self.out / "metrics.csv"), 0
        for r in rows:
            r["episode_steps"] = int(r["env_steps"]) - last if r["model_episode"] == "0" else 0
            last = int(r["env_steps"])
        self.write(rows)

    def write(self, rows: list) -> None:
        """Append ``metrics.csv`` rows (dicts of its columns, plus ``episode_steps``: the episode's
        own env steps) to the file of their kind."""
        files, values = {}, []
        try:
            for r in rows:
                model = str(r["model_episode"]) == "1"
                self.model_episodes += model
                values.append((model, _values(r, self.model_episodes)))
                name = MODEL if model else REAL
                if name not in files:
                    files[name] = (self.out / name).open("a", encoding="utf-8", newline="")
                csv.writer(files[name], lineterminator="\n").writerow(values[-1][1])
        finally:
            for h in files.values():
                h.close()
        if self.tensorboard:
            self._events(values)

    def _writer_or_fail(self) -> None:
        if self._writer is None:
            try:
                from torch.utils.tensorboard import SummaryWriter
            except ImportError:
                raise HilpError(f"--tensorboard: {TB_HINT}") from None
            self._writer = SummaryWriter(str(self.out / "tb"))

    def _events(self, values: list) -> None:
        self._writer_or_fail()
        for model, row in values:
            step = row[1] if model else row[0]
            for name, value in zip(COLUMNS[1:], row[1:]):
                self._writer.add_scalar(("model/" if model else "") + name, float(value), step)
        self._writer.flush()

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def check_tensorboard() -> None:
    """Fail at once, before training, when ``--tensorboard`` cannot work."""
    try:
        import tensorboard  # noqa: F401
        from torch.utils.tensorboard import SummaryWriter  # noqa: F401
    except ImportError:
        raise HilpError(f"--tensorboard: {TB_HINT}") from None


def _values(r: dict, model_episodes: int) -> list:
    seconds = float(r["seconds"])
    steps = int(r["env_steps"])
    model = str(r["model_episode"]) == "1"
    return [steps, model_episodes if model else int(r["real_episode"]), r["return"], r["episode_steps"], r["high_steps"],
            r["success"], r["success_rate_20"], r["subtask_success_rate"], r["epsilon"], r["rules"],
            round(steps / seconds, 1) if seconds > 0 else 0.0, r["seconds"]]


# -- the resolved configuration ----------------------------------------------------------------------

def resolved(top: dict, parts: list) -> dict:
    """``{flag: value}``: the run's own settings ``top`` (env, world, agent, ...) and every field of the
    settings dataclasses ``parts`` — (prefix, instance) pairs, nested ones flattened as the flags are."""
    out = {k: v for k, v in top.items() if v is not None}
    for prefix, inst in parts:
        _flatten(inst, prefix, out)
    return out


def _flatten(inst, prefix: str, out: dict) -> None:
    for f in dataclasses.fields(inst):
        value = getattr(inst, f.name)
        name = (prefix + "-" if prefix else "") + f.name.replace("_", "-")
        if dataclasses.is_dataclass(value):
            _flatten(value, name, out)
        elif isinstance(value, (str, int, float, bool)):
            out[name] = value


def write_config(out, config: dict) -> None:
    atomic_write_text(Path(out) / "config.json", json.dumps(config, indent=1) + "\n")


def read_config(path) -> list:
    """A ``config.json`` as ``hilp train`` arguments (``--flag value`` ...)."""
    from hilp.logic.fileio import read_text

    path = Path(path)
    try:
        data = json.loads(read_text(path, "configuration"))
    except json.JSONDecodeError as err:
        raise InputError(f"{path}:{err.lineno}:{err.colno}", f"not a hilp train configuration (invalid JSON: {err.msg})") from None
    if not isinstance(data, dict):
        raise InputError(str(path), "a configuration is a JSON object of {flag: value}")
    argv = []
    for k, v in data.items():
        if not isinstance(v, (str, int, float, bool)):
            raise InputError(str(path), f"{k!r}: a setting is a string, number or boolean, got {type(v).__name__}")
        argv += [f"--{k}", ("true" if v else "false") if isinstance(v, bool) else str(v)]
    return argv


def config_action():
    """The argparse action of ``hilp train --config FILE``: the file's settings, where the command
    line does not give its own (a flag after ``--config`` always wins; one before it wins too —
    ``parser.given``, set by :func:`hilp.cli.main`, names the command line's flags — and, where the
    parser was built elsewhere, when its value differs from the flag's default)."""
    import argparse

    class ConfigAction(argparse.Action):
        def __call__(self, parser, namespace, values, option_string=None):
            actions = {s: a for a in parser._actions for s in a.option_strings}
            try:
                argv = read_config(values)
            except HilpError as err:
                raise argparse.ArgumentError(self, str(err)) from None
            for flag, text in zip(argv[::2], argv[1::2]):
                action = actions.get(flag)
                if action is None or flag in ("--out", "--config", "--resume", "--no-progress", "--tensorboard"):
                    raise argparse.ArgumentError(self, f"{values}: {flag[2:]!r} is not a setting hilp train reads from a configuration")
                if flag in getattr(parser, "given", ()) or getattr(namespace, action.dest, None) != action.default:
                    continue  # given on the command line before --config
                try:
                    value = action.type(text) if action.type else text
                except (ValueError, TypeError, argparse.ArgumentTypeError) as err:
                    raise argparse.ArgumentError(self, f"{values}: {flag[2:]!r}: {err}") from None
                if action.choices is not None and value not in action.choices:
                    raise argparse.ArgumentError(self, f"{values}: {flag[2:]!r}: {value!r} is not one of {', '.join(map(str, action.choices))}")
                setattr(namespace, action.dest, value)
            setattr(namespace, self.dest, values)

    return ConfigAction


def _episode_of(line: str) -> float:
    """The episode of a ``losses.csv`` row; infinity for a row cut short by a kill (dropped on resume)."""
    parts = line.split(",")
    try:
        return int(parts[1]) if len(parts) == len(LOSS_COLUMNS) and line.endswith("\n") else float("inf")
    except ValueError:
        return float("inf")

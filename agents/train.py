"""The training loop behind ``hilp train``: episodes, metrics, rules, curve, checkpoints, resume.

Files in the output folder DIR:

- ``metrics.csv``: one row per episode, real or model (:data:`COLUMNS`); ``env_steps`` is the
  cumulative count of low-level environment steps, every step of every option trial included;
  ``model_episode`` is 1 for an episode played in the learned model (its ``success`` is not a
  real one, and it takes no environment step).
- ``transitions.jsonl``: every real high-level transition, in the transition-log format
  (``docs/transition-logs.md``; ``hilp check DIR/rules.lp DIR/transitions.jsonl`` scores the rules).
- ``rules.lp``: the agent's current rule file (``ilp``), rewritten after every update.
- ``curve.png``: success rate over the last 20 real episodes against environment steps.
- ``checkpoint.json`` + ``checkpoint-<n>.pt``: the whole agent after real episode n — networks,
  optimiser, replay (tensors, for ``torch.load(..., weights_only=True)``), and Q table, subtask
  table, rule-model buffer, RNG states and counters (JSON). The ``.pt`` is written first, the JSON
  that names it last, each atomically, so a kill at any moment leaves a consistent pair.

``resume`` reads the checkpoint, cuts ``metrics.csv`` and ``transitions.jsonl`` back to what it had
logged (rows of an episode that the kill interrupted are dropped; the episode is played again from
the same RNG state), and goes on; a resumed run writes the same files as one never interrupted.
"""

from __future__ import annotations

import csv
import json
import logging
import re
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import torch

from hilp.logic.errors import HilpError, InputError
from hilp.logic.fileio import atomic_open, atomic_write_text
from hilp.logic.rulefile import signature_header

from .hierarchy import AgentConfig, EpisodeResult
from .oracle_option import label as oracle_label

log = logging.getLogger(__name__)

COLUMNS = ("episode", "real_episode", "model_episode", "env_steps", "success", "return", "high_steps",
           "subtask_success_rate", "epsilon", "rules", "success_rate_20", "seconds")
EVAL_COLUMNS = ("real_episode", "env_steps", "success_rate", "episodes", "env_steps_mean", "high_steps_mean", "seconds")
AGENTS = ("ilp", "hdqn", "sdrl")
WINDOW = 20


@dataclass(frozen=True)
class TrainConfig:
    env: str = "room"  # domain: a name registered in the hilp.domains entry point group (room, robot_nav, ...)
    world: str = "train"  # the domain's world: a built-in name or a file (a room map, a robot_nav layout, ...)
    agent: str = "ilp"  # agent: ilp (the paper's method), hdqn or sdrl (baselines)
    episodes: int = 100  # real episodes to train for (model episodes come on top)
    seed: int = 0  # seed of every random choice: the same seed gives the same run
    curve_every: int = 10  # real episodes between redraws of curve.png
    from_run: Optional[str] = None  # a finished run whose rules, options and subtask statistics this one starts from
    option: str = "learned"  # low level: learned (the domain's learned option) or oracle (an ablation: agents/oracle_option.py)
    max_env_steps: int = 0  # stop before the next real episode once the run has taken this many env steps (a cap: the run is then censored; 0: none)
    stop_at: float = 0.0  # stop before --episodes once the success rate over the last 20 real episodes reaches this, after 20 of them (benchmarks that need only the env steps to it; 0: play every episode)
    eval_every: int = 0  # every this many real episodes, greedy evaluation episodes (hilp eval) into eval.csv; their steps are not counted (0: none)
    eval_episodes: int = 32  # ... this many of them, from the same seeded resets every time


def make_agent(cfg: TrainConfig, agent_cfg: AgentConfig, ilp_cfg=None, rules_path: Optional[str] = None, domain_settings=None, sdrl_cfg=None):
    """The agent ``cfg.agent`` on a fresh domain ``cfg.env`` (world ``cfg.world``, ``domain_settings``),
    started from ``rules_path`` (rules only) or from the run ``cfg.from_run`` (rules, options and
    subtask statistics)."""
    from .oracle_option import check_kind, use_oracle

    check_kind(cfg.option)
    agent = _new_agent(cfg, agent_cfg, ilp_cfg, rules_path, domain_settings, sdrl_cfg)
    if cfg.option == "oracle":
        use_oracle(agent, agent_cfg.pretrain)
    if cfg.from_run is not None:
        transfer_from(agent, Path(cfg.from_run))
    return agent


def _new_agent(cfg: TrainConfig, agent_cfg: AgentConfig, ilp_cfg, rules_path, domain_settings, sdrl_cfg):
    from .domain import make

    if cfg.from_run is not None:
        if rules_path is not None:
            raise InputError("--from", "takes the run's rules itself; give --from RUN or --rules FILE, not both")
        run_rules = Path(cfg.from_run) / "rules.lp"
        if cfg.agent == "ilp" and run_rules.is_file():
            rules_path = str(run_rules)
    domain = make(cfg.env, cfg.world, domain_settings)
    rules = text = None
    if rules_path is not None:
        from hilp.logic.fileio import read_text
        from hilp.logic.rulefile import rules_from_text

        text = read_text(Path(rules_path), "rule file")
        rules = rules_from_text(text, domain.signature, str(rules_path))
    if cfg.agent == "ilp":
        from .ilp_agent import ILPAgent, ILPConfig

        agent = ILPAgent(domain, agent_cfg, cfg.seed, ilp_cfg or ILPConfig(), rules, text)
        agent.rules_from = None if rules_path is None else str(Path(rules_path).resolve())
        return agent
    if rules is not None:
        raise InputError("--rules", f"only the ilp agent starts from a rule file, not {cfg.agent!r}")
    if cfg.agent == "hdqn":
        from .hdqn import HDQNAgent

        return HDQNAgent(domain, agent_cfg, cfg.seed)
    if cfg.agent == "sdrl":
        from .sdrl import SDRLAgent, SDRLConfig

        return SDRLAgent(domain, agent_cfg, cfg.seed, sdrl_cfg or SDRLConfig())
    raise InputError("--agent", f"unknown agent {cfg.agent!r}; expected one of {', '.join(AGENTS)}")


class Run:
    """A training run writing into ``out``; :meth:`train` plays real episodes up to ``cfg.episodes``."""

    def __init__(self, agent, cfg: TrainConfig, out, settings: Optional[dict] = None, tensorboard: bool = False):
        from .runlog import EpisodeLog

        self.agent = agent
        self.cfg = cfg
        self.out = Path(out)
        self.settings = settings or {}
        self.episode_log = EpisodeLog(self.out, tensorboard)  # episodes.csv, model_episodes.csv, TensorBoard
        self.rows = 0
        self.transitions = 0
        self.seconds = 0.0
        self.recent: list = []
        self._rules_before = None  # the rules as last written, for rule-changes.txt

    # -- files -----------------------------------------------------------------------------------
    @property
    def metrics_path(self) -> Path:
        return self.out / "metrics.csv"

    @property
    def log_path(self) -> Path:
        return self.out / "transitions.jsonl"

    def start(self, resume: bool) -> None:
        self.out.mkdir(parents=True, exist_ok=True)
        ck = self.out / "checkpoint.json"
        if resume and ck.exists():
            self._load(ck)
            return
        if not resume and (ck.exists() or self.metrics_path.exists()):
            raise HilpError(f"{self.out}: holds a run already; pass --resume to continue it or choose another --out")
        with atomic_open(self.metrics_path) as h:
            h.write(",".join(COLUMNS) + "\n")
        self.episode_log.start()
        atomic_write_text(self.log_path, "")
        self._write_rules()

    def _load(self, ck: Path) -> None:
        """Resume from ``checkpoint.json``: validated against :data:`CHECKPOINT_SCHEMA`, its tensor
        file confined to the run folder; temp files a killed run left behind are removed first."""
        for stray in self.out.glob(".*.tmp"):
            if stray.is_file() and not stray.is_symlink():
                stray.unlink(missing_ok=True)
        state, tensors = read_checkpoint(self.out)
        saved = state["config"]
        if "world" not in saved:  # checkpoints written before --world named it "map"
            saved["world"] = saved.get("map")
        saved.setdefault("option", "learned")  # checkpoints written before --option
        for key in ("env", "world", "agent", "seed", "option"):
            if saved.get(key) != getattr(self.cfg, key):
                raise HilpError(f"{ck}: the run was started with --{key} {saved.get(key)}, not {getattr(self.cfg, key)}")
        try:
            self.agent.load(tensors, state["agent"])
        except (KeyError, IndexError, TypeError, ValueError, AttributeError, RuntimeError) as err:
            raise InputError(str(ck), f"the saved agent does not fit this agent ({type(err).__name__}: {_first_line(err)})") from None
        self.rows, self.transitions, self.seconds = state["rows"], state["transitions"], state["seconds"]
        self.recent = state["recent"]
        _truncate_lines(self.metrics_path, self.rows + 1)
        _truncate_lines(self.log_path, self.transitions)
        self.episode_log.resume(self.agent.real_episodes, self.rows - self.agent.real_episodes)
        _trim_rule_changes(self.changes_path, self.agent.real_episodes)
        if self.eval_path.exists():  # points evaluated after the checkpoint's episode are played again
            self._write_eval([r for r in self._read_eval() if int(r["real_episode"]) <= self.agent.real_episodes])
        self._rules_before = self.agent.current_rules()
        log.info("resumed %s after real episode %d", self.out, self.agent.real_episodes)

    @property
    def changes_path(self) -> Path:
        return self.out / "rule-changes.txt"

    @property
    def eval_path(self) -> Path:
        return self.out / "eval.csv"

    def _read_eval(self) -> list:
        return read_eval(self.eval_path) if self.eval_path.exists() else []

    def _write_eval(self, rows: list) -> None:
        with atomic_open(self.eval_path) as h:
            w = csv.DictWriter(h, fieldnames=EVAL_COLUMNS, lineterminator="\n")
            w.writeheader()
            w.writerows(rows)

    def _evaluate_due(self) -> None:
        """The paper's form of a learning curve: at every ``eval_every``-th real episode,
        ``eval_episodes`` greedy episodes of the agent as checkpointed (:func:`evaluate.evaluate`:
        rebuilt from the run folder, afresh for each, nothing learned), their success rate a row of
        ``eval.csv`` beside the env steps of training so far. Their own steps are not counted and
        training goes on as it would without them (tested): the agents draw from generators of
        their own, and the global random states that rebuilding them reseeds are put back."""
        n = self.cfg.eval_every
        if not n or self.agent.real_episodes == 0 or self.agent.real_episodes % n:
            return
        rows = self._read_eval()
        if any(int(r["real_episode"]) == self.agent.real_episodes for r in rows):
            return
        import random

        from .evaluate import evaluate

        states = (torch.random.get_rng_state(), np.random.get_state(), random.getstate())
        t0 = time.perf_counter()
        try:
            ev = evaluate(self.out, None, self.cfg.eval_episodes, seed=self.cfg.seed)
        finally:
            torch.random.set_rng_state(states[0])
            np.random.set_state(states[1])
            random.setstate(states[2])
        rows.append({"real_episode": self.agent.real_episodes, "env_steps": self.agent.env_steps, "success_rate": f"{ev.success_rate:.4f}",
                     "episodes": len(ev.episodes), "env_steps_mean": f"{ev.mean('env_steps'):.1f}", "high_steps_mean": f"{ev.mean('high_steps'):.2f}",
                     "seconds": f"{time.perf_counter() - t0:.2f}"})
        self._write_eval(rows)

    def _write_rules(self) -> None:
        text = self.agent.rules_text()
        if text is None:
            return
        start = getattr(self.agent, "rules_from", None)
        header = (f"% Rules learned by hilp train --agent {self.cfg.agent} on {self.cfg.env}:{self.cfg.world}, seed {self.cfg.seed}{oracle_label(self.cfg.option)}, after {self.agent.real_episodes} real episodes.\n"
                  + (f"% Started from the rule file {start}.\n" if start else "")
                  + "".join(f"% {line}\n" for line in signature_header(self.cfg.env, self.agent.domain.signature.path).splitlines()))
        atomic_write_text(self.out / "rules.lp", header + text)
        self._log_rule_changes()

    def _log_rule_changes(self) -> None:
        """Append to ``rule-changes.txt`` what changed in the rules since they were last written,
        clause by clause as ``hilp diff`` prints it (modulo variable names and body order)."""
        from hilp.logic.rulefile import clauses_text, compare_rules

        rules = self.agent.current_rules()
        before, self._rules_before = self._rules_before, rules
        if rules is None:
            return
        if before is None:
            if not self.changes_path.exists():
                start = getattr(self.agent, "rules_from", None)
                n = len(rules.precondition) + len(rules.effect)
                atomic_write_text(self.changes_path, f"% rule changes of this run, by real episode; started from {start} ({n} clauses)\n"
                                  if start else "% rule changes of this run, by real episode; started with no rules\n")
            return
        diff = compare_rules(before, rules)
        if not any(a or b for a, b, _ in diff.values()):
            return
        lines = [f"after real episode {self.agent.real_episodes} ({self.agent.env_steps} env steps): "
                 + "; ".join(f"{part} +{len(b)} -{len(a)}" for part, (a, b, _) in diff.items())]
        for part, (only_before, only_after, _) in diff.items():
            lines += [f"- {part}: {clauses_text([c])}" for c in only_before]
            lines += [f"+ {part}: {clauses_text([c])}" for c in only_after]
        with self.changes_path.open("a", encoding="utf-8") as h:
            h.write("\n".join(lines) + "\n")

    def _checkpoint(self) -> None:
        n = self.agent.real_episodes
        name = f"checkpoint-{n}.pt"
        with atomic_open(self.out / name, "wb") as h:
            torch.save(self.agent.tensors(), h)
        state = {
            "config": asdict(self.cfg), "settings": self.settings, "tensors": name, "rows": self.rows,
            "transitions": self.transitions, "seconds": self.seconds, "recent": self.recent, "agent": self.agent.to_json(),
            "stopped": self.reached_stop or self.reached_cap,  # ended before --episodes by --stop-at or --max-env-steps
        }
        atomic_write_text(self.out / "checkpoint.json", json.dumps(state))
        for old in self.out.glob("checkpoint-*.pt"):
            if old.name != name:
                old.unlink(missing_ok=True)

    def _log(self, results: list, seconds: float) -> None:
        rows = []
        with self.metrics_path.open("a", encoding="utf-8", newline="") as h:
            w = csv.writer(h)
            for r in results:
                if not r.model:
                    self.recent = (self.recent + [int(r.success)])[-WINDOW:]
                rows.append(self._row(r, seconds))
                w.writerow(rows[-1])
                self.rows += 1
        self.episode_log.write([dict(zip(COLUMNS, row), episode_steps=r.env_steps) for row, r in zip(rows, results)])
        self.episode_log.write_losses(self.agent.env_steps, self.agent.real_episodes, self.agent.losses())
        with self.log_path.open("a", encoding="utf-8") as h:
            for r in results:
                for t in r.transitions:
                    h.write(json.dumps(t.to_json(), separators=(", ", ": ")) + "\n")
                    self.transitions += 1

    def _row(self, r: EpisodeResult, seconds: float) -> list:
        a = self.agent
        return [self.rows, a.real_episodes, int(r.model), a.env_steps, int(r.success), round(r.ret, 3), r.high_steps,
                round(a.table.success_rate(), 4), round(r.epsilon, 4), a.n_rules, round(self.success_rate, 4), round(seconds, 2)]

    @property
    def success_rate(self) -> float:
        return sum(self.recent) / len(self.recent) if self.recent else 0.0

    @property
    def reached_stop(self) -> bool:
        """``--stop-at`` is set and the last 20 real episodes reach it."""
        return bool(self.cfg.stop_at) and len(self.recent) >= WINDOW and self.success_rate >= self.cfg.stop_at

    @property
    def reached_cap(self) -> bool:
        """``--max-env-steps`` is set and the run has taken that many env steps."""
        return bool(self.cfg.max_env_steps) and self.agent.env_steps >= self.cfg.max_env_steps

    # -- the loop --------------------------------------------------------------------------------
    def train(self, progress: Optional[Callable[["Run"], None]] = None, stop_after: Optional[int] = None) -> None:
        """Play real episodes until ``cfg.episodes`` (or ``stop_after`` more, for tests)."""
        played = 0
        self._evaluate_due()  # a point a killed run had not evaluated yet
        while self.agent.real_episodes < self.cfg.episodes and not self.reached_stop and not self.reached_cap:
            if stop_after is not None and played >= stop_after:
                return
            t0 = time.perf_counter()
            results = self.agent.episode(self.cfg.episodes)
            self.seconds += time.perf_counter() - t0
            self._log(results, self.seconds)
            self._write_rules()
            self._checkpoint()
            self._evaluate_due()
            played += 1
            if self.agent.real_episodes % self.cfg.curve_every == 0 or self.agent.real_episodes == self.cfg.episodes or self.reached_stop or self.reached_cap:
                plot_curve(self.metrics_path, self.out / "curve.png", f"{self.cfg.agent} on {self.cfg.env}:{self.cfg.world}, seed {self.cfg.seed}{oracle_label(self.cfg.option, True)}")
            if progress:
                progress(self)


# What checkpoint.json holds (keys and JSON types); the agent's own part is checked by agent.load.
def read_checkpoint(out: Path) -> tuple:
    """(state, tensors) of the checkpoint in run folder ``out``: ``checkpoint.json`` checked against
    :data:`CHECKPOINT_SCHEMA`, its tensors a ``checkpoint-<n>.pt`` in the folder, loaded with
    ``weights_only=True``. Any fault is one :class:`InputError` naming the file."""
    from hilp.logic.fileio import read_text

    ck = Path(out) / "checkpoint.json"
    if not ck.is_file():
        raise InputError(str(ck), "no checkpoint here: not a hilp train run folder (or the run wrote no episode yet)")
    try:
        state = json.loads(read_text(ck, "checkpoint"))
    except (json.JSONDecodeError, RecursionError) as err:
        raise InputError(str(ck), f"not a checkpoint (invalid JSON: {getattr(err, 'msg', 'nested too deeply')}); start afresh in another --out") from None
    _check_schema(state, CHECKPOINT_SCHEMA, str(ck), "")
    name = state["tensors"]
    if not _TENSORS.fullmatch(name):
        raise InputError(str(ck), f"'tensors' names {name!r}; a checkpoint's tensors are a checkpoint-<n>.pt file in the run folder")
    path = Path(out) / name
    if path.is_symlink() or not path.is_file():
        raise InputError(str(ck), f"its tensor file {path} is missing (or not a regular file)")
    try:
        tensors = torch.load(path, weights_only=True)
    except Exception as err:  # torch raises many kinds on a truncated or foreign file
        raise InputError(str(path), f"cannot load the checkpoint's tensors ({type(err).__name__}: {_first_line(err)})") from None
    return state, tensors


def transfer_from(agent, run: Path) -> None:
    """Start ``agent`` from a finished run (``hilp train --from RUN``): its options (weights,
    optimiser, replay, schedule) and its subtask statistics t, n, R of eq. (2). The high-level Q
    table, the map knowledge and the env steps stay the new run's own; the ilp agent's rules come
    from RUN/rules.lp through :func:`make_agent`."""
    state, tensors = read_checkpoint(run)
    if state["config"].get("env") != agent.domain.name:
        raise InputError(str(run), f"the run trained on --env {state['config'].get('env')}, not {agent.domain.name}: its options do not fit")
    try:
        agent.option.load_state_dict(tensors["option"])
        agent.table.load_json(state["agent"]["table"])
    except (KeyError, IndexError, TypeError, ValueError, RuntimeError) as err:
        raise InputError(str(run), f"its options do not fit this agent ({type(err).__name__}: {_first_line(err)})") from None


CHECKPOINT_SCHEMA = {
    "config": {"env": str, "agent": str, "seed": int},
    "tensors": str,
    "rows": int,
    "transitions": int,
    "seconds": (int, float),
    "recent": [int],
    "agent": dict,
}
_TENSORS = re.compile(r"checkpoint-[0-9]+\.pt")


def _check_schema(value, schema, path: str, key: str) -> None:
    """``value`` has the keys and types of ``schema`` (a dict of schemas, ``[item schema]`` or types)."""
    where = f"'{key}'" if key else "the checkpoint"
    if isinstance(schema, dict):
        if not isinstance(value, dict):
            raise InputError(path, f"{where} must be a JSON object, got {type(value).__name__}")
        for k, sub in schema.items():
            if k not in value:
                raise InputError(path, f"{where} lacks the key {k!r}; not a checkpoint of this hilp")
            _check_schema(value[k], sub, path, f"{key}.{k}" if key else k)
    elif isinstance(schema, list):
        if not isinstance(value, list):
            raise InputError(path, f"{where} must be a JSON list, got {type(value).__name__}")
        for i, item in enumerate(value):
            _check_schema(item, schema[0], path, f"{key}[{i}]")
    else:
        kinds = schema if isinstance(schema, tuple) else (schema,)
        if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
            names = " or ".join(k.__name__ for k in kinds)
            raise InputError(path, f"{where} must be {names}, got {value!r:.40}")
        if isinstance(value, (int, float)) and not isinstance(value, bool) and value < 0:
            raise InputError(path, f"{where} must not be negative, got {value}")


def _trim_rule_changes(path: Path, episodes: int) -> None:
    """Drop the blocks of ``rule-changes.txt`` logged after real episode ``episodes`` (by a run
    killed between its log and its checkpoint, replayed on resume)."""
    if not path.exists():
        return
    keep, dropping = [], False
    for line in path.read_text(encoding="utf-8").splitlines(keepends=True):
        m = re.match(r"after real episode (\d+) ", line)
        if m:
            dropping = int(m.group(1)) > episodes
        if not dropping:
            keep.append(line)
    atomic_write_text(path, "".join(keep))


def _first_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return text[0][:120] if text else "no detail"


def _truncate_lines(path: Path, keep: int) -> None:
    """Keep the first ``keep`` lines of a text file (what a checkpoint had logged)."""
    if not path.exists():
        raise HilpError(f"{path}: missing; the checkpoint beside it expects {keep} lines")
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    if len(lines) < keep:
        raise HilpError(f"{path}: holds {len(lines)} lines, the checkpoint expects at least {keep}")
    if len(lines) > keep:
        atomic_write_text(path, "".join(lines[:keep]))


def read_eval(path) -> list:
    """The rows of an ``eval.csv`` (``hilp train --eval-every``), checked: a file that is not one is
    an InputError naming it."""
    try:
        rows = read_metrics(path)
        for r in rows:
            int(r["real_episode"]), int(r["env_steps"]), float(r["success_rate"])
    except (KeyError, ValueError, TypeError, csv.Error):
        raise InputError(str(path), f"not a hilp train evaluation file (the columns hilp train --eval-every writes: {', '.join(EVAL_COLUMNS)})") from None
    return rows


def read_metrics(path) -> list:
    with open(path, encoding="utf-8", newline="") as h:
        return list(csv.DictReader(h))


def plot_curve(metrics_path, png_path, title: str = "") -> None:
    """Success over the last 20 real episodes against environment steps, from the 20th real episode
    on (a window never averages fewer episodes than it says), and the subtask success rate."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in read_metrics(metrics_path) if r["model_episode"] == "0"]
    full = [r for r in rows if int(r["real_episode"]) >= WINDOW]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([int(r["env_steps"]) for r in full], [float(r["success_rate_20"]) for r in full], label=f"success over the last {WINDOW} real episodes")
    ax.plot([int(r["env_steps"]) for r in rows], [float(r["subtask_success_rate"]) for r in rows], label="subtask success rate (last 20 trials of each subtask)", alpha=0.6)
    if not full:
        ax.text(0.5, 0.5, f"success is drawn from real episode {WINDOW} on", transform=ax.transAxes, ha="center", fontsize=8, color="grey")
    ax.set_xlabel("environment steps (cumulative, every option step)")
    ax.set_ylabel("rate")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    with atomic_open(png_path, "wb") as h:
        fig.savefig(h, format="png", dpi=100)
    plt.close(fig)

"""Transitions and transition logs (JSON Lines; see ``docs/transition-logs.md``)."""

from __future__ import annotations

import functools
import json
import logging
import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Iterable, Iterator, Optional, Union

from .asp import parse_atom
from . import limits
from .errors import InputError, Where
from .fileio import atomic_open, decode
from .parse import check_atom_text
from .signature import SUBGOAL, Signature
from .terms import Atom, sorted_atoms

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Transition:
    """One high-level transition (S, g, S', success) of the paper's symbolic MDP."""

    state: frozenset
    subgoal: Atom
    next_state: frozenset
    success: bool
    reward: Optional[float] = None
    steps: Optional[int] = None
    episode: Optional[int] = None
    env: Optional[str] = None
    line: Optional[int] = field(default=None, compare=False)  # where it was read from, for messages

    def to_json(self) -> dict:
        out = {
            "state": [str(a) for a in sorted_atoms(self.state)],
            "subgoal": str(self.subgoal),
            "next_state": [str(a) for a in sorted_atoms(self.next_state)],
            "success": self.success,
        }
        for key in ("reward", "steps", "episode", "env"):
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        return out


def current_subgoal(state: Iterable[Atom], signature: Signature) -> Optional[Atom]:
    """The state's achieved subgoal atom (the contract says there is exactly one), or None."""
    name = signature.subgoal.name
    found = [a for a in state if a.pred == name]
    return found[0] if len(found) == 1 else None


def check_state(atoms: Iterable[Atom], signature: Signature, where: Union[Where, str], what: str = "state") -> None:
    """Every atom is in the signature and the state holds exactly one subgoal atom."""
    subs = [a for a in atoms if signature.check_atom(a, where) == SUBGOAL]
    if len(subs) != 1:
        found = "no" if not subs else f"{len(subs)} (" + ", ".join(sorted(map(str, subs))) + ")"
        raise InputError(where, f"{what} has {found} subgoal atoms; it must hold exactly one ({signature.subgoal})")


def check_transition(t: Transition, signature: Signature, where: Union[Where, str]) -> None:
    """The transition's atoms are in the signature and each state holds exactly one subgoal atom."""
    signature.check_atom(t.subgoal, where, roles=(SUBGOAL,))
    check_state(t.state, signature, where, "state")
    check_state(t.next_state, signature, where, "next_state")


def transition_from_json(obj: object, signature: Signature, where: Where) -> Transition:
    if not isinstance(obj, dict):
        raise InputError(where, "a transition is a JSON object")
    for key, kind in (("state", list), ("subgoal", str), ("next_state", list), ("success", bool)):
        if key not in obj:
            raise InputError(where, f"missing key {key!r}")
        if not isinstance(obj[key], kind):
            raise InputError(where, f"{key!r} must be a {kind.__name__}, got {type(obj[key]).__name__}")

    def atoms(key: str) -> frozenset:
        out = []
        for text in obj[key]:
            if not isinstance(text, str):
                raise InputError(where, f"{key!r} holds atom strings, got {text!r}")
            out.append(read_atom(text, where))
        if len(out) > limits.current().atoms:
            limits.check("atoms", len(out), where, f"the number of atoms in {key!r}")
        return frozenset(out)

    def optional(key: str, kinds: tuple):
        value = obj.get(key)
        if value is not None and (not isinstance(value, kinds) or isinstance(value, bool)):
            raise InputError(where, f"{key!r} must be {' or '.join(k.__name__ for k in kinds)}, got {value!r}")
        return value

    reward = optional("reward", (int, float))
    if reward is not None and not math.isfinite(reward):
        raise InputError(where, f"'reward' must be a finite number, got {reward!r}")
    env = obj.get("env")
    if env is not None and not isinstance(env, str):
        raise InputError(where, f"'env' must be a string, got {env!r}")
    t = Transition(
        atoms("state"),
        read_atom(obj["subgoal"], where),
        atoms("next_state"),
        obj["success"],
        reward,
        optional("steps", (int,)),
        optional("episode", (int,)),
        env,
    )
    check_transition(t, signature, where)
    return t


def read_atom(text: str, where: Where) -> Atom:
    """A log atom: scanned as clingo text first (range, nesting, characters), then parsed.

    Atoms that pass are cached by text (logs repeat the same atoms on every line); one that does
    not is read again below, so that the error names ``where``."""
    atom = _good_atom(text, limits.current().depth)
    if atom is not None:
        return atom
    check_atom_text(text, where)
    try:
        return parse_atom(text, where)
    except ValueError:  # a symbol no atom argument may be: #sup, #inf, -f(x)
        raise InputError(where, f"not an atom of a state: {text[:80]!r} (#sup, #inf and classical negation are not)") from None


@functools.lru_cache(maxsize=1 << 16)  # as parse_atom's: a log's atoms are few (418 texts in 100k distinct worlds)
def _good_atom(text: str, depth: int) -> Optional[Atom]:
    """:func:`read_atom` of ``text``, or None where it would raise (``depth``: the nesting limit
    the scan applies, part of the key)."""
    try:
        check_atom_text(text, "<log>")
        return parse_atom(text, "<log>")
    except (InputError, ValueError):
        return None


def iter_log(path: Union[str, Path], signature: Signature) -> Iterator[Transition]:
    """Transitions of a JSONL log, checked against the signature; errors name path:line."""
    path = Path(path)
    cap = limits.current().line_bytes
    try:
        handle = path.open("rb")
    except OSError as err:
        raise InputError(str(path), f"cannot read log: {err.strerror}") from None
    with handle:
        number = 0
        while True:
            try:
                raw = handle.readline(cap + 1)
            except OSError as err:
                raise InputError(str(path), f"cannot read log: {err.strerror}") from None
            if not raw:
                return
            number += 1
            if len(raw) > cap and not raw.endswith(b"\n"):
                limits.check("line_bytes", len(raw), Where(str(path), number), "the length of this line in bytes", at_least=True)
            line = decode(raw, str(path), number)
            if not line.strip():
                continue
            where = Where(str(path), number)
            if "\0" in line:
                raise InputError(Where(str(path), number, line.index("\0") + 1), "a NUL byte (this is not a text file)")
            try:
                obj = json.loads(line, object_pairs_hook=_unique_keys(where), parse_constant=_no_constant(where))
            except json.JSONDecodeError as err:
                raise InputError(Where(str(path), number, err.colno), f"not valid JSON: {err.msg}") from None
            except RecursionError:
                raise InputError(where, "not valid JSON: nested too deeply") from None
            yield replace(transition_from_json(obj, signature, where), line=number)


def _unique_keys(where: Where):
    def hook(pairs: list) -> dict:
        out: dict = {}
        for key, value in pairs:
            if key in out:
                raise InputError(where, f"key {key!r} appears twice in one object")
            out[key] = value
        return out

    return hook


def _no_constant(where: Where):
    def hook(name: str):
        raise InputError(where, f"{name} is not a number a log may hold (rewards are finite)")

    return hook


def read_log(path: Union[str, Path], signature: Signature) -> list[Transition]:
    """All transitions of a log; an empty log is an error."""
    transitions = list(iter_log(path, signature))
    if not transitions:
        raise InputError(str(path), "the log holds no transitions")
    for count, what in inconsistencies(transitions):
        log.warning("%s: %d %s (first on line %s)", path, len(count), what, count[0])
    return transitions


def inconsistencies(transitions: Iterable[Transition]) -> list[tuple[list, str]]:
    """(line numbers, what) for transitions the contract would not produce but a user may mean:
    a failure whose next state differs from its state, a success whose next state does not."""
    changed, unchanged = [], []
    for t in transitions:
        if not t.success and t.next_state != t.state:
            changed.append(t.line)
        elif t.success and t.next_state == t.state:
            unchanged.append(t.line)
    found = [(changed, "failed transition(s) whose next state differs from the state (the contract predicts S' = S)"),
             (unchanged, "successful transition(s) whose next state equals the state")]
    return [(lines, what) for lines, what in found if lines]


def write_log(path: Union[str, Path], transitions: Iterable[Transition]) -> int:
    """Write transitions as JSONL atomically; returns how many were written."""
    n = 0
    with atomic_open(path) as handle:
        for t in transitions:
            handle.write(json.dumps(t.to_json(), separators=(", ", ": ")) + "\n")
            n += 1
    return n

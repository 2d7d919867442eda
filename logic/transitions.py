"""Transitions and transition logs (JSON Lines; see ``docs/transition-logs.md``)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Iterable, Iterator, Optional, Union

from .asp import parse_atom
from .errors import InputError, Where
from .fileio import atomic_open
from .signature import SUBGOAL, Signature
from .terms import Atom, sorted_atoms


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
            out.append(parse_atom(text, where))
        return frozenset(out)

    def optional(key: str, kinds: tuple):
        value = obj.get(key)
        if value is not None and (not isinstance(value, kinds) or isinstance(value, bool)):
            raise InputError(where, f"{key!r} must be {' or '.join(k.__name__ for k in kinds)}, got {value!r}")
        return value

    env = obj.get("env")
    if env is not None and not isinstance(env, str):
        raise InputError(where, f"'env' must be a string, got {env!r}")
    t = Transition(
        atoms("state"),
        parse_atom(obj["subgoal"], where),
        atoms("next_state"),
        obj["success"],
        optional("reward", (int, float)),
        optional("steps", (int,)),
        optional("episode", (int,)),
        env,
    )
    check_transition(t, signature, where)
    return t


def iter_log(path: Union[str, Path], signature: Signature) -> Iterator[Transition]:
    """Transitions of a JSONL log, checked against the signature; errors name path:line."""
    path = Path(path)
    try:
        handle = path.open(encoding="utf-8")
    except OSError as err:
        raise InputError(str(path), f"cannot read log: {err.strerror}") from None
    with handle:
        for number, line in enumerate(handle, 1):
            if not line.strip():
                continue
            where = Where(str(path), number)
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as err:
                raise InputError(Where(str(path), number, err.colno), f"not valid JSON: {err.msg}") from None
            yield replace(transition_from_json(obj, signature, where), line=number)


def read_log(path: Union[str, Path], signature: Signature) -> list[Transition]:
    """All transitions of a log; an empty log is an error."""
    transitions = list(iter_log(path, signature))
    if not transitions:
        raise InputError(str(path), "the log holds no transitions")
    return transitions


def write_log(path: Union[str, Path], transitions: Iterable[Transition]) -> int:
    """Write transitions as JSONL atomically; returns how many were written."""
    n = 0
    with atomic_open(path) as handle:
        for t in transitions:
            handle.write(json.dumps(t.to_json(), separators=(", ", ": ")) + "\n")
            n += 1
    return n

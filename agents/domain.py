"""Worlds as plugins: the :class:`Domain` protocol, the protocols of what runs in one, and the registry.

A *domain* is everything a world gives the rest of hilp — its gymnasium env, its labelling L(s)
(symbolic state, and a goal that is always a set of atoms), save and restore of the world, its
``rules/<name>/`` folder, its oracle low level for ``hilp record``, its option and the option's
input features, its own settings dataclass, and its record and render hooks. hilp's commands,
the trainer, the scripts and the tests know a world only through this protocol and the registry.

The registry maps a name to a domain class. It reads the entry point group ``hilp.domains``
(hilp's own ``room``, ``robot_nav`` and ``minigrid`` are registered there by hilp's ``pyproject.toml``, exactly as
a package outside hilp registers its own), plus anything passed to :func:`register` in this
process. ``docs/domains.md`` walks through adding a world.

One trial of an option (:func:`hilp.agents.solver.run_trial`) drives a domain through
:meth:`Domain.begin`, :meth:`Domain.option_input` and :meth:`Domain.step`; K trials from one saved
world (:func:`hilp.agents.solver.attempt`) add :meth:`Domain.save` / :meth:`Domain.restore`.
Nothing here imports torch: ``hilp record`` runs without it.
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path
from typing import Any, Callable, ClassVar, NamedTuple, Optional, Protocol, runtime_checkable

import numpy as np

from hilp.logic.errors import InputError
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom

GROUP = "hilp.domains"
"""The entry point group a package adds domains through: ``name = "module:DomainClass"``."""


class Step(NamedTuple):
    """What one low-level step of a trial did."""

    reward: float  # the environment's reward for the step
    ended: bool  # the option terminates here (β = 1): its subgoal holds, or the trial cannot go on
    success: bool  # the subgoal holds after the step
    blocked: bool = False  # the trial ended where the subgoal cannot hold (a shut door reached): no retry from the saved world
    frames: int = 1  # env steps the step took: more where the domain acts on after the option's action (a look-around)
    shaping: float = 0.0  # added to the option's intrinsic reward when it learns from the step (potential-based shaping, Ng et al. 1999); not the environment's reward


@runtime_checkable
class Policy(Protocol):
    """A low-level controller for one subgoal at a time: an oracle, or a learned option.

    ``begin(subgoal, x)`` starts a trial from the current world, ``x`` being the domain's option
    input there; it returns False when the policy cannot start here (the state lies outside its
    initiation set I_o), which makes a failed trial of no step. ``act`` returns an action, or None
    to give up (the trial ends as a failure). ``reads_input`` says whether the policy reads ``x`` at
    all; an oracle reads the world itself, so the solver computes no features for it (``x`` None).
    """

    reads_input: bool

    def begin(self, subgoal: Atom, x: Optional[np.ndarray]) -> bool: ...

    def act(self, x: Optional[np.ndarray], rng: np.random.Generator, explore: bool, epsilon: Optional[float]) -> Any: ...


@runtime_checkable
class Option(Policy, Protocol):
    """A learned option: a :class:`Policy` that learns from the intrinsic reward of eq. (1).

    ``eta`` is η of eq. (1) (the reward on the step its subgoal holds). ``observe`` takes one step:
    ``terminal`` when the option terminated (no bootstrap), ``truncated`` when the trial ran out of
    budget (bootstrap). ``remember`` stores a step without counting or training on it (hindsight).
    """

    eta: float
    epsilon: float  # the option's own exploration rate now (the solver may raise it per trial)
    steps: int  # low-level steps learned from so far

    def observe(self, x: np.ndarray, a: Any, r: float, x2: np.ndarray, terminal: bool, truncated: bool, rng: np.random.Generator) -> None: ...

    def remember(self, x: np.ndarray, a: Any, r: float, x2: np.ndarray, terminal: bool) -> None: ...

    def state_dict(self) -> dict: ...

    def load_state_dict(self, d: dict) -> None: ...

    def losses(self) -> dict: ...  # {"losses/NAME": mean} of its updates since the last call, then forgotten ({} if none)


class TrialLog(NamedTuple):
    """One finished trial, for :meth:`Domain.relabel`: the subgoal, the actions taken, the outcome."""

    subgoal: Atom
    actions: list
    success: bool


@runtime_checkable
class Domain(Protocol):
    """A world as hilp sees it; one instance is bound to one world (a map, a layout, an env id).

    Class attributes describe the domain; ``Domain(world, settings)`` makes one (``world`` a name
    of :attr:`worlds` or a file, as :attr:`world_help` says; ``settings`` an instance of
    :attr:`Settings`, its defaults when None).
    """

    name: ClassVar[str]  # the registry name: ``hilp ... --env NAME``
    env_id: ClassVar[str]  # the gymnasium id the env is made from
    Settings: ClassVar[type]  # a frozen dataclass; its fields are ``hilp train --NAME-FIELD`` flags
    worlds: ClassVar[tuple]  # built-in world names
    default_world: ClassVar[str]
    world_help: ClassVar[str]  # what ``--world`` takes, one line for ``--help``
    ignore: ClassVar[tuple]  # event predicates the high level does not key on
    fixed_world: ClassVar[bool]  # every episode is the same world, so properties seen in one hold in the next (a map); False: drawn anew

    env: Any  # the gymnasium env (``gym.make(env_id, ...)``)
    world: str  # the world's name; transitions are logged with ``env="<name>:<world>"``
    signature: Signature
    settings: Any
    budget: int  # low-level steps one trial of a learned option may take (T_s)
    doubted_trials: int  # trials of an attempt the agent doubts (Hierarchy.trials_for); 0: K, as any other
    record_budget: int  # ... and one trial of the oracle in ``hilp record``
    record_subgoals: int  # attempts per ``hilp record`` episode, at most

    @classmethod
    def rules_dir(cls) -> Path: ...  # the domain's rules folder: signature.lp, reference.lp, example.jsonl

    @classmethod
    def env_kwargs(cls, world: str, settings: Any) -> dict: ...  # ``gym.make(env_id, **env_kwargs(world, settings))`` makes its env

    # -- labelling ---------------------------------------------------------------------------------
    def reset(self, seed: int) -> frozenset: ...  # reset the env (seeded) and return L(s)

    def state(self) -> frozenset: ...  # L(s) now

    @property
    def goal(self) -> frozenset: ...  # the episode's goal: atoms that must all hold

    @property
    def solved(self) -> bool: ...  # the env's task is done (terminated)

    @property
    def truncated(self) -> bool: ...  # the world's own episode limit is spent (every low-level step since reset counted): the episode ends

    def subgoals(self, state: frozenset, known: frozenset = frozenset()) -> list: ...  # subgoals on offer that the world can run

    # -- the world, saved and restored -------------------------------------------------------------
    def save(self) -> Any: ...

    def restore(self, saved: Any) -> None: ...

    # -- one trial ---------------------------------------------------------------------------------
    def begin(self, subgoal: Atom) -> None: ...  # a trial toward ``subgoal`` starts from the current world

    def option_input(self, subgoal: Atom) -> np.ndarray: ...  # the option network's input now

    def step(self, action: Any) -> Step: ...

    def relabel(self, option: Option, trial: TrialLog) -> None: ...  # hindsight hook after a failed learning trial

    # -- the low level -----------------------------------------------------------------------------
    def oracle(self) -> Policy: ...  # the oracle low level of ``hilp record``

    def make_option(self, config: Any, seed: int) -> Option: ...  # the learned option (``config``: the DQN settings)

    def pretrain(self, option: Option, steps: int, seed: int, progress: Optional[Callable[[int], None]] = None) -> int: ...  # pre-train the option, calling progress(steps so far) now and then; the steps taken

    # -- hilp record and hilp render -----------------------------------------------------------------
    def explore(self, rng: np.random.Generator) -> Atom: ...  # the random explorer's next subgoal

    @classmethod
    def render_png(cls, world: str, path: str, seed: int = 0) -> None: ...


class SubgoalOffer:
    """``offer(state, known)``: the subgoal atoms over the objects named in a state and in ``known``
    (:func:`hilp.logic.plan.offered_subgoals`), those ``runnable`` keeps, cached per (state, known) —
    the usual body of :meth:`Domain.subgoals`."""

    def __init__(self, signature: Signature, runnable: Optional[Callable[[Atom], bool]] = None, limit: int = 100000):
        self.signature = signature
        self.runnable = runnable
        self.limit = limit
        self._cache: dict = {}

    def __call__(self, state: frozenset, known: frozenset = frozenset()) -> list:
        from hilp.logic.plan import offered_subgoals

        key = (state, known)
        out = self._cache.get(key)
        if out is None:
            if len(self._cache) > self.limit:
                self._cache.clear()
            subs = offered_subgoals(state, self.signature, known)
            out = self._cache[key] = subs if self.runnable is None else [g for g in subs if self.runnable(g)]
        return list(out)


# -- the registry ------------------------------------------------------------------------------------

_registered: dict = {}  # name -> domain class or "module:attr", from register()


def register(name: str, domain: Any) -> None:
    """Add a domain in this process: a class, or ``"module:Class"`` loaded when first asked for."""
    _registered[name] = domain


def _entry_points() -> dict:
    return {ep.name: ep for ep in metadata.entry_points(group=GROUP)}


def names() -> list:
    """Every registered domain name, sorted."""
    return sorted(set(_entry_points()) | set(_registered))


def domain_class(name: str) -> type:
    """The domain class registered as ``name``; an :class:`InputError` naming the choices if none."""
    found = _registered.get(name)
    if found is None:
        ep = _entry_points().get(name)
        if ep is None:
            raise InputError("--env", f"unknown environment {name!r}; registered: {', '.join(names()) or 'none'}")
        found = ep
    if isinstance(found, str):
        found = metadata.EntryPoint(name, found, GROUP)
    if isinstance(found, metadata.EntryPoint):
        try:
            found = found.load()
        except ImportError as err:
            raise InputError("--env", f"environment {name!r} cannot be loaded: {err}") from None
    if getattr(found, "name", None) != name:
        raise InputError("--env", f"environment {name!r} is registered as {found!r}, whose name is {getattr(found, 'name', None)!r}")
    return found


def make(name: str, world: Optional[str] = None, settings: Any = None) -> Domain:
    """An instance of domain ``name`` on ``world`` (its default world when None)."""
    cls = domain_class(name)
    return cls(cls.default_world if world is None else world, settings)

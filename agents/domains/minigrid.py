"""The MiniGrid domain: Farama's registered MiniGrid envs as hilp sees them (docs/minigrid.md).

A world is a registered MiniGrid env id (``--world MiniGrid-DoorKey-8x8-v0``). The labelling is
:mod:`hilp.envs.minigrid.labels`: only what the agent has seen, objects named by type and colour.
Subgoals are ``reach(Y)`` of a seen object Y: step onto the goal square; stand in door Y, opening
it first (a locked one opens only with the key of its colour in hand); pick up key, ball or box Y,
dropping what is carried beside it first; or of a seen room Y not yet seen whole (``explored``)
and not the one the agent stands in: step onto its nearest seen cell, then turn once around (the
turns are env steps of the trial, ``Step.frames``). The goal is the mission's: ``reach(goal)``,
or ``reach(T)`` for the object T it says to pick up.

The option is one goal-conditioned DQN shared by every subgoal and every task
(:class:`hilp.agents.options.DQNOption`) over MiniGrid's own egocentric observation (the 7×7×3
image, scaled) and the target's features: its kind (an object's type, or room), its offset in
the agent's frame (forward, right, over the grid's size; a room's nearest walkable seen cell),
whether it is a door that is open, whether the key in hand opens it (``opens(K,Y)``), whether the
agent carries something, and whether the target lies where the agent has seen it (the option's
initiation set). Its actions are MiniGrid's first six (``done`` does nothing in these tasks); its
DQN settings are the domain's (:class:`MiniGridOptionConfig`, ``--minigrid-option-*``), and it
learns from eq. (1) plus a potential-based shaping term (``Step.shaping``: ``settings.shaping``
per grid step nearer the target, a full hand ``settings.hand`` steps further from an object to pick up).
A trial ends when the subgoal holds, when the env's episode terminates, when the agent picks up
something other than its target, or blocked, when it toggles its target, a locked door, and the
door stays locked.

``--pretrain N`` trains the option for N low-level steps on reachable subgoals before the first
episode (:meth:`MiniGridDomain.pretrain`). Not here: hindsight relabelling.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Optional

import gymnasium as gym
import numpy as np

try:
    import hilp.envs.minigrid as _minigrid_envs
except ImportError as _err:  # the optional extra is missing: the registry reports this line
    raise ImportError(str(_err)) from None
from hilp.agents.option_config import OptionConfig
from hilp.envs.minigrid.env import check_world
from hilp.envs.minigrid.labels import KINDS, PORTABLE, ROOM, START, room_cells, walkable
from hilp.envs.minigrid.oracle import plan
from hilp.logic.errors import InputError
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, atom

from ..domain import Step, SubgoalOffer, TrialLog

log = logging.getLogger(__name__)

TASKS = (
    "MiniGrid-DoorKey-8x8-v0",
    "MiniGrid-KeyCorridorS3R3-v0",
    "MiniGrid-UnlockPickup-v0",
    "MiniGrid-BlockedUnlockPickup-v0",
    "MiniGrid-MultiRoom-N4-S5-v1",
)
N_ACTIONS = 6  # left, right, forward, pickup, drop, toggle
_IMAGE = 7 * 7 * 3
_SCALE = np.tile(np.array([1 / 10, 1 / 5, 1 / 2], dtype=np.float32), 49)  # MiniGrid's object, colour, state indices
N_INPUTS = _IMAGE + len(KINDS) + 6
LOOK = 4  # left turns after a room is reached: the agent looks around once
IDLE_ROUNDS = 100  # pre-training: consecutive rounds with nothing tried before it stops
P_NEAR = 0.8  # hilp record: a subgoal the agent can reach now with this probability, else any named object


@dataclass(frozen=True)
class MiniGridOptionConfig(OptionConfig):
    """The learned option's DQN on MiniGrid: :class:`OptionConfig`'s fields, sized for a 7×7×3 view
    of walls, doors and objects (the room domain's 32 units and per-step updates learn almost
    nothing here: docs/minigrid.md, Options)."""

    hidden: int = 128  # units in each of the option network's two hidden layers
    lr: float = 1e-3  # Adam learning rate of the option network
    buffer: int = 100000  # replay capacity, low-level transitions
    batch: int = 64  # minibatch of one DQN update
    train_every: int = 4  # low-level steps between DQN updates
    target_every: int = 250  # DQN updates between target-network copies
    eps_steps: int = 20000  # low-level steps over which the option's ε decays linearly


@dataclass(frozen=True)
class MiniGridSettings:
    budget: int = 40  # low-level steps one trial of the option may take (a room of DoorKey-8x8 is crossed in under 20)
    shaping: float = 0.5  # the learned option's shaping reward per grid step it comes nearer its target (potential-based: what it gains it loses going back); 0 turns it off
    pretrain_worlds: str = ""  # --pretrain: other MiniGrid ids (comma-separated) whose layouts pre-training takes turns with the run's world's (the option is shared by every task); empty: the run's world alone
    hand: int = 2  # shaping: a full hand counts as this many grid steps more from an object to pick up (a drop, a turn back); 0: the hand does not count
    doubted_trials: int = 1  # trials, instead of K, of an attempt the agent doubts: its rules say it fails, or the subtask's recent trials all failed after more than N attempts (0: K)
    option: MiniGridOptionConfig = field(default_factory=MiniGridOptionConfig)  # the learned option's DQN (on MiniGrid these take the place of hilp train's --option-*)


def can_start(x: np.ndarray) -> bool:
    """The option's initiation set: its target lies on the floor where the agent has seen it."""
    return bool(x[-1])


class MiniGridOracle:
    """Shortest path over the seen grid (:func:`hilp.envs.minigrid.oracle.plan`) as a :class:`Policy`."""

    reads_input = False

    def __init__(self, env):
        self.env = env
        self.actions: list = []

    def begin(self, subgoal: Atom, x) -> bool:
        u = self.env.unwrapped
        self.actions = list(reversed(plan(u.inner, u.memory, str(subgoal.args[0])) or []))
        return bool(self.actions)

    def act(self, x, rng, explore: bool, epsilon):
        return self.actions.pop() if self.actions else None


class MiniGridDomain:
    """MiniGrid's registered envs as the hierarchy sees them (see the module docstring)."""

    name = "minigrid"
    env_id = _minigrid_envs.ENV_ID
    Settings = MiniGridSettings
    worlds = TASKS
    default_world = TASKS[0]
    world_help = "a registered MiniGrid env id, e.g. " + ", ".join(TASKS) + " (docs/minigrid.md)"
    ignore = ()
    fixed_world = False  # MiniGrid draws a new layout every episode
    record_budget = 200  # hilp record: the oracle's steps per trial
    record_subgoals = 40  # hilp record: attempts per episode at most

    def __init__(self, world: str = TASKS[0], settings: Optional[MiniGridSettings] = None):
        self._spent = 0
        self.settings = settings or MiniGridSettings()
        self.env = gym.make(self.env_id, **self.env_kwargs(world, self.settings))
        self.u = self.env.unwrapped
        self.world = world
        self.signature = Signature.from_file(self.rules_dir() / "signature.lp")
        self.budget = int(self.settings.budget)
        self.doubted_trials = int(self.settings.doubted_trials)
        self._offer = SubgoalOffer(self.signature, lambda g: str(g.args[0]) != START)
        self._target = ""
        self._carried = None
        self._near_by: Optional[int] = None  # steps to the trial's target after the last step (shaping)
        self._room_cells: dict = {}
        self._located: Optional[tuple] = None  # (name, _locate(name)) since the last step or restore
        self._won = False
        self.looked = 0  # env steps spent looking around after reaching a room, since construction
        self.pretrain_world_ids()  # a bad id fails here, before any work
        self.env.reset(seed=0)  # a world from the start, as the other domains have (the goal names its object)

    @classmethod
    def rules_dir(cls) -> Path:
        return Path(str(resources.files("hilp.rules").joinpath("minigrid")))

    @classmethod
    def env_kwargs(cls, world: str, settings: Optional[MiniGridSettings] = None) -> dict:
        return {"world": world}

    # -- labelling -------------------------------------------------------------------------------
    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        self._won = False
        self._located = None
        self._spent = self.u.inner.step_count  # the look-around turns count
        return self.u.symbolic_state()

    def state(self) -> frozenset:
        return self.u.symbolic_state()

    @property
    def goal(self) -> frozenset:
        if self.u.target is None:
            raise InputError(self.world, f"the mission {self.u.inner.mission!r} names no goal square and no object to pick up")
        return frozenset({atom("reach", self.u.target)})

    @property
    def truncated(self) -> bool:
        """MiniGrid's ``max_steps``, against every low-level step since reset, failed trials included."""
        return self._spent >= self.u.inner.max_steps

    @property
    def solved(self) -> bool:
        return self._won

    def subgoals(self, state: frozenset, known: frozenset = frozenset()) -> list:
        """``reach`` of the objects and rooms named in the state and in ``known`` (never
        ``start``, never a room either calls ``explored``: there is nothing left to see in it;
        never the object the state says is carried: no trial can start toward what is in hand;
        never the place the state says the agent is at, ``reach(X)`` itself, as robot navigation:
        standing in a door, a step of turning "reached" it again)."""
        held = {a.args[0] for a in state if a.pred == "carrying"}
        out = []
        for g in self._offer(state, known):
            seen_all = atom("explored", g.args[0])
            if g not in state and g.args[0] not in held and seen_all not in state and seen_all not in known:
                out.append(g)
        return out

    def save(self):
        return self.u.get_state(), self._won

    def restore(self, saved) -> None:
        world, self._won = saved
        self.u.set_state(world)
        self._located = None

    # -- one trial -------------------------------------------------------------------------------
    def begin(self, subgoal: Atom) -> None:
        self._target = str(subgoal.args[0])
        self._carried = self.u.inner.carrying
        self._room_cells = {}  # room name -> its walkable seen cells, found once per trial
        self._near_by = self._target_distance()

    def _locate(self, name: str):
        """``(kind, cells, is_open)`` of the target ``name`` as the agent knows it: an object's seen
        cell, or a room's walkable seen cells (none from inside it: no trial starts there); kind
        None where it is not known on the floor. Kept until the world steps or is restored
        (:meth:`step` asks it for the shaping, :meth:`option_input` again for the features)."""
        held = self._located
        if held is not None and held[0] == name:
            return held[1]
        found = self._find(name)
        self._located = (name, found)
        return found

    def _find(self, name: str):
        u = self.u.inner
        memory = self.u.memory
        room = memory.room_number(name)
        if room:
            if int(memory.rooms[tuple(int(v) for v in u.agent_pos)]) == room:
                return None, (), False
            cells = self._room_cells.get(name)
            if cells is None:
                cells = self._room_cells[name] = room_cells(memory, walkable(u, memory), room)
            return (ROOM, cells, False) if cells else (None, (), False)
        found = memory.objects(u).get(name)
        if found is None or found[1] is None:
            return None, (), False
        obj, pos = found
        return obj.type, (pos,), obj.type == "door" and obj.is_open

    def _nearest(self, cells) -> tuple:
        """``(cell, grid distance)`` of the one of ``cells`` nearest the agent (ties: the smallest cell)."""
        ax, ay = (int(v) for v in self.u.inner.agent_pos)
        d, cell = min((abs(c[0] - ax) + abs(c[1] - ay), c) for c in cells)
        return cell, d

    def option_input(self, subgoal: Atom) -> np.ndarray:
        u = self.u.inner
        x = np.zeros(N_INPUTS, dtype=np.float32)
        x[:_IMAGE] = self.u.image.reshape(-1) * _SCALE  # MiniGrid's observation of its last step
        kind, cells, is_open = self._locate(str(subgoal.args[0]))
        if kind is not None:
            pos, _ = self._nearest(cells)  # a room's nearest walkable seen cell
            rel = np.subtract(pos, u.agent_pos)
            x[_IMAGE + KINDS.index(kind)] = 1.0
            x[-5] = float(rel @ u.dir_vec) / u.grid.width
            x[-4] = float(rel @ u.right_vec) / u.grid.width
            x[-3] = float(is_open)
            x[-1] = 1.0
            if kind == "door" and u.carrying is not None:  # the key in hand opens it: opens(K, Y) of the labelling
                door = u.grid.get(*pos)
                x[-6] = float(u.carrying.type == "key" and door is not None and u.carrying.color == door.color)
        x[-2] = float(u.carrying is not None)
        return x

    def achieved(self, name: str) -> bool:
        """Whether ``reach(name)`` holds now: carried, or the agent stands on it (in it, for a room)."""
        u = self.u.inner
        room = self.u.memory.room_number(name)
        if room:
            return int(self.u.memory.rooms[tuple(int(v) for v in u.agent_pos)]) == room
        if u.carrying is not None and getattr(u.carrying, "hilp_name", None) == name:
            return True
        found = self.u.memory.objects(u).get(name)
        return found is not None and found[1] == tuple(int(v) for v in u.agent_pos)

    def step(self, action) -> Step:
        inner = self.u.inner
        locked = int(action) == inner.actions.toggle and self._facing_locked_target()
        _, reward, terminated, _, _ = self.env.unwrapped.step(int(action))
        self._located = None
        self._spent += 1
        self._won |= bool(terminated and reward > 0)
        success = self.achieved(self._target)
        frames = 1
        if success:
            self.u.place = self._target
            if self.u.memory.room_number(self._target):
                frames += self._look_around()
        carried = self.u.inner.carrying
        wrong = carried is not None and carried is not self._carried and not success
        shaping = 0.0
        if not success and self.settings.shaping:
            before, self._near_by = self._near_by, self._target_distance()
            if before is not None and self._near_by is not None:
                shaping = self.settings.shaping * (before - self._near_by)
        blocked = locked and self._facing_locked_target()  # toggled and still locked: no key of its colour in hand
        return Step(float(reward), success or terminated or wrong or blocked, success, blocked=blocked, frames=frames, shaping=shaping)

    def _facing_locked_target(self) -> bool:
        """Whether the cell the agent faces holds the trial's target, a locked door."""
        u = self.u.inner
        cell = u.grid.get(*u.front_pos)
        return cell is not None and cell.type == "door" and cell.is_locked and getattr(cell, "hilp_name", None) == self._target

    def _target_distance(self) -> Optional[int]:
        """The shaping potential's distance: grid (Manhattan) steps from the agent to the trial's
        target, plus ``settings.hand`` while something is carried and the target is to be picked up; None
        where the target is not known."""
        kind, cells, _ = self._locate(self._target)
        if kind is None:
            return None
        u = self.u.inner
        _, d = self._nearest(cells)
        if kind in PORTABLE and u.carrying is not None:  # MiniGrid picks up only with an empty hand: a drop is a step nearer
            d += self.settings.hand
        return d

    def _look_around(self) -> int:
        """Turn once around where the agent stands (``LOOK`` left turns, while the episode's
        steps last): the steps it took."""
        turns = 0
        while turns < LOOK and not self.truncated:
            self.env.unwrapped.step(self.u.inner.actions.left)
            self._located = None
            self._spent += 1
            turns += 1
        self.looked += turns
        return turns

    def relabel(self, option, trial: TrialLog) -> None:
        """No hindsight relabelling yet."""

    # -- the low level ---------------------------------------------------------------------------
    def oracle(self) -> MiniGridOracle:
        return MiniGridOracle(self.env)

    def make_option(self, config, seed: int):
        """The shared goal-conditioned DQN option over MiniGrid's observation and the target's
        features, with the domain's DQN settings (``settings.option``; ``config``, the room
        domain's, is not used)."""
        from hilp.agents.options import DQNOption

        return DQNOption(N_INPUTS, N_ACTIONS, self.settings.option, seed, initiation=can_start)

    def pretrain(self, option, steps: int, seed: int, progress=None) -> int:
        """Pre-train the shared option for about ``steps`` low-level steps (the last trial runs to
        its end) on subgoals it can reach: in layouts drawn from ``seed`` (of the run's world, taking
        turns, a layout each, with those of ``settings.pretrain_worlds``), trial after trial toward
        a target on a seen way from where the agent is (``connect`` or ``lock``: a key, a door —
        a locked one too, key in hand or not —, a room, the goal), learning from every step (:func:`hilp.agents.solver.run_trial`),
        a new layout when the episode ends or nothing is reachable. Returns the env steps taken,
        look-arounds included."""
        if steps <= 0:
            return 0
        from hilp.agents.solver import run_trial

        rng = np.random.default_rng([seed, 7])
        worlds = [self] + [MiniGridDomain(w, replace(self.settings, pretrain_worlds="")) for w in self.pretrain_world_ids()]
        done = idle = layouts = 0
        fresh = True
        d = self
        while done < steps:
            if idle >= IDLE_ROUNDS:  # layouts where nothing can be tried: stop rather than spin
                log.warning("minigrid pre-training stopped after %d steps: %d rounds in a row found nothing to try", done, idle)
                break
            if fresh:
                d = worlds[layouts % len(worlds)]  # the worlds take turns, a layout each
                d.reset(seed=int(rng.integers(2**31)))
                layouts += 1
                fresh = False
            pool = d._near(d.state())
            if not pool:
                fresh, idle = True, idle + 1
                continue
            trial = run_trial(d, pool[int(rng.integers(len(pool)))], option, d.budget, rng, learn=True)
            done += trial.steps
            idle = idle + 1 if trial.steps == 0 else 0
            fresh = d.truncated or d.solved or bool(d.u.terminated) or idle > 0
            if progress is not None:
                progress(done)
        return done

    def pretrain_world_ids(self) -> list:
        """``settings.pretrain_worlds`` as a list of ids (an :class:`InputError` for an id that is not a registered MiniGrid env)."""
        ids = [w.strip() for w in self.settings.pretrain_worlds.split(",") if w.strip()]
        for w in ids:
            try:
                check_world(w)
            except InputError as err:
                raise InputError("--minigrid-pretrain-worlds", str(err)) from None
        return [w for w in ids if w != self.world]

    # -- hilp record and hilp render -------------------------------------------------------------
    def explore(self, rng: np.random.Generator) -> Atom:
        """A subgoal the agent can reach now (``connect`` or ``lock`` from its place) with P_NEAR,
        else any object named in the state, so that a log holds successes and failures."""
        state = self.state()
        offered = self.subgoals(state)
        near = self._near(state, offered)
        pool = near if near and rng.random() < P_NEAR else offered
        if not pool:
            return atom("reach", START)  # nothing seen to reach: a failed attempt
        return pool[int(rng.integers(len(pool)))]

    def _near(self, state: frozenset, offered: Optional[list] = None) -> list:
        """The offered subgoals the state says lie on a seen way from the agent's place now
        (``connect``, or ``lock``: a locked door, key in hand or not)."""
        here = self.u.place
        offered = self.subgoals(state) if offered is None else offered
        return [g for g in offered if atom("connect", here, g.args[0]) in state or atom("lock", here, g.args[0]) in state]

    @classmethod
    def render_png(cls, world: str, path: str, seed: int = 0) -> None:
        import matplotlib.pyplot as plt

        from hilp.logic.fileio import atomic_open

        env = gym.make(cls.env_id, world=world, render_mode="rgb_array")
        env.reset(seed=seed)
        with atomic_open(path, "wb") as h:
            plt.imsave(h, env.render(), format="png")

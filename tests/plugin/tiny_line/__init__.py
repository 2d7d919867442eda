"""tiny_line: cells on a line, a gate that opens with a ticket — a whole hilp domain in one module.

The robot walks along ``n`` cells of ``WIDTH`` positions each, from cell ``s`` to cell ``n``. A
gate between cell ``g`` and ``g + 1`` lets it through only while it holds the ticket, which lies in
cell ``t`` and is picked up on entering it. A world is named ``short`` or ``long``, or spelled
``N,S,G,T``.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import register, registry

from hilp.agents.domain import Step, TrialLog
from hilp.logic.errors import InputError
from hilp.logic.plan import offered_subgoals
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, atom

WIDTH = 3  # positions per cell
WORLDS = {"short": (5, 2, 3, 1), "long": (7, 3, 5, 1)}  # name -> (cells, start cell, gate after cell, ticket cell)


def parse_world(world: str) -> tuple:
    if world in WORLDS:
        return WORLDS[world]
    try:
        n, s, g, t = (int(v) for v in world.split(","))
    except ValueError:
        raise InputError(world, f"not a tiny_line world: {', '.join(WORLDS)} or N,S,G,T") from None
    if not (1 <= s <= g < n and 1 <= t <= g):
        raise InputError(world, "needs 1 <= S <= G < N and 1 <= T <= G (start and ticket before the gate)")
    return n, s, g, t


class LineEnv(gym.Env):
    """Walk from cell S to the last cell; the gate after cell G opens only with the ticket of cell T.

    Actions: ``Discrete(2)``, 0 left, 1 right. Observation: the robot's position, one-hot, then
    whether it holds the ticket. Reward −1 a step, +10 on reaching the last cell (terminated).
    """

    metadata = {"render_modes": []}

    def __init__(self, world: str = "short"):
        self.world = world
        self.n, self.start, self.gate, self.ticket = parse_world(world)
        self.action_space = spaces.Discrete(2)
        self.observation_space = spaces.Box(0.0, 1.0, (self.n * WIDTH + 1,), np.float32)
        self.pos, self.held, self.done = 0, False, False

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self.pos, self.held, self.done = (self.start - 1) * WIDTH + 1, self.ticket == self.start, False
        return self._obs(), {}

    @property
    def cell(self) -> int:
        return self.pos // WIDTH + 1

    def step(self, action):
        to = min(max(self.pos + (1 if int(action) == 1 else -1), 0), self.n * WIDTH - 1)
        if {self.cell, to // WIDTH + 1} == {self.gate, self.gate + 1} and not self.held:
            to = self.pos  # the gate is shut
        self.pos = to
        self.held = self.held or self.cell == self.ticket
        reached = self.cell == self.n and not self.done
        self.done = self.done or reached
        return self._obs(), -1.0 + (10.0 if reached else 0.0), reached, False, {}

    def _obs(self) -> np.ndarray:
        x = np.zeros(self.observation_space.shape, np.float32)
        x[self.pos], x[-1] = 1.0, float(self.held)
        return x

    def symbolic_state(self) -> frozenset:
        s = {atom("at", self.cell), atom("ticket_in", self.ticket)}
        for x in range(1, self.n):
            kind = "gate" if x == self.gate else "path"
            s |= {atom(kind, x, x + 1), atom(kind, x + 1, x)}
        if self.held:
            s.add(atom("has_ticket"))
        return frozenset(s)


if "tiny/Line-v0" not in registry:
    register(id="tiny/Line-v0", entry_point=LineEnv, max_episode_steps=200)


@dataclass(frozen=True)
class LineSettings:
    budget: int = 8  # low-level steps one trial of the option may take


class WalkOracle:
    """Walks toward the subgoal cell (the oracle of ``hilp record``)."""

    reads_input = False

    def __init__(self, env: LineEnv):
        self.env, self.target = env, 0

    def begin(self, subgoal: Atom, x) -> bool:
        self.target = subgoal.args[0].value
        return True

    def act(self, x, rng, explore, epsilon):
        return 1 if self.target > self.env.cell else 0


class LineDomain:
    name = "tiny_line"
    env_id = "tiny/Line-v0"
    Settings = LineSettings
    worlds = tuple(WORLDS)
    default_world = "short"
    world_help = "tiny_line world: short, long, or N,S,G,T (N cells, start in S, a gate after cell G, the ticket in cell T)"
    ignore = ()
    fixed_world = True
    record_budget = 20
    doubted_trials = 0
    record_subgoals = 30

    def __init__(self, world: str = "short", settings: Optional[LineSettings] = None):
        self.settings = settings or LineSettings()
        self.env = gym.make(self.env_id, **self.env_kwargs(world, self.settings))
        self.u = self.env.unwrapped
        self.world = world
        self.signature = Signature.from_file(self.rules_dir() / "signature.lp")
        self.budget = self.settings.budget
        self.start = self.target = 0

    @classmethod
    def rules_dir(cls) -> Path:
        return Path(str(resources.files(__package__).joinpath("rules")))

    @classmethod
    def env_kwargs(cls, world: str, settings=None) -> dict:
        return {"world": world}

    def reset(self, seed: int) -> frozenset:
        self.env.reset(seed=seed)
        return self.u.symbolic_state()

    def state(self) -> frozenset:
        return self.u.symbolic_state()

    @property
    def goal(self) -> frozenset:
        return frozenset({atom("at", self.u.n)})

    @property
    def truncated(self) -> bool:
        return False  # no episode limit of its own: T_max high-level steps bound an episode

    @property
    def solved(self) -> bool:
        return self.u.done

    def subgoals(self, state: frozenset, known: frozenset = frozenset()) -> list:
        return offered_subgoals(state, self.signature, known)

    def save(self):
        return self.u.pos, self.u.held, self.u.done

    def restore(self, saved) -> None:
        self.u.pos, self.u.held, self.u.done = saved

    def begin(self, subgoal: Atom) -> None:
        self.start, self.target = self.u.cell, subgoal.args[0].value

    def option_input(self, subgoal: Atom) -> np.ndarray:
        u = self.u
        return np.array([self.target < u.cell, self.target > u.cell, u.pos % WIDTH / (WIDTH - 1), u.held], np.float32)

    def step(self, action) -> Step:
        _, reward, _, _, _ = self.u.step(action)
        return Step(reward, self.u.cell != self.start, self.u.cell == self.target)

    def relabel(self, option, trial: TrialLog) -> None:
        """No hindsight relabelling in this domain."""

    def oracle(self) -> WalkOracle:
        return WalkOracle(self.u)

    def make_option(self, config, seed: int):
        from hilp.agents.options import DQNOption

        return DQNOption(4, 2, config, seed)

    def pretrain(self, option, steps: int, seed: int, progress=None) -> int:
        if steps:
            raise InputError("--pretrain", "tiny_line has no option pre-training")
        return 0

    def explore(self, rng: np.random.Generator) -> Atom:
        here, n = self.u.cell, self.u.n
        near = [c for c in (here - 1, here + 1) if 1 <= c <= n]
        pool = near if rng.random() < 0.7 else list(range(1, n + 1))
        return atom("at", int(pool[int(rng.integers(len(pool)))]))

    @classmethod
    def render_png(cls, world: str, path: str, seed: int = 0) -> None:
        import matplotlib.pyplot as plt

        from hilp.logic.fileio import atomic_open

        n, _, gate, ticket = parse_world(world)
        strip = np.full((1, n * WIDTH, 3), 0.9)
        strip[0, (ticket - 1) * WIDTH + 1] = (0.9, 0.7, 0.1)
        strip[0, gate * WIDTH - 1] = (0.6, 0.1, 0.1)
        strip[0, -WIDTH:] = (0.3, 0.7, 0.3)
        with atomic_open(path, "wb") as h:
            plt.imsave(h, np.repeat(np.repeat(strip, 16, 0), 16, 1), format="png")

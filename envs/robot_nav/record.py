"""``hilp record --env robot_nav``: a random high-level explorer over the oracle's options.

Each episode starts from a fresh placement (the env seeded once with ``seed``, then continuing its
stream), and attempts random subgoals ``achieve_obj(Y)`` (Y other than the current place) until the
goal is reached or ``max_options`` attempts were made. The oracle is deterministic, so one trial per
attempt tells what K would. With ``noise`` P, each would-be success is recorded as a failure with
probability P (the world restored), drawn from the explorer's seeded generator.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Iterator, Optional

import numpy as np

from hilp.logic.transitions import Transition

from .env import RobotNavEnv
from .oracle import Oracle
from .subtask import Subtasks


def record(
    source,
    *,
    episodes: int = 20,
    seed: int = 0,
    noise: float = 0.0,
    on_episode: Optional[Callable[[], None]] = None,
    trials: int = 1,
    max_options: Optional[int] = None,
) -> Iterator[Transition]:
    """Transitions of ``episodes`` explorer episodes on layout ``source`` (a name or a JSON path)."""
    env = RobotNavEnv(source)
    name = f"robot_nav:{env.layout.name}"
    tasks = Subtasks(env, trials=trials)
    oracle = Oracle()
    rng = np.random.default_rng(seed)
    limit = 5 * env.n if max_options is None else max_options
    env.reset(seed=seed)
    for episode in range(episodes):
        if episode:
            env.reset()
        for _ in range(limit):
            choices = [i for i in range(1, env.n + 1) if i != env.at]
            target = int(rng.choice(choices))
            as_failure = bool(rng.random() < noise)
            outcome = tasks.attempt(target, oracle, record_as_failure=as_failure)
            yield dataclasses.replace(outcome.transition, episode=episode, env=name)
            if outcome.terminated:
                break
        if on_episode is not None:
            on_episode()

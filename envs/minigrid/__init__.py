"""MiniGrid (Farama) as a hilp world: the real registered envs, with a labelling of what the agent has seen.

Needs the optional ``minigrid`` package (``pip install 'hilp[minigrid]'``). Importing this package
registers ``hilp/MiniGrid-v0``: ``gym.make("hilp/MiniGrid-v0", world="MiniGrid-DoorKey-8x8-v0")``
is that MiniGrid env, stepped as it is, with the bookkeeping of :mod:`.labels` beside it
(:class:`.env.LabelledMiniGrid`). The domain that runs it is :mod:`hilp.agents.domains.minigrid`;
docs/minigrid.md is the manual.
"""

try:
    import minigrid  # noqa: F401  (registers the MiniGrid-* ids)
except ImportError as err:  # pragma: no cover - exercised by the subprocess test without minigrid
    raise ImportError("the minigrid package is not installed; install it with: pip install 'hilp[minigrid]'") from err

from gymnasium.envs.registration import register, registry

ENV_ID = "hilp/MiniGrid-v0"

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="hilp.envs.minigrid.env:LabelledMiniGrid")

"""Gymnasium environments of hilp, registered on import.

- ``hilp/Room-v0``: the paper's key-and-lock rooms (Section 5.1), ``gym.make("hilp/Room-v0", map="train")``.
- ``hilp/RobotNav-v0``: the paper's coloured-circles robot navigation on pymunk (Section 5.2),
  ``gym.make("hilp/RobotNav-v0", layout="train")``.

What the rest of hilp sees of them — labelling, subgoals, options — is their domain
(:mod:`hilp.agents.domains`), registered in the ``hilp.domains`` entry point group.
"""

from gymnasium.envs.registration import register, registry

_ENVS = {
    "hilp/Room-v0": dict(entry_point="hilp.envs.room.env:RoomEnv", max_episode_steps=500),
    "hilp/RobotNav-v0": dict(entry_point="hilp.envs.robot_nav.env:RobotNavEnv", max_episode_steps=1000),
}

for _id, _kwargs in _ENVS.items():
    if _id not in registry:
        register(id=_id, **_kwargs)

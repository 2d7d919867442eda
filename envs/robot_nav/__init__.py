"""The paper's robot navigation task (Section 5.2, Appendix D) on pymunk: ``hilp/RobotNav-v0``.

One concept per module:

- :mod:`.layout`: layouts (circles, ordering constraints, arena) from JSON, validated;
- :mod:`.placement`: random placement per episode, kept clear of the ``connect`` threshold;
- :mod:`.routes`: planned routes around circles and the oracle's step model (``connect``);
- :mod:`.physics`: the Point robot and walls in pymunk;
- :mod:`.sensors`: lidars and body sensors, the observation vector;
- :mod:`.env`: :class:`RobotNavEnv`, the Gymnasium environment;
- :mod:`.labels`: atoms of ``rules/robot_nav/signature.lp``;
- :mod:`.oracle`: the oracle controller;
- :mod:`.render`: pictures for ``render()`` and ``hilp render``.

The domain that hilp's agents, ``hilp record`` and ``hilp train`` see it through (subgoals, trials,
the option's input, the explorer) is :mod:`hilp.agents.domains.robot_nav`.
"""

from .layout import COLOURS, Layout, load_layout

__all__ = ["COLOURS", "Layout", "load_layout", "RobotNavEnv"]


def __getattr__(name: str):
    # The env imports gymnasium and pymunk; load it only when asked for.
    if name == "RobotNavEnv":
        from .env import RobotNavEnv

        return RobotNavEnv
    raise AttributeError(name)

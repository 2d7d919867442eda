"""The paper's room environment (Section 5.1): key-and-lock rooms as a gymnasium env.

- :mod:`.env` — :class:`RoomEnv`, registered as ``hilp/Room-v0``.
- :mod:`.maps` — map files: reading and validating them.
- :mod:`.layout` — a map compiled to lookup tables, and the labelling L(s).
- :mod:`.oracle` — the oracle low-level policy (shortest paths over what is known).
- :mod:`.render` — pictures: RGB frames, text, PNG files for ``hilp render``.

The domain that hilp's agents, ``hilp record`` and ``hilp train`` see it through (subgoals, trials,
the option's input, the explorer) is :mod:`hilp.agents.domains.room`.
"""

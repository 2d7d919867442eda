"""The paper's room environment (Section 5.1): key-and-lock rooms as a gymnasium env.

- :mod:`.env` — :class:`RoomEnv`, registered as ``hilp/Room-v0``.
- :mod:`.maps` — map files: reading and validating them.
- :mod:`.layout` — a map compiled to lookup tables, and the labelling L(s).
- :mod:`.subtask` — running an option for ``reach_room(Y)`` K times; the transition record.
- :mod:`.oracle` — the oracle low-level policy (shortest paths over what is known).
- :mod:`.record` — the random high-level explorer behind ``hilp record``.
- :mod:`.render` — pictures: RGB frames, text, PNG files for ``hilp render``.
"""

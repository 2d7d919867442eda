"""hilp's own domains, registered in the ``hilp.domains`` entry point group by hilp's ``pyproject.toml``.

- :mod:`.room` — the paper's key-and-lock rooms (``hilp/Room-v0``), worlds are room maps;
- :mod:`.robot_nav` — the paper's robot navigation (``hilp/RobotNav-v0``), worlds are layouts;
- :mod:`.minigrid` — Farama's MiniGrid through a labelling wrapper (``hilp/MiniGrid-v0``), worlds are
  registered MiniGrid env ids (optional extra ``hilp[minigrid]``).
"""

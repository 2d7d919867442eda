"""hilp's own domains, registered in the ``hilp.domains`` entry point group by hilp's ``pyproject.toml``.

- :mod:`.room` — the paper's key-and-lock rooms (``hilp/Room-v0``), worlds are room maps;
- :mod:`.robot_nav` — the paper's robot navigation (``hilp/RobotNav-v0``), worlds are layouts.
"""

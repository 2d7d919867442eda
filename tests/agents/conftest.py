"""Tiny maps for the agent tests: two rooms, so that an episode takes milliseconds."""

import pytest

LOCKED = """\
; start in room 1, target in room 2 behind a red lock; the red key lies in room 1
#########
#S.r#...#
#...R..T#
#...#...#
#########
"""

OPEN = """\
; two rooms joined by an open corridor
#########
#S..#...#
#.......#
#...#..T#
#########
"""


@pytest.fixture
def locked_map(tmp_path):
    path = tmp_path / "locked.txt"
    path.write_text(LOCKED)
    return str(path)


@pytest.fixture
def open_map(tmp_path):
    path = tmp_path / "open.txt"
    path.write_text(OPEN)
    return str(path)

SMALL_LAYOUT = """\
{
  "name": "small",
  "arena": [5.0, 5.0],
  "circles": ["red", "yellow", "grey"],
  "after": {"yellow": ["red"]},
  "circle_radius": 0.3,
  "min_spacing": 1.5
}
"""


@pytest.fixture
def small_layout(tmp_path):
    """Three circles in a 5 m arena, yellow only after red: robot-navigation episodes of seconds."""
    path = tmp_path / "small.json"
    path.write_text(SMALL_LAYOUT)
    return str(path)

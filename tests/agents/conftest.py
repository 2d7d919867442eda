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

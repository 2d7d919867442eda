"""Maps and layouts from other people: broken or unbounded ones end in one error line (issue 15)."""

import pytest

from hilp.envs.room.maps import MAX_ROOMS_PER_SIDE, parse_map
from hilp.logic.errors import InputError

KEY_NOWHERE = """\
#########
#S..#...#
#...B..T#
#...#...#
#########
"""

KEY_BEHIND_ITS_LOCK = """\
#############
#S..#...#...#
#...R.r.G..T#
#...#...#...#
#############
"""


def test_a_target_behind_a_lock_whose_key_exists_nowhere_is_refused():
    with pytest.raises(InputError, match=r"m:3:8: the target room 2 lies behind locks whose keys no reachable room holds"):
        parse_map(KEY_NOWHERE, "m")


def test_a_key_behind_its_own_lock_does_not_open_it():
    with pytest.raises(InputError, match="behind locks whose keys no reachable room holds"):
        parse_map(KEY_BEHIND_ITS_LOCK.replace(".r.", "..."), "m")
    with pytest.raises(InputError, match="behind locks"):
        parse_map(KEY_BEHIND_ITS_LOCK, "m")  # the red key lies behind the red lock itself
    opened = KEY_BEHIND_ITS_LOCK.replace("#S..#", "#Sr.#").replace(".r.", "...").replace("G..T", "R..T")
    assert parse_map(opened, "m").target_room == 3


def test_a_huge_map_is_refused_before_it_is_drawn(cli, tmp_path):
    side = MAX_ROOMS_PER_SIDE + 1
    rows = ["#" * (4 * side + 1)]
    for _ in range(side):
        rows += ["#" + "...#" * side] * 3 + ["#" * (4 * side + 1)]
    path = tmp_path / "big.txt"
    path.write_text("\n".join(rows) + "\n")
    rc, _, err = cli("render", "--env", "room", "--world", str(path), "-o", str(tmp_path / "big.png"))
    assert rc == 2 and f"the map has {side}×{side} rooms; at most {MAX_ROOMS_PER_SIDE} a side" in err
    assert not (tmp_path / "big.png").exists()


def test_a_layout_of_invalid_utf8_names_its_place(cli, tmp_path):
    path = tmp_path / "l.json"
    path.write_bytes(b'{"arena": [10, 10],\n "circles": ["r\xffd"]}')
    rc, _, err = cli("record", "--env", "robot_nav", "--layout", str(path), "-o", str(tmp_path / "x.jsonl"))
    assert rc == 2 and "l.json:2:16: not UTF-8 text" in err

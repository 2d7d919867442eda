"""Map files: the built-in maps, and validation errors that name line:column."""

from __future__ import annotations

import pytest

from hilp.envs.room.maps import BUILTIN_MAPS, load_map, parse_map
from hilp.logic.errors import InputError

# A valid 2×2-room map: start in room 1, target in room 2, a red key in room 3 and a red lock 3-4.
BASE = [
    "#########",
    "#S..#...#",
    "#.......#",
    "#...#..T#",
    "##.######",
    "#...#...#",
    "#.r.R...#",
    "#...#...#",
    "#########",
]


def edit(lines, line: int, col: int, ch: str) -> str:
    """The map with the character at 1-based line:col replaced."""
    rows = lines.splitlines() if isinstance(lines, str) else list(lines)
    row = rows[line - 1]
    rows[line - 1] = row[: col - 1] + ch + row[col:]
    return "\n".join(rows) + "\n"


def text(lines) -> str:
    return "\n".join(lines) + "\n"


def test_base_map_is_valid():
    m = parse_map(text(BASE), "base.txt")
    assert (m.room_rows, m.room_cols, m.start_room, m.target_room) == (2, 2, 1, 2)
    assert m.keys == {3: "red"}
    assert sorted((c.a, c.b, c.color) for c in m.corridors) == [(1, 2, None), (1, 3, None), (3, 4, "red")]


@pytest.mark.parametrize(
    "source, where, message",
    [
        (edit(BASE, 3, 3, "x"), "3:3", "unknown character 'x'"),
        (edit(BASE, 6, 2, "R"), "6:2", "lock 'R' is not on a corridor"),
        (edit(BASE, 2, 2, "."), "", "no start 'S'"),
        (edit(BASE, 4, 8, "."), "", "no target 'T'"),
        (edit(BASE, 3, 5, "#"), "4:8", "cannot be reached from the start room 1, even with every key"),
        (text(BASE[:5] + [BASE[5] + "#"] + BASE[6:]), "6:10", "every row has the same length"),
        (text(BASE[:5] + ["#..."] + BASE[6:]), "6:5", "every row has the same length"),
        (edit(BASE, 5, 2, "r"), "5:2", "key 'r' must lie inside a room"),
        (edit(BASE, 5, 3, "S"), "5:3", "the start 'S' must lie inside a room"),
        (edit(BASE, 8, 2, "g"), "8:2", "room 3 holds a second key (the first is at base.txt:7:3)"),
        (edit(BASE, 4, 5, "."), "4:5", "a second corridor between rooms 1 and 2 (the first is at base.txt:3:5)"),
        (text(BASE[:7] + BASE[8:]), "8", "a map of R×C rooms is (4R+1)×(4C+1)"),
        (edit(BASE, 1, 3, "."), "1:3", "the outer border must be wall"),
        (edit(BASE, 5, 5, "."), "5:5", "a wall corner"),
        (edit(BASE, 3, 3, "#"), "3:3", "wall '#' inside room 1"),
        (edit(BASE, 2, 3, "T"), "4:8", "a second 'T' (the first is at base.txt:2:3)"),
        (edit(edit(BASE, 4, 8, "."), 3, 3, "T"), "3:3", "the target lies in the start room 1"),
        ("; only a comment\n\n", "", "the map has no rows"),
    ],
)
def test_invalid_map_is_refused_with_its_place(source, where, message):
    with pytest.raises(InputError) as err:
        parse_map(source, "base.txt")
    expected = f"base.txt:{where}: " if where else "base.txt: "
    assert str(err.value).startswith(expected), str(err.value)
    assert message in str(err.value)


def test_comment_and_blank_lines_count_for_line_numbers():
    source = "; a comment\n\n" + edit(BASE, 3, 3, "x")
    with pytest.raises(InputError, match=r"^base.txt:5:3: unknown character"):
        parse_map(source, "base.txt")


def test_lock_in_wall_without_its_key_anywhere_is_allowed():
    m = parse_map(edit(BASE, 7, 3, "."), "base.txt")
    assert m.keys == {}


def test_map_file_is_loaded_by_path(tmp_path):
    path = tmp_path / "mine.txt"
    path.write_text(text(BASE))
    m = load_map(str(path))
    assert m.name == "mine" and m.target_room == 2


def test_map_file_errors_name_the_path(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text(edit(BASE, 3, 3, "?"))
    with pytest.raises(InputError, match=rf"^{path}:3:3: unknown character"):
        load_map(str(path))


def test_missing_map_names_the_built_in_ones():
    with pytest.raises(InputError, match="not a built-in map"):
        load_map("no-such-map")


@pytest.mark.parametrize("name", BUILTIN_MAPS)
def test_built_in_maps_load(name):
    m = load_map(name)
    assert m.name == name and m.n_rooms >= 16


def test_train_map_is_the_papers_17x17_with_red_and_green_pairs():
    m = load_map("train")
    assert (m.height, m.width, m.room_rows, m.room_cols) == (17, 17, 4, 4)
    assert set(m.keys.values()) == {"red", "green"}
    assert sorted(c.color for c in m.corridors if c.color) == ["green", "red"]


def test_test1_has_more_locks_and_test2_is_larger():
    locks = lambda m: sum(1 for c in m.corridors if c.color)  # noqa: E731
    train, test1, test2 = (load_map(n) for n in BUILTIN_MAPS)
    assert locks(test1) > locks(train)
    assert test2.n_rooms > train.n_rooms

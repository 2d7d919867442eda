"""Layouts load from the shipped JSON files or the user's, and bad ones fail with clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hilp.cli import main
from hilp.envs.robot_nav.env import RobotNavEnv
from hilp.envs.robot_nav.layout import COLOURS, load_layout
from hilp.envs.robot_nav.placement import BAND, place, solvable
from hilp.logic.errors import InputError

GOOD = {"arena": [10, 8], "circles": ["red", "blue", "yellow"], "after": {"yellow": ["red"]}}


def write(tmp_path, obj, name="custom.json"):
    path = tmp_path / name
    path.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return path


def test_built_in_layouts_are_the_papers():
    train, test1, test2 = (load_layout(n) for n in ("train", "test1", "test2"))
    assert train.circles == ("red", "yellow", "grey", "black")
    assert len(test1.circles) == 8 and set(test1.circles) == set(train.circles)
    assert test1.circles.count("red") == 2
    assert set(test2.circles) == set(COLOURS) and len(test2.circles) == 6
    for lay in (train, test1, test2):
        assert lay.after == {"yellow": ("red",), "black": ("grey",)}


def test_custom_layout_file_runs(tmp_path):
    env = RobotNavEnv(str(write(tmp_path, GOOD)))
    env.reset(seed=0)
    assert env.layout.name == "custom" and env.n == 3
    assert env.layout.counts("blue", frozenset()) and not env.layout.counts("yellow", frozenset())


@pytest.mark.parametrize(
    "change, message",
    [
        ({"arena": [10]}, "key 'arena': must be \\[width, height\\]"),
        ({"arena": [1, 10]}, "key 'arena': width and height must lie in"),
        ({"circles": []}, "key 'circles': must be a non-empty list"),
        ({"circles": ["red", "purple"]}, "key 'circles\\[1\\]': unknown colour 'purple'"),
        ({"after": {"yellow": ["grey"]}}, "key 'after.yellow': colour 'grey' has no circle"),
        ({"after": {"red": ["red"]}}, "cannot come after itself"),
        ({"after": {"red": ["yellow"], "yellow": ["red"]}}, "form a cycle"),
        ({"after": {"yellow": "red"}}, "key 'after.yellow': must be a list"),
        ({"circle_radius": 3}, "key 'circle_radius'"),
        ({"min_spacing": 0.2}, "key 'min_spacing'"),
        ({"colour": "red"}, "key 'colour': unknown key"),
    ],
)
def test_bad_layouts_name_the_file_and_key(tmp_path, change, message):
    path = write(tmp_path, {**GOOD, **change})
    with pytest.raises(InputError, match=message) as err:
        load_layout(str(path))
    assert str(err.value).startswith(str(path))


def test_missing_key_is_reported(tmp_path):
    with pytest.raises(InputError, match="missing key 'circles'"):
        load_layout(str(write(tmp_path, {"arena": [10, 10]})))


def test_invalid_json_names_the_line(tmp_path):
    path = write(tmp_path, '{\n  "arena": [10, 10],\n  "circles": ["red",]\n}')
    with pytest.raises(InputError, match=r"custom\.json:3:\d+: not valid JSON"):
        load_layout(str(path))


def test_unknown_layout_name_is_an_error():
    with pytest.raises(InputError, match="no such layout"):
        load_layout("train2")


def test_cli_reports_a_bad_layout_with_exit_code_2(tmp_path, capsys):
    path = write(tmp_path, {**GOOD, "circles": ["red", "purple"]})
    assert main(["record", "--env", "robot_nav", "--layout", str(path), "--episodes", "1", "-o", str(tmp_path / "x.jsonl")]) == 2
    assert "purple" in capsys.readouterr().err


def test_too_crowded_arena_is_refused(tmp_path, capsys):
    path = str(write(tmp_path, {"arena": [3, 3], "circles": ["red"] * 6}))
    lay = load_layout(path)
    with pytest.raises(InputError, match="no placement"):
        place(lay, np.random.default_rng(0), 300)
    assert main(["record", "--env", "robot_nav", "--world", path, "--episodes", "1", "-o", str(tmp_path / "log.jsonl")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no placement" in err[0] and not (tmp_path / "log.jsonl").exists()


@pytest.mark.parametrize("name", ["train", "test1", "test2"])
def test_placements_keep_spacing_and_stay_clear_of_the_threshold(name):
    lay = load_layout(name)
    rng = np.random.default_rng(0)
    unconnected = 0
    for _ in range(8):
        p = place(lay, rng, 300)
        gaps = np.linalg.norm(p.centres[:, None] - p.centres[None], axis=2) + np.eye(len(p.centres)) * 99
        assert gaps.min() >= lay.min_spacing
        assert np.linalg.norm(p.centres - p.start, axis=1).min() >= 1.0
        assert all(not (1 - BAND) * 300 <= n <= (1 + BAND) * 300 for n in p.steps.values())
        unconnected += len(p.steps) - len(p.connected(300))
    assert unconnected > 0  # the arena is big enough that some pairs are out of reach


def test_solvable_follows_connect_and_the_ordering_constraints():
    lay = load_layout("train")  # red 1, yellow 2 (after red), grey 3, black 4 (after grey)
    full = {(a, b) for a in ("start", 1, 2, 3, 4) for b in (1, 2, 3, 4) if a != b}
    assert solvable(lay, full)
    assert not solvable(lay, {("start", 4)} | {(a, b) for a, b in full if a != "start"})  # only black first
    assert not solvable(lay, {p for p in full if p not in {(1, 2), (3, 2), (4, 2)}} - {("start", 2)})  # yellow only from start
    chain = {("start", 1), (1, 2), (2, 3), (3, 4)}
    assert solvable(lay, chain) and not solvable(lay, chain - {(2, 3)})
    assert not solvable(lay, {(b, a) for a, b in chain if a != "start"} | {("start", 2)})  # yellow first does not count


@pytest.mark.parametrize("name", ["train", "test1", "test2"])
def test_every_placement_can_be_solved(name):
    lay = load_layout(name)
    rng = np.random.default_rng(1)
    for _ in range(25):
        p = place(lay, rng, 300)
        assert solvable(lay, set(p.connected(300)))


def test_with_no_solvable_placement_the_first_clear_one_is_used_and_said(monkeypatch, caplog):
    from hilp.envs.robot_nav import placement

    monkeypatch.setattr(placement, "solvable", lambda layout, connected: False)
    monkeypatch.setattr(placement, "_warned", set())
    a = place(load_layout("train"), np.random.default_rng(0), 300)
    b = place(load_layout("train"), np.random.default_rng(0), 300)
    assert np.array_equal(a.centres, b.centres) and all(not (1 - BAND) * 300 <= n <= (1 + BAND) * 300 for n in a.steps.values())
    assert [r.getMessage() for r in caplog.records] == ["layout 'train' with T_s = 300: no placement in 50 draws lets every colour be visited; episodes may be unsolvable"]

"""Planned routes keep clear of every circle but the target, and are shortest-path sane."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.envs.robot_nav.layout import load_layout
from hilp.envs.robot_nav.placement import place
from hilp.envs.robot_nav.routes import Planner, Route


def segment_gap(a, b, p) -> float:
    d = b - a
    t = np.clip(np.dot(p - a, d) / max(np.dot(d, d), 1e-12), 0.0, 1.0)
    return float(np.linalg.norm(a + t * d - p))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), name=st.sampled_from(["train", "test1", "test2"]))
def test_routes_avoid_other_circles_and_are_no_shorter_than_straight(seed, name):
    lay = load_layout(name)
    p = place(lay, np.random.default_rng(seed), 300)
    planner = p.planner
    for target in range(planner.n):
        route = planner.route(p.start, target)
        assert math.isfinite(route.length)
        assert np.allclose(route.waypoints[0], p.start) and np.allclose(route.waypoints[-1], p.centres[target])
        assert route.length >= np.linalg.norm(p.centres[target] - p.start) - 1e-9
        for a, b in zip(route.waypoints, route.waypoints[1:]):
            for m in range(planner.n):
                if m != target:
                    assert segment_gap(a, b, p.centres[m]) >= planner.keep_out - 1e-6
            assert (a >= 0.3 - 1e-9).all() and a[0] <= lay.width - 0.3 and a[1] <= lay.height - 0.3


def test_a_circle_in_the_way_is_gone_around():
    planner = Planner(np.array([[5.0, 5.0], [8.0, 5.0]]), 0.3, 13.0, 13.0)
    straight = planner.route(np.array([2.0, 5.0]), 0, exclude=()).length
    around = planner.route(np.array([2.0, 5.0]), 1)
    assert around.length > 6.0 and around.turning > 0 and len(around.waypoints) > 2
    assert math.isclose(straight, 3.0)


def test_steps_grow_with_length_and_turning():
    short = Route(np.zeros((2, 2)), 2.0, 0.0).steps(0.3)
    long = Route(np.zeros((2, 2)), 4.0, 0.0).steps(0.3)
    bent = Route(np.zeros((3, 2)), 4.0, 1.0).steps(0.3)
    assert short < long < bent
    assert Route(np.zeros((1, 2)), math.inf, 0.0).steps(0.3) == math.inf

"""The wrapper's per-step shortcuts give what the long way gives: the view read off the step's own
observation, the objects computed once per step, the option's input from the step's image."""

import numpy as np
import pytest

pytest.importorskip("minigrid")

from hilp.agents.domains.minigrid import N_ACTIONS, TASKS, MiniGridDomain  # noqa: E402
from hilp.envs.minigrid.labels import Memory, visible_cells  # noqa: E402


def fresh_objects(memory, u):
    m = memory.copy()  # no cached objects: computed from the seen cells now
    return m.objects(u)


@pytest.mark.parametrize("world", TASKS + ("MiniGrid-Dynamic-Obstacles-6x6-v0",))  # (its balls move by themselves)
def test_the_shortcuts_equal_the_long_way_on_random_walks(world):
    d = MiniGridDomain(world)
    rng = np.random.default_rng(1)
    d.reset(seed=3)
    saved = d.save()
    for i in range(150):
        d.step(int(rng.integers(N_ACTIONS)))
        u, inner = d.u, d.u.inner
        assert np.array_equal(u.image, inner.gen_obs()["image"])
        assert sorted(visible_cells(inner, u.image)) == sorted(visible_cells(inner))
        assert d.u.memory.objects(inner) == fresh_objects(d.u.memory, inner)
        if i == 75:  # a restored world brings its image with it
            d.restore(saved)
            assert np.array_equal(d.u.image, d.u.inner.gen_obs()["image"])
        if u.terminated:
            d.reset(seed=4 + i)


def test_memory_from_images_sees_what_memory_from_the_mask_sees():
    d = MiniGridDomain("MiniGrid-KeyCorridorS3R3-v0")
    d.reset(seed=5)
    slow = Memory.__new__(Memory)
    slow.seen = d.u.memory.seen.copy()
    slow.counts, slow._objects = {}, None
    rng = np.random.default_rng(2)
    for _ in range(100):
        d.step(int(rng.integers(N_ACTIONS)))
        for x, y in visible_cells(d.u.inner):
            slow.seen[x, y] = True
        assert np.array_equal(slow.seen, d.u.memory.seen)

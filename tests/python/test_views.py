"""The particle arrays are numpy views of the world's memory: no copy, read-only, and a view
kept across steps shows the world's present values, never scratch data."""
import numpy as np
import pytest

import buoy
from conftest import SMALL_DAM

ARRAYS = ["x", "y", "z", "vx", "vy", "vz", "density", "pressure", "ids"]


def test_arrays_are_read_only_views_without_a_copy():
    w = buoy.World(buoy.load_scene(SMALL_DAM), threads=1)
    n = len(w)
    assert n > 1000
    for name in ARRAYS:
        a, b = getattr(w, name), getattr(w, name)
        assert a.shape == (n,)
        assert a.dtype == (np.uint32 if name == "ids" else np.float32)
        assert not a.flags.owndata and not a.flags.writeable
        # The same memory each time: the world's own.
        assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
        assert np.shares_memory(a, b)
        with pytest.raises(ValueError):
            a[0] = 1
    assert w.live_views == 0 or w.live_views > 0  # counted (checked below)


def test_views_are_counted_and_released():
    w = buoy.World(buoy.load_scene(SMALL_DAM))
    assert w.live_views == 0
    x, y = w.x, w.y
    assert w.live_views == 2
    del x
    assert w.live_views == 1
    del y
    assert w.live_views == 0


def test_a_view_kept_across_steps_shows_the_present_state():
    w = buoy.World(buoy.load_scene(SMALL_DAM), threads=2)
    x, ids, vy = w.x, w.ids, w.vy
    before = x.copy()
    for _ in range(15):
        w.step()
    w.refresh()
    n = len(x)
    assert len(w) >= n
    assert not np.array_equal(x, before), "the particles moved"
    assert np.array_equal(x, w.x[:n])
    assert np.array_equal(ids, w.ids[:n])
    assert np.array_equal(vy, w.vy[:n])
    assert x.__array_interface__["data"][0] == w.x.__array_interface__["data"][0]


def test_views_do_not_change_the_results():
    def run(keep_views):
        w = buoy.World(buoy.load_scene(SMALL_DAM), threads=2)
        held = [getattr(w, name) for name in ARRAYS] if keep_views else []
        w.advance_to(0.03)
        w.refresh()
        order = np.argsort(w.ids)
        result = (w.x[order].copy(), w.vy[order].copy(), w.density[order].copy())
        del held
        return result

    for a, b in zip(run(True), run(False)):
        assert np.array_equal(a, b)


def test_pour_and_restore_wait_for_the_views():
    w = buoy.World(buoy.load_scene(SMALL_DAM))
    state = w.save_state()
    x = w.x
    with pytest.raises(BufferError, match="numpy view"):
        w.pour(100)
    with pytest.raises(BufferError):
        w.restore_state(state)
    del x
    w.pour(100)
    w.restore_state(state)


def test_positions_and_velocities_are_n_by_3_copies():
    w = buoy.World(buoy.load_scene(SMALL_DAM))
    w.advance_to(0.01)
    p, v = w.positions, w.velocities
    assert p.shape == (len(w), 3) and v.shape == (len(w), 3)
    assert np.array_equal(p[:, 1], w.y) and np.array_equal(v[:, 2], w.vz)
    assert p.flags.owndata and not np.shares_memory(p, w.x)

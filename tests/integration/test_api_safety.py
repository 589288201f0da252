"""The Python API's edges (issue 19, item 9): every failure of the core is a SloshError, no panic
reaches Python, a simulation read while another thread advances it says so, and `snapshot()` gives
a state that the next advance does not change."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest
import slosh
from helpers import MINIMAL_CASE
from slosh import _core
from slosh.case import parse_case
from slosh.run.runner import simulation_of


@pytest.fixture
def sim(tmp_path):
    return simulation_of(parse_case(MINIMAL_CASE, "case.yaml", tmp_path))[0]


def test_every_core_error_is_a_slosh_error_and_exported():
    for name in ("InputError", "DivergedError", "InternalError", "BusyError"):
        assert issubclass(getattr(slosh, name), slosh.SloshError) and getattr(slosh, name) is getattr(_core, name)


def test_a_state_that_moves_a_wall_is_refused_before_it_can_reach_the_neighbour_search(sim):
    # It panicked the neighbour search (capacity overflow) as a PanicException, which
    # `except Exception` does not catch.
    position = np.array(sim.position)
    position[-1] = [1e15, 1e15]  # the last particle is a wall's
    with pytest.raises(slosh.InputError, match=r"position\[\d+\] moves a wall particle"):
        sim.restore_state(position, np.zeros_like(position), np.zeros(len(position)), 0.0, 0)
    assert sim.advance(steps=1)["steps"] == 1  # the simulation goes on


def test_reading_while_another_thread_advances_is_a_busy_error_not_a_panic(sim):
    errors: list[BaseException] = []
    worker = threading.Thread(target=lambda: sim.advance(steps=3000))
    worker.start()
    try:
        while worker.is_alive() and not errors:
            try:
                sim.position  # noqa: B018 - the read is the test
            except BaseException as e:
                errors.append(e)
            time.sleep(0.001)
    finally:
        worker.join()
    assert errors, "the advance ended before a read could overlap it"
    assert isinstance(errors[0], slosh.BusyError), repr(errors[0])
    assert "advancing in another thread" in str(errors[0])
    assert np.all(np.isfinite(sim.position))  # readable again once advance returned


def test_a_snapshot_is_a_copy_the_next_advance_does_not_change(sim):
    sim.advance(steps=2)
    view, snap = sim.position, sim.snapshot()
    before = np.array(view)
    assert snap["step_count"] == 2 and np.array_equal(snap["position"], before)
    assert not view.flags.writeable and snap["position"].flags.writeable
    sim.advance(steps=5)
    assert np.array_equal(snap["position"], before)
    assert not np.array_equal(view, before)  # the view is live

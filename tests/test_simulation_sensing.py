"""Sec. 5.1-5.2 sensing schemes: the enum, the names the CLI takes, the frame schedule."""

import json

import numpy as np
import pytest

from tactstiff import simulation
from tactstiff.params import HAND, TACTILE_ARRAY
from tactstiff.simulation import sensing, stability
from tactstiff.simulation.sensing import Sensing


def test_enum_matches_the_sensing_names():
    assert {name: int(s) for name, s in simulation.SENSING.items()} == {
        "none": 0,
        "tactile_filtered": 1,
        "tactile_interpolated": 2,
        "model": 3,
        "perfect": 4,
    }
    for member in Sensing:
        assert simulation.SENSING[member.name.lower()] is member
    assert simulation.SENSING is sensing.SENSING
    assert simulation.controller.SENSING is sensing.SENSING  # old import path


def test_schemes_are_the_tactile_names_in_the_papers_order():
    assert stability.SCHEMES == ("tactile_filtered", "tactile_interpolated", "model")
    assert all(type(s) is str for s in stability.SCHEMES)
    assert [s.uses_tactile for s in Sensing] == [False, True, True, True, False]
    codes = np.array([int(s) for s in Sensing])
    np.testing.assert_array_equal(sensing.is_tactile(codes), [False, True, True, True, False])


def test_trials_store_plain_int_codes():
    trials = simulation.make_trials(["none", Sensing.MODEL, 4, "tactile_filtered"])
    assert trials.sensing.dtype == np.int64
    codes = trials.sensing.tolist()
    assert codes == [0, 3, 4, 1] and all(type(c) is int for c in codes)
    assert json.dumps(codes) == "[0, 3, 4, 1]"
    with pytest.raises(ValueError, match="sensing codes"):
        simulation.make_trials(5)


def test_frame_schedule_and_filter_gain():
    ticks = np.arange(200)
    due = sensing.frame_due(ticks, TACTILE_ARRAY.scan_rate)
    assert due.sum() == 200 * TACTILE_ARRAY.scan_rate / HAND.servo_rate
    np.testing.assert_array_equal(np.flatnonzero(due), np.arange(0, 200, 20))  # 25 Hz: 20 ticks
    assert sensing.frame_due(ticks, HAND.servo_rate).all()
    alpha = sensing.filter_gain()
    assert alpha == pytest.approx(1 - np.exp(-2 * np.pi * 100.0 / 500.0))


def test_spectral_radius_names_the_scheme():
    with pytest.raises(ValueError, match="scheme"):
        stability.spectral_radius(0.1, "telepathy", 25.0)

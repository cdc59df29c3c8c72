"""N fingers around a cylinder (tactstiff.studies.multifinger) and its command."""

import itertools

import numpy as np
import pytest

from tactstiff import grasp3d
from tactstiff.cli import main
from tactstiff.studies.multifinger import ring_grasp


@pytest.fixture(scope="module")
def tripod():
    return ring_grasp(3, 0.010, 0.0157, 0.5, 5.0)


def test_the_tripods_worst_axis_and_E_are_the_grasp3d_ones(tripod):
    """The study's worst axis is the one normal to a finger's radial line (30 deg), its limit
    the certified 11.01-11.02 deg, and E the 6 x 6 of grasp3d at 5 deg about that axis."""
    azimuth, limit = tripod.worst
    assert azimuth == pytest.approx(30.0) and limit.low == pytest.approx(11.0095, abs=1e-3)
    assert tripod.best[0] in (0.0, 60.0) and tripod.best[1].value > limit.value + 2
    from scipy.spatial.transform import Rotation

    ring = grasp3d.ring_contacts(0.010, 0.0157, 3)
    axis = np.array([np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0])
    tilted = Rotation.from_rotvec(np.radians(5.0) * axis).as_matrix()
    expected = grasp3d.stiffness_error_3d(ring(tilted)[0], ring(np.eye(3))[0])
    np.testing.assert_allclose(tripod.E, expected, rtol=0, atol=1e-15)


def test_a_grasp_that_is_not_force_closure_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="not force closure: the contact wrenches span 5 of"):
        ring_grasp(fingers=2)


def test_the_command_prints_the_study_and_refuses_two_fingers(tripod, capsys):
    assert main(["grasp3d", "--mu", "0.5"]) == 0
    out = capsys.readouterr().out
    low, high = tripod.worst[1].low, tripod.worst[1].high
    assert f"{low:.2f}-{high:.2f} deg about the worst axis (30 deg" in out
    assert "free about the cylinder's axis" in out and "tau_z" in out
    assert main(["grasp3d", "--fingers", "2", "--mu", "0.5"]) == 2
    err = capsys.readouterr().err
    assert "not force closure" in err and err.count("\n") == 1


def test_four_fingers_around_a_cylinder_hold_longest_about_a_diagonal():
    """Four tips 90 deg apart (mu = 0.5): force closure; the tilt limit grows from the axis
    through two opposed fingers (0 deg, where the other two fingers' radial lines are normal
    to it; 11.01 deg, as about the tripod's worst axis, where a finger's radial line is also
    normal to the axis) to the diagonal (45 deg, 18.4 deg)."""
    four = ring_grasp(fingers=4, mu=0.5)
    assert four.closure.holds
    azimuth, worst = four.worst
    assert azimuth == 0.0 and four.best[0] == pytest.approx(45.0)
    limits = [lim.low for lim in four.limits]
    assert all(a < b for a, b in itertools.pairwise(limits))
    assert worst.low == pytest.approx(11.0095, abs=1e-3) and four.best[1].value > 18.0

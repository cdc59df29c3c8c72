"""Sec. 5 simulation seams: the compiled kernel's parameter vector and contact outputs."""

from dataclasses import fields, replace

import numpy as np

from tactstiff import simulation
from tactstiff.params import SIMULATION, SimulationModel
from tactstiff.simulation import physics


def _distinct_model() -> SimulationModel:
    """A model whose kernel fields all differ, so a misplaced index shows."""
    return replace(SIMULATION, **{f: 1.0 + k / 8 for k, f in enumerate(physics.MODEL_FIELDS)})


def test_parameter_vector_round_trips_by_name():
    model = _distinct_model()
    p = physics.model_vector(model)
    assert p.shape == (len(physics.MODEL_FIELDS),)
    for name in physics.MODEL_FIELDS:
        assert p[getattr(physics, f"P_{name.upper()}")] == getattr(model, name), name


def test_parameter_indices_cover_the_vector_once():
    indices = {k: v for k, v in vars(physics).items() if k.startswith("P_")}
    assert sorted(indices) == sorted(f"P_{f.upper()}" for f in physics.MODEL_FIELDS)
    assert sorted(indices.values()) == list(range(len(physics.MODEL_FIELDS)))
    assert set(physics.MODEL_FIELDS) <= {f.name for f in fields(SimulationModel)}


def test_kernel_normal_forces_match_contact_wrench():
    # the two readers of the kernel's contact output (advance and contact_wrench) agree
    trials = simulation.make_trials(["none"] * 3, noise=False)
    s = simulation.grasped_state(trials, [0.0, 4.0, -7.0])
    mu = np.ascontiguousarray(trials.mu)
    normal = np.zeros((2, trials.n))
    physics.advance_state(s, 0, np.zeros_like(s.tip), mu, physics.model_vector(SIMULATION), normal)
    wrench = physics.contact_wrench(s, trials.mu, SIMULATION)
    np.testing.assert_array_equal(wrench["normal"], normal)
    assert (normal > 0).all()
    np.testing.assert_allclose(wrench["point"], simulation.contact_points(s, SIMULATION))
    # on the fingers: equal and opposite to the tip forces on the peg
    np.testing.assert_allclose(wrench["force_tip"].sum(axis=0), -wrench["force_peg"], atol=1e-12)


def test_clockwise_degrees_round_trip():
    deg = np.array([-14.0, 0.0, 6.5])
    theta = physics.theta_from_clockwise_deg(deg)
    assert (theta[deg > 0] < 0).all()  # clockwise: towards finger 2, negative theta
    np.testing.assert_array_equal(physics.clockwise_deg(theta), deg)


def test_sliding_the_peg_along_its_faces_leaves_the_contact_forces():
    # the neutral direction of the held grasp (stability.NEUTRAL_MODES): with the stick
    # stretches kept, moving the peg along its own faces changes no contact force, only the
    # torque about the centre of mass, by -delta e_y x F
    from tactstiff.simulation import stability

    trials = simulation.make_trials(["none"] * 2, noise=False)
    s = simulation.grasped_state(trials, [0.0, 3.0])
    s.stick_tip[:] = [[1.5e-5, 2.0e-5], [-1.0e-5, 2.5e-5]]  # some tangential load
    before = physics.contact_wrench(s, trials.mu, SIMULATION)
    delta = 0.7e-3
    moved = s.copy()
    e_y = np.array([-np.sin(s.theta), np.cos(s.theta)])  # the peg's axis, along the faces
    moved.com += delta * e_y
    after = physics.contact_wrench(moved, trials.mu, SIMULATION)
    for key in ("force_peg", "force_tip", "normal", "point"):
        np.testing.assert_allclose(after[key], before[key], rtol=0, atol=1e-12)
    f = before["force_peg"]
    expected = -delta * (e_y[0] * f[1] - e_y[1] * f[0])
    np.testing.assert_allclose(after["torque_peg"] - before["torque_peg"], expected, atol=1e-12)
    assert stability.NEUTRAL_MODES == {"tactile_filtered": 2, "tactile_interpolated": 2, "model": 3}

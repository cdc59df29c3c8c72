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

"""The Sec. 5 sensitivity study: the headlines at a point, the SALib designs, the study's table."""

import math

import numpy as np
import pytest

from tactstiff import budget, params
from tactstiff import headlines as headline_terms
from tactstiff import sensitivity as sens
from tactstiff.params import HAND, SIMULATION
from tactstiff.simulation.scenario import make_trials, simulate, summarize
from tactstiff.studies.sensitivity import SensitivityStudy, sensitivity_study

SIM_TOL_DEG = 1e-9
"""The grasp headlines are the same deterministic, noise-free simulation run in another batch:
they agree to rounding."""


def _mu() -> float:
    return next(a for a in params.ASSUMED if (a.owner, a.name) == ("CONTACT", "friction")).nominal


def _damping_bound(b_theta: float, model: params.SimulationModel = SIMULATION) -> float:
    """The servo damping bound of scheme (c), ``2 (b_theta + c d^2 / 2) / T``, N m/rad."""
    d, period = model.handle_width, 1.0 / HAND.servo_rate
    return 2.0 * (b_theta + model.finger_damping * d**2 / 2.0) / period


@pytest.fixture(scope="module")
def nominal() -> dict[str, float]:
    return sens.headlines(sens.nominal_point())


def test_box_is_the_flagged_assumptions():
    keys = [sens.key(a) for a in sens.box()]
    assert len(keys) == 14
    assert "CONTACT.friction" in keys and "TACTILE_MODEL.noise_counts" in keys
    assert all(a.low <= a.nominal <= a.high for a in sens.box())


def test_nominal_headlines_match_a_direct_simulation(nominal):
    assert list(nominal) == list(sens.HEADLINES)
    mu, m = _mu(), SIMULATION
    # one trial per batch: independent of the headlines' three-trial batch
    direct = []
    for scheme, k, rate in (
        ("none", m.k_theta, 25.0),
        ("tactile_filtered", m.k_theta_tactile, 25.0),
        ("tactile_filtered", m.k_theta_tactile, 200.0),
    ):
        trials = make_trials(scheme, mu=mu, k_theta=k, tactile_rate=rate, noise=False, model=m)
        direct.append(summarize(simulate(trials, model=m), 0, m))
    assert nominal["prelift_tilt_deg"] == pytest.approx(direct[0].settled_tilt_deg, abs=SIM_TOL_DEG)
    assert nominal["persisting_error_deg"] == pytest.approx(
        direct[0].persistent_error_deg, abs=SIM_TOL_DEG
    )
    assert nominal["fig6_residual_deg"] == pytest.approx(
        direct[1].residual_error_deg, abs=SIM_TOL_DEG
    )
    # the insertion probabilities from the direct hold biases and the default touch error
    touch = budget.touch_tilt_error()
    for name, rate, s in (("p_insert_25", 25.0, direct[1]), ("p_insert_200", 200.0, direct[2])):
        p = budget.success_rate(
            mu,
            tactile=True,
            scan_rate=rate,
            trials=sens.INSERTION_TRIALS,
            seed=sens.INSERTION_SEED,
            touch=touch,
            hold_bias_deg=s.residual_error_deg,
            hold_jitter_deg=0.0,
        )
        # the biases agree to 1e-9 deg: the Monte Carlo counts agree up to a grasp or two
        assert nominal[name] == pytest.approx(float(p.probability), abs=2 / sens.INSERTION_TRIALS)
    # scheme (a) is the lowest ceiling, and 200 Hz raises it
    assert 0 < nominal["kmax_a_25"] < nominal["kmax_a_200"]


def test_model_ceiling_follows_the_servo_damping_bound(nominal):
    # 5 %: the bracket of max_stable_stiffness (its lower end is reported)
    assert _damping_bound(SIMULATION.b_theta) == pytest.approx(
        2 * (SIMULATION.b_theta + SIMULATION.finger_damping * 2e-4) * 500.0
    )
    assert nominal["kmax_c_25"] == pytest.approx(_damping_bound(SIMULATION.b_theta), rel=0.05)
    high = sens.headlines({"SIMULATION.b_theta": 0.0075})
    bound = _damping_bound(0.0075)
    if SIMULATION.finger_damping == 0.5:
        assert bound == pytest.approx(7.6)
    assert high["kmax_c_25"] == pytest.approx(bound, rel=0.05)
    assert high["kmax_c_25"] > nominal["kmax_c_25"]


def test_headlines_are_deterministic(nominal):
    again = sens.headlines(sens.nominal_point())
    assert list(again) == list(nominal)
    for name, value in nominal.items():
        assert (math.isnan(value) and math.isnan(again[name])) or again[name] == value, name


def test_headlines_refuse_points_outside_the_box():
    with pytest.raises(ValueError, match="outside the box"):
        sens.headlines({"SIMULATION.k_theta": 0.1})
    with pytest.raises(ValueError, match="finite"):
        sens.headlines({"SIMULATION.peg_mass": math.nan})


def _stand_in_kmax(model: params.SimulationModel) -> dict[str, float]:
    """The servo damping bound for every ``kmax`` headline: the designs' plumbing without the
    stability brackets' 0.7 s per point (the brackets are checked above)."""
    k = _damping_bound(model.b_theta, model)
    return {f"kmax_{s}_{r:g}": k for s in "abc" for r in sens.RATES_HZ}


@pytest.fixture
def fast(monkeypatch):
    monkeypatch.setattr(headline_terms, "_kmax_headlines", _stand_in_kmax)


PAIR = ["SIMULATION.b_theta", "SIMULATION.finger_damping"]


def test_tiny_morris_and_sobol_give_finite_indices(fast):
    screening = sens.morris(2, parameters=[*PAIR, "SIMULATION.grasp_force"], progress=False)
    assert screening.mu_star.shape == (len(sens.HEADLINES), 3)
    assert screening.x.shape == (2 * 4, 3) and screening.y.shape == (8, len(sens.HEADLINES))
    assert np.isfinite(screening.mu_star).all() and np.isfinite(screening.sigma).all()
    assert (screening.used_trajectories == 2).all()
    indices = sens.sobol(PAIR, n=4, progress=False)
    assert indices.st.shape == indices.s1.shape == (len(sens.HEADLINES), 2)
    assert indices.y.shape == (4 * 4, len(sens.HEADLINES))
    varying = [h for h, name in enumerate(indices.headlines) if name not in indices.constant]
    assert "kmax_c_25" in indices.headlines
    assert np.isfinite(indices.st[varying]).all() and np.isfinite(indices.s1_conf[varying]).all()
    # the bound is 2 (b + c d^2/2) / T: over the box b carries it
    c = indices.headlines.index("kmax_c_25")
    assert indices.st[c, 0] > 0.8 > indices.st[c, 1]


def test_study_table_summary_and_figure(fast):
    study = sensitivity_study(r=2, n=2, max_parameters=2, progress=False)
    assert isinstance(study, SensitivityStudy)
    cols = study.columns()
    rows = len(sens.HEADLINES) * 14
    assert {len(v) for v in cols.values()} == {rows}
    in_sobol = np.isin(cols["parameter"], study.result.sobol.parameters)
    assert np.isnan(cols["st"][~in_sobol]).all()
    # a headline's Morris indices are finite unless a failed point left it < 2 trajectories
    used = dict(zip(sens.HEADLINES, study.result.morris.used_trajectories, strict=True))
    analysed = np.array([used[h] >= 2 for h in cols["headline"]])
    assert np.isfinite(cols["mu_star"][analysed]).all()
    assert np.isnan(cols["mu_star"][~analysed]).all()
    lines = study.summary_lines()
    assert any(line.startswith("kmax_b_200: largest total index") for line in lines)
    assert any("S1 = " in line and "ST = " in line for line in lines)
    assert study.parameters["sobol"]["parameters"] == list(study.result.sobol.parameters)
    fig = study.plot()
    assert len(fig.axes) == 12
    assert fig.get_suptitle().startswith("Sec. 5 headlines: sensitivity")

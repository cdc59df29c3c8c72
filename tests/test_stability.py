"""Sec. 5.2 stability and precision: the linearised full loop, its brackets, their evidence in
noise-free runs, the noise-driven jitter over seeds, and the study and figure built on them.

The limits and the jitter are computed once (``paper_stiffness_limits``, ``paper_jitter``,
cached) and shared by the tests; the evidence tests run small batches of their own.
"""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from tactstiff.params import SIMULATION
from tactstiff.simulation import sensing, stability
from tactstiff.studies import stability as study

SCHEMES = stability.SCHEMES
A, B, C = range(3)


@pytest.fixture(scope="module")
def limits():
    return stability.paper_stiffness_limits()


@pytest.fixture(scope="module")
def jitter():
    return stability.paper_jitter()


def _j(lim, rate):
    return int(np.flatnonzero(lim.rates == rate)[0])


# --- the brackets ---------------------------------------------------------------------------


def test_every_limit_is_bracketed_to_5_percent_across_radius_one(limits):
    assert limits.schemes == SCHEMES
    np.testing.assert_array_equal(limits.rates, stability.RATES_HZ)
    assert (limits.k_unstable / limits.k_max <= stability.BRACKET_RATIO + 1e-12).all()
    assert (limits.radius_low < 1.0).all() and (limits.radius_high >= 1.0).all()
    # every grid gain below the bracket is stable: the first crossing, and nothing restabilises
    below = limits.grid[None, None, :] < limits.k_max[..., None]
    assert (limits.grid_radius[below] < 1.0).all()
    assert not limits.restabilises.any()


def test_paper_order_at_25_hz(limits):
    # "could be set higher than the previous filtered sensing method, but it did not approach
    # that of the pure model based scheme" (Sec. 5.2). (a) < (b), bracket above bracket, by
    # more than 10x. Departure: at 25 Hz (b) reaches (c): both sit at the 500 Hz servo
    # loop's limit (within one 5 % bracket step; the one-axis rigid model's 5.1 N m/rad), and
    # (b) falls below (c) only at the faster rates
    j = _j(limits, 25.0)
    assert limits.k_unstable[A, j] * 10 < limits.k_max[B, j]
    assert abs(np.log(limits.k_max[B, j] / limits.k_max[C, j])) <= np.log(1.05) + 1e-9
    servo = stability.sampled_data_limit("model", 25.0)
    for i in (B, C):
        assert limits.k_max[i, j] / 1.05 <= servo <= limits.k_unstable[i, j] * 1.05
    for rate in (100.0, 200.0):
        k = _j(limits, rate)
        assert limits.k_unstable[A, k] <= limits.k_max[B, k]
        assert limits.k_unstable[B, k] <= limits.k_max[C, k]


def test_model_scheme_is_the_same_at_every_rate(limits):
    # scheme (c) reads only its first frame: one limit, within its bracket, at every rate
    assert limits.k_max[C].max() <= limits.k_unstable[C].min()


def test_filtered_centroid_gains_with_the_rate(limits):
    assert (np.diff(limits.k_max[A]) > 0).all()
    assert limits.k_max[A, -1] > 3 * limits.k_unstable[A, 0]  # 200 Hz vs 25 Hz


def test_interpolated_falls_with_the_rate_and_the_stick_spring_is_why(limits):
    # departure from the paper's expectation that 200 Hz helps scheme (b): in this model it
    # does not, because each frame re-anchors the estimate to the peg's rotation on the
    # compliant stick springs, one frame late
    j25, j200 = _j(limits, 25.0), _j(limits, 200.0)
    assert limits.k_unstable[B, j200] < limits.k_max[B, j25]
    sens = stability.stick_spring_sensitivity()  # 1e4, 2e4 (the model), 4e4 N/m
    assert sens.values[1] == SIMULATION.tangential_stiffness
    b25, b200 = sens.k_max[:, 0, 0], sens.k_max[:, 0, 1]
    # a stiffer stick spring raises the 200 Hz limit and closes the gap to 25 Hz
    assert (np.diff(b200) > 0).all()
    assert (np.diff(b200 / b25) > 0).all()
    assert b200[-1] > 2 * b200[0]
    # the mode that goes unstable at 200 Hz stiffens with the spring
    assert (np.diff(sens.frequency_hz[:, 0, 1]) > 0).all()
    np.testing.assert_array_equal(sens.limits[1].k_max[0], limits.k_max[B, [j25, j200]])


def test_integration_step_is_converged():
    # the (b) and (c) limits sit at the 500 Hz servo's Nyquist mode: at half the study's step
    # no bracket moves by more than one 5 % step, and (c) stays near the one-axis servo limit
    from dataclasses import replace

    fine = replace(SIMULATION, dt=stability.STABILITY_DT / 2)
    lim = stability.max_stable_stiffness(SCHEMES[B:], (25.0,), model=fine)
    base = stability.max_stable_stiffness(SCHEMES[B:], (25.0,))
    steps = np.abs(np.log(lim.k_max / base.k_max)) / np.log(stability.BRACKET_RATIO)
    assert (steps <= 1.01).all()
    servo = stability.sampled_data_limit("model", 25.0)
    assert base.k_max[1, 0] <= servo * 1.05 and base.k_unstable[1, 0] >= servo / 1.05


def test_scan_timing_sensitivity():
    # the assumed row scan (ScanTiming.scan_fraction): rows read over the whole frame make the
    # filtered centroid fresher than the snapshot; the order and (b)'s fall with rate hold
    sens = stability.scan_sensitivity()
    a25 = sens.k_max[:, 0, 0]
    assert (np.diff(a25) > 0).all() and a25[-1] / a25[0] < 1.5
    b = sens.k_max[:, 1]
    assert (b[:, 1] < b[:, 0]).all()
    assert (sens.k_max[:, 0, :] < sens.k_max[:, 1, :]).all()


# --- the evidence: decay below, growth above, in noise-free runs ----------------------------


@pytest.mark.parametrize(
    ("scheme", "rate"), [(SCHEMES[A], 25.0), (SCHEMES[B], 200.0), (SCHEMES[C], 25.0)]
)
def test_runs_decay_below_and_grow_above_the_limit(limits, scheme, rate):
    i, j = SCHEMES.index(scheme), _j(limits, rate)
    gains = [limits.k_max[i, j], limits.k_unstable[i, j]]
    run = stability.hold_response(scheme, rate, gains, tilt_deg=1e-6, duration=3.0)
    # the change per servo tick: a step along the neutral directions (a constant) drops out
    change = np.diff(run.deviation_deg, axis=0)
    fitted = stability.envelope_growth_rate(run.time_s[1:], change, saturation=1e-4)
    assert fitted[0] < 0 < fitted[1]
    # the envelope of the simulated run grows at the rate the monodromy matrix predicts
    np.testing.assert_allclose(fitted, run.growth_rate, rtol=0.2, atol=0.1)


def test_envelope_growth_rate_of_a_known_signal():
    t = np.arange(0, 4, 0.002)
    x = np.exp(np.outer(t, [0.7, -1.3])) * np.cos(2 * np.pi * 21 * t)[:, None]
    np.testing.assert_allclose(stability.envelope_growth_rate(t, x), [0.7, -1.3], rtol=0.02)


def test_neutral_modes_are_neutral_and_the_equilibria_converge():
    for scheme in SCHEMES:
        g = stability.loop_growth(scheme, 25.0, [0.05, 0.2])
        assert (g.neutral_error < 1e-6).all(), scheme
        assert (g.residual < stability.EQUILIBRIUM_TOLERANCE).all(), scheme
        assert (g.radius < 1).all() and (g.growth_rate < 0).all()
        assert g.radius[0] == pytest.approx(np.exp(g.growth_rate[0] / 25.0), rel=1e-9)


def test_rate_must_repeat_within_the_warm_up():
    with pytest.raises(ValueError, match="33 Hz"):  # repeats every 500 servo ticks
        stability.loop_growth("model", 33.0, [0.1])
    with pytest.raises(ValueError, match="scheme"):
        stability.loop_growth("perfect", 25.0, [0.1])


# --- the same alone as in the batch ---------------------------------------------------------


def test_one_scheme_alone_equals_the_full_batch(limits, jitter):
    # every trial is independent of its batch; what differs is only the last bits of
    # numpy's vectorised transcendental functions at another position in the arrays (the
    # settled states agree to 1e-14), which the equilibrium's Newton tolerance lets reach the
    # radius at 1e-6: the brackets are the same
    alone = stability.max_stable_stiffness(("tactile_interpolated",))
    np.testing.assert_array_equal(alone.k_max[0], limits.k_max[B])
    np.testing.assert_array_equal(alone.k_unstable[0], limits.k_unstable[B])
    np.testing.assert_allclose(alone.radius_low[0], limits.radius_low[B], rtol=1e-5)
    j_alone = stability.jitter(("tactile_interpolated",))
    np.testing.assert_array_equal(j_alone.seeds[0], jitter.seeds[B])
    np.testing.assert_allclose(j_alone.rms_deg[0], jitter.rms_deg[B], rtol=1e-6)
    np.testing.assert_allclose(j_alone.offset_deg[0], jitter.offset_deg[B], rtol=0, atol=1e-9)


# --- noise-driven precision -----------------------------------------------------------------


def test_seeds_come_from_the_trial_identity(jitter):
    n = jitter.rms_deg.shape[-1]
    assert n >= 32
    for i, s in enumerate(jitter.schemes):
        for j, r in enumerate(jitter.rates):
            expected = [stability.noise_seed(s, r, q) for q in range(n)]
            np.testing.assert_array_equal(jitter.seeds[i, j, 0], expected)
    assert np.unique(jitter.seeds).size == jitter.seeds.size


def test_common_random_numbers_across_gains():
    # the same replicate draws the same noise at every gain: at one gain listed twice the
    # trials are identical, at two gains they share their seeds
    twice = stability.jitter(("tactile_filtered",), (25.0,), k_theta=(0.06, 0.06), replicates=3)
    np.testing.assert_allclose(twice.rms_deg[..., 0, :], twice.rms_deg[..., 1, :], rtol=1e-9)
    two = stability.jitter(("tactile_filtered",), (25.0,), k_theta=(0.06, 0.1), replicates=3)
    np.testing.assert_array_equal(two.seeds[..., 0, :], two.seeds[..., 1, :])
    np.testing.assert_allclose(two.rms_deg[..., 0, :], twice.rms_deg[..., 0, :], rtol=1e-9)
    assert not np.allclose(two.rms_deg[..., 1, :], two.rms_deg[..., 0, :], rtol=1e-3)


def test_jitter_statistics(jitter):
    mean, low, high = jitter.mean_interval()
    assert np.isfinite(mean).all() and (low < mean).all() and (mean < high).all()
    # Student t, 95 %, n - 1 degrees of freedom: the half-width is t s / sqrt(n)
    x = jitter.rms_deg[A, 0, 0]
    half = 2.0395 * x.std(ddof=1) / np.sqrt(x.size)  # t_{0.975, 31}
    assert high[A, 0, 0] - mean[A, 0, 0] == pytest.approx(half, rel=1e-3)
    # (a) and (b) jitter less at higher rates (more, smaller samples of the same noise)
    assert (np.diff(mean[A, :, 0]) < 0).all() and (np.diff(mean[B, :, 0]) < 0).all()
    assert high[A, -1, 0] < low[A, 0, 0]
    # (c) reads its first frame only: its noise becomes a static offset, not jitter
    assert (mean[C] < 0.1 * mean[A]).all()
    assert (jitter.offset_deg[C].std(axis=-1) > 10 * mean[C]).all()


# --- the one-axis comparison ----------------------------------------------------------------


def test_one_axis_model_with_the_row_scan(limits):
    for rate in (25.0, 100.0, 200.0):
        snap = stability.sampled_data_limit("tactile_filtered", rate)
        rows = stability.sampled_data_limit("tactile_filtered", rate, scan=sensing.SCAN)
        assert rows > snap  # rows read over the frame: the sample is younger
        assert stability.sampled_data_limit("model", rate) == stability.sampled_data_limit(
            "tactile_interpolated", rate
        )
    # the full model's (a) is above the one-axis model: the grasp adds stiffness of its own
    ka = [
        stability.sampled_data_limit("tactile_filtered", r, scan=sensing.SCAN) for r in limits.rates
    ]
    assert (limits.k_max[A] > np.array(ka)).all()
    assert limits.k_max[A, -1] == pytest.approx(ka[-1], rel=0.1)  # 200 Hz: within 10 %


# --- the study and its figure ---------------------------------------------------------------


@pytest.fixture(scope="module")
def result(limits, jitter):
    return study.stiffness_vs_rate()


def test_study_columns(result, limits, jitter):
    cols = result.columns()
    assert list(cols)[:8] == [
        "scheme",
        "rate_hz",
        "k_max_low",
        "k_max_high",
        "k_max_sampled_data",
        "jitter_rms_deg",
        "jitter_low_deg",
        "jitter_high_deg",
    ]
    n = len(SCHEMES) * len(stability.RATES_HZ)
    assert all(len(v) == n for v in cols.values())
    assert cols["scheme"][:4] == [SCHEMES[A]] * 4
    assert cols["k_max_low"] == limits.k_max.ravel().tolist()
    assert cols["k_max_high"] == limits.k_unstable.ravel().tolist()
    mean, low, _ = jitter.mean_interval()
    assert cols["jitter_rms_deg"] == mean[..., 0].ravel().tolist()
    assert cols["jitter_low_deg"] == low[..., 0].ravel().tolist()
    assert cols["k_max_sampled_data"][0] == stability.sampled_data_limit(
        "tactile_filtered", 25.0, scan=sensing.SCAN
    )
    _, damping = stability.axis_parameters()
    # (2 b / T) sin(pi / 6) = b * rate
    np.testing.assert_allclose(result.damper_bound, damping * result.curve_rates_hz, rtol=1e-12)
    assert result.seeds >= 32 and result.jitter_gain == stability.JITTER_GAINS[0]
    assert result.parameters["criterion"] == stability.STABILITY_CRITERION
    assert result.stem == "sec52_stiffness_vs_rate"


def test_plot(result):
    fig = result.plot()
    left, right = fig.axes
    for ax in (left, right):
        assert ax.get_title().startswith("Sec. 5.2")
        assert ax.get_xlabel() == "tactile update rate (Hz)" and ax.get_ylabel()
        assert ax.get_xscale() == "log"
    assert left.get_yscale() == "log"
    assert len(left.get_legend().get_texts()) == 8  # 3 ceilings, 2 usable, 3 one-axis models
    assert len(right.get_legend().get_texts()) == 3
    assert len(right.collections) == 3  # the 95 % bands
    plt.close(fig)
    fig, axes = plt.subplots(1, 2)
    assert study.StiffnessVsRate.plot(result, axes) is fig
    with pytest.raises(ValueError, match="2 axes"):
        result.plot([axes[0]])
    plt.close(fig)

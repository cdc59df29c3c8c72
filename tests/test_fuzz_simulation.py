"""Fuzz the Sec. 5 simulation package (see ``tests/fuzzing.py`` for the property).

One spec per public function of :mod:`tactstiff.simulation`. The functions that take a run,
trials or a state get one small valid object built here (a two-trial batch through a
shortened scenario, :data:`FAST`); the simulations themselves run fixed short durations, so
the ci profile of the module stays near a minute. Where a result documents NaN or infinity
(a diverged trial's traces, a contact that does not press, the weight beyond the friction),
the spec says so (``finite=False``) and its ``check`` asserts that the non-finite entries are
exactly the documented ones.
"""

from dataclasses import fields, replace

import numpy as np
import pytest
from fuzzing import Spec, fuzz_ids, reals
from hypothesis import strategies as st

from tactstiff import simulation
from tactstiff.params import SIMULATION, TACTILE_ARRAY, TACTILE_MODEL
from tactstiff.simulation import stability
from tactstiff.simulation.sensing import SCAN, SNAPSHOT

FAST = replace(
    SIMULATION,
    approach_speed=0.08,
    settle_time=0.1,
    lift_time=0.1,
    rotation_pause=0.05,
    rotation_time=0.2,
)
"""The Sec. 5.1 scenario shortened to 1.45 s (faster approach, short phases)."""

TRIALS = simulation.make_trials(["none", "tactile_filtered"], seed=[1, 2], model=FAST)
SMALL_SENSOR = simulation.ArraySensor(
    replace(TACTILE_ARRAY, rows=4, cols=4, pitch=4e-3),
    replace(TACTILE_MODEL, element_width=4e-3, full_scale_force=4.0, detection_force=0.16),
)
"""A coarse 4 x 4 / 4 mm array (elements filling the pitch, the paper's full-scale pressure)."""
SENSORS = st.sampled_from([simulation.PAPER_SENSOR, SMALL_SENSOR])
RUN = simulation.simulate(TRIALS, model=FAST)
STATE = simulation.grasped_state(TRIALS, 2.0, FAST)
N = TRIALS.n

SCHEME_NAMES = tuple(simulation.SENSING)
ONE_AXIS_RATES = (10.0, 12.5, 20.0, 25.0, 50.0, 62.5, 100.0, 125.0, 200.0, 250.0)


def per_trial(elements):
    """A scalar or one value per trial of :data:`TRIALS`."""
    return st.one_of(elements, st.lists(elements, min_size=N, max_size=N).map(np.array))


def vector(elements, size=3):
    """A scalar or a 1-d array of ``size`` values (so several of them broadcast)."""
    return st.one_of(elements, st.lists(elements, min_size=size, max_size=size).map(np.array))


def optional(strategy):
    return st.one_of(st.none(), strategy)


def tips(low, high):
    """A (finger, xy, N) array."""
    return st.lists(reals(low, high), min_size=4 * N, max_size=4 * N).map(
        lambda x: np.array(x).reshape(2, 2, N)
    )


# --- checks of the documented results ----------------------------------------------------


def shape_of(*arrays):
    return np.broadcast_shapes(*(np.shape(a) for a in arrays if a is not None))


def check_broadcast(*names):
    def check(r, kw):
        assert np.shape(r) == shape_of(*(kw.get(n) for n in names))

    return check


def check_state(s, n=N):
    assert isinstance(s, simulation.State)
    assert s.theta.shape == (n,) and s.tip.shape == (2, 2, n) and s.com.shape == (2, n)


def check_run_traces(run, n):
    """A Run whose traces are finite, except NaN from each diverged trial's divergence on."""
    assert isinstance(run, simulation.Run)
    t = run.time_s
    assert t.ndim == 1 and t.size >= 1 and np.isfinite(t).all()
    assert run.trials.n == n and run.diverged_s.shape == (n,) and run.t_grasp_s.shape == (n,)
    dead = t[:, None] >= run.diverged_s[None, :]
    for name in ("actual_deg", "grasp_force_n", "lift_m", "peg_height_m"):
        x = getattr(run, name)
        assert x.shape == (t.size, n)
        assert np.array_equal(np.isnan(x), dead), name
        assert np.isfinite(x[~dead]).all(), name
    for name in ("contact_normal_n", "contact_tangential_n"):
        x = getattr(run, name)
        assert x.shape == (t.size, 2, n) and np.isfinite(x[~np.isnan(x)]).all()


def check_simulate(run, kw):
    check_run_traces(run, kw["trials"].n)
    assert run.time_s.size == -(-10 // kw.get("record_every", 1))  # fixed 10 ticks
    calc = run.calculated_deg[np.isfinite(run.actual_deg)]
    assert np.isfinite(calc).all()


def check_squeeze(run, kw):
    check_run_traces(run, kw["trials"].n)
    # no controller: desired and calculated are NaN (documented)
    assert np.isnan(run.desired_deg).all() and np.isnan(run.calculated_deg).all()


def check_friction_margin(r, kw):
    t = RUN.time_s.size
    assert r.utilisation.shape == (t, 2, N) and r.margin.shape == (t, N)
    # NaN utilisation exactly where a tip does not press (documented)
    pressing = RUN.contact_normal_n > FAST.contact_threshold
    assert np.array_equal(np.isnan(r.utilisation), ~pressing)
    assert np.isfinite(r.margin[r.window]).all()
    assert r.min_margin.shape == r.t_min_s.shape == (N,)


def check_usable(r, kw):
    force = FAST.grasp_force if kw.get("grasp_force") is None else kw["grasp_force"]
    mu = simulation.default_mu() if kw.get("mu") is None else kw["mu"]
    left = np.asarray(mu) - SIMULATION.peg_mass * SIMULATION.gravity / (2 * np.asarray(force))
    r = np.asarray(r)
    # NaN exactly where the weight alone exceeds the friction (documented)
    assert np.array_equal(np.isnan(r), np.broadcast_to(left <= 0, r.shape))
    assert np.isfinite(r[~np.isnan(r)]).all()


def check_amplitude(r, kw):
    check_usable(r, kw)
    assert np.shape(r) == shape_of(kw["relative_tilt_deg"], kw.get("grasp_force"), kw.get("mu"))


def check_mean_ci(r, kw):
    mean, (lo, hi) = r
    x = np.asarray(kw["values"], dtype=float).ravel()
    x = x[np.isfinite(x)]
    # NaN for fewer than two finite values (documented), finite otherwise
    if x.size >= 2:
        assert np.isfinite([mean, lo, hi]).all() and lo <= mean <= hi
    else:
        assert np.isnan(lo) and np.isnan(hi) and np.isnan(mean) == (x.size == 0)


def check_limits(r, kw):
    assert isinstance(r, stability.StiffnessLimits)
    assert r.k_max.shape == r.k_unstable.shape == (len(r.schemes), r.rates.size)
    assert np.isfinite(r.k_max).all() and (r.k_max > 0).all()
    assert (r.k_unstable > r.k_max).all()  # inf where every gain was stable (documented)
    assert np.isfinite(r.radius_low).all() and (r.radius_low < 1).all()
    finite_hi = np.isfinite(r.k_unstable)
    assert ~(r.radius_high[finite_hi] < 1).any()  # >= 1, or NaN: no equilibrium (unstable)


def check_trials(r, kw):
    assert isinstance(r, simulation.Trials) and r.n >= 1
    assert r.sensing.dtype == np.int64 and r.seed.dtype == np.int64 and r.noise.dtype == bool
    for f in fields(r):
        assert getattr(r, f.name).shape == (r.n,)


def check_phases(r, kw):
    assert isinstance(r, simulation.Phases)
    shape = np.shape(kw.get("t_grasp", 0.0))
    assert all(np.shape(getattr(r, f.name)) == shape for f in fields(r))


def check_summary(r, kw):
    assert isinstance(r, simulation.scenario.GraspSummary)
    assert all(isinstance(getattr(r, f.name), float) for f in fields(r))


def check_hold(r, kw):
    assert isinstance(r, simulation.HoldError)
    assert r.per_trial_bias_deg.shape == (kw.get("replicates", 32),)
    assert r.jitter_deg >= 0 and r.bias_ci_deg[0] <= r.bias_deg <= r.bias_ci_deg[1]


def is_float(low=-np.inf, high=np.inf):
    return lambda r, kw: isinstance(r, float) and low <= r <= high


def check_that(predicate):
    def check(r, kw):
        assert predicate(r, kw)

    return check


MODEL = {"model": st.just(SIMULATION)}
FAST_MODEL = {"model": st.just(FAST)}
GRASP_FORCE = optional(vector(reals(0.25, 100.0)))
CONE_MU = optional(vector(reals(1e-3, 1e3)))
CONE = {
    "relative_tilt_deg": vector(reals(-89.0, 89.0)),
    "grasp_force": GRASP_FORCE,
    "mu": CONE_MU,
    **MODEL,
}
"""The friction-cone functions' arguments (tilt, grasp force, friction, model)."""

SPECS = [
    # --- controller: phases and the desired trajectory -----------------------------------
    Spec(
        simulation.phase_times,
        {"t_grasp": vector(reals(0.0, 100.0)), "m": st.just(SIMULATION)},
        check=check_phases,
    ),
    Spec(
        simulation.desired_trajectory,
        {
            "t_since_grasp": vector(reals(-10.0, 10.0)),
            "theta_at_grasp": vector(reals(-0.78, 0.78)),
            "m": st.sampled_from([SIMULATION, FAST]),
        },
        check=check_that(
            lambda r, kw: (
                len(r) == 2
                and np.shape(r[0]) == np.shape(kw["t_since_grasp"])
                and np.shape(r[1]) == shape_of(kw["t_since_grasp"], kw["theta_at_grasp"])
            )
        ),
    ),
    Spec(
        simulation.rolling_rate,
        {
            "tip": tips(-0.05, 0.05),
            "tip_vel": tips(-1.0, 1.0),
            "theta": per_trial(reals(-0.7, 0.7)),
            "width": reals(0.005, 0.05),
        },
        check=check_that(lambda r, kw: r.shape == (N,)),
    ),
    # --- sensing and physics ---------------------------------------------------------------
    Spec(
        simulation.is_tactile,
        {"sensing": vector(st.integers(0, 4))},
        check=check_that(lambda r, kw: r.dtype == bool and r.shape == np.shape(kw["sensing"])),
    ),
    Spec(
        simulation.contact_wrench,
        {"s": st.just(STATE), "mu": per_trial(reals(0.0, 3.0)), "m": st.just(FAST)},
        check=check_that(
            lambda r, kw: r["normal"].shape == (2, N) and r["force_tip"].shape == (2, 2, N)
        ),
    ),
    Spec(
        simulation.contact_points,
        {"s": st.just(STATE), "m": st.sampled_from([SIMULATION, FAST])},
        check=check_that(lambda r, kw: r.shape == (2, 2, N)),
    ),
    # --- scenario: trials, states, seeds ---------------------------------------------------
    Spec(
        simulation.make_trials,
        {
            "sensing": st.one_of(
                st.sampled_from(SCHEME_NAMES),
                st.integers(0, 4),
                st.lists(st.sampled_from(SCHEME_NAMES), min_size=N, max_size=N),
            ),
            "mu": optional(per_trial(reals(0.0, 3.0))),
            "offset": optional(per_trial(reals(-0.019, 0.019))),
            "k_theta": optional(per_trial(reals(0.01, 10.0))),
            "tactile_rate": optional(per_trial(reals(1.0, 500.0))),
            "noise": st.booleans(),
            "seed": st.integers(0, 2**63 - 1),
            **MODEL,
        },
        check=check_trials,
    ),
    Spec(simulation.default_mu, MODEL, check=check_that(is_float(0.0, 3.0))),
    Spec(
        simulation.paper_rates_hz,
        {},
        check=check_that(lambda r, kw: r == (25.0, 200.0)),
    ),
    Spec(
        simulation.offset_for_initial_tilt,
        {"tilt_deg": vector(reals(-44.0, 44.0)), **MODEL},
        check=check_broadcast("tilt_deg"),
    ),
    Spec(
        simulation.scenario_duration,
        {"m": st.sampled_from([SIMULATION, FAST])},
        check=check_that(is_float(0.0)),
    ),
    Spec(
        simulation.standing_state,
        {"trials": st.just(TRIALS), "m": st.just(FAST)},
        check=lambda r, kw: check_state(r),
    ),
    Spec(
        simulation.grasped_state,
        {
            "trials": st.just(TRIALS),
            "tilt_deg": per_trial(reals(-44.0, 44.0)),
            "m": st.just(FAST),
            "squeeze": optional(reals(0.0, 100.0)),
        },
        check=lambda r, kw: check_state(r),
    ),
    Spec(
        simulation.trial_seed,
        {
            "scheme": st.one_of(st.sampled_from(SCHEME_NAMES), st.integers(0, 4)),
            "rate_hz": reals(1e-3, 500.0),
            "gain_index": st.integers(0, 100),
            "replicate": st.integers(0, 10**6),
        },
        check=check_that(lambda r, kw: type(r) is int and 0 <= r < 2**63),
    ),
    Spec(
        simulation.mean_ci,
        {
            "values": st.lists(
                st.one_of(reals(-100.0, 100.0), st.just(np.nan)), min_size=0, max_size=6
            ).map(np.array),
            "level": reals(0.5, 0.999),
        },
        finite=False,  # NaN for fewer than two finite values (documented); see check
        check=check_mean_ci,
    ),
    Spec(
        simulation.paper_replicates,
        {"rate_hz": st.sampled_from(simulation.PAPER_RATES_HZ)},
        check=check_that(lambda r, kw: r.shape == (simulation.PAPER_REPLICATES,)),
    ),
    # --- scenario: the simulations (fixed short durations) ----------------------------------
    Spec(
        simulation.simulate,
        {
            "trials": st.just(TRIALS),
            "state": optional(st.just(STATE)),
            "record_every": st.integers(1, 4),
            "engine": st.sampled_from(["compiled", "numpy"]),
            "sensor": SENSORS,
            **FAST_MODEL,
        },
        fixed={"duration": 0.02},
        finite=False,  # a diverged trial's traces are NaN from then on (documented); see check
        check=check_simulate,
    ),
    Spec(
        simulation.squeeze,
        {
            "trials": st.just(TRIALS),
            "tilt_deg": per_trial(reals(-20.0, 20.0)),
            "rise_time": reals(1e-3, 0.05),
            "force": optional(reals(0.0, 100.0)),
            "hold_stiffness": reals(1e3, 1e5),
            "hold_damping": reals(0.0, 100.0),
            **FAST_MODEL,
        },
        fixed={"duration": 0.02},
        # desired and calculated are NaN (no controller), and a trial that squirted out is NaN
        # from then on (both documented); see check
        finite=False,
        check=check_squeeze,
    ),
    Spec(
        simulation.squeeze_sensitivity,
        {
            "rise_times_s": st.sampled_from([(0.004,), (0.01, 0.03)]),
            "k_xy": st.sampled_from([(300.0,), (100.0,)]),
            **FAST_MODEL,
        },
        weight=0.5,
        check=check_that(
            lambda r, kw: (
                r.tilt_vs_rise_deg.shape == r.rise_time_s.shape
                and r.tilt_vs_k_xy_deg.shape == r.k_xy.shape
            )
        ),
    ),
    Spec(
        simulation.paper_runs,
        FAST_MODEL,
        weight=0.5,
        finite=False,  # a diverged trial's traces are NaN (documented); see check
        check=lambda r, kw: check_run_traces(r, 2 + 2 * simulation.PAPER_REPLICATES),
    ),
    # --- scenario: what a run gives ----------------------------------------------------------
    Spec(
        simulation.final_hold,
        {"run": st.just(RUN), "trial": optional(st.integers(0, N - 1)), **FAST_MODEL},
        check=check_that(
            lambda r, kw: (
                r.dtype == bool
                and r.shape
                == ((RUN.time_s.size,) if kw["trial"] is not None else (RUN.time_s.size, N))
                and r.any(axis=0).all()
            )
        ),
    ),
    Spec(
        simulation.summarize,
        {"run": st.just(RUN), "trial": st.integers(0, N - 1), **FAST_MODEL},
        check=check_summary,
    ),
    Spec(
        simulation.hold_error,
        {
            "scan_rate": st.sampled_from(simulation.PAPER_RATES_HZ),
            "replicates": st.integers(2, simulation.PAPER_REPLICATES),
            "sensor": SENSORS,
            **FAST_MODEL,
        },
        weight=0.5,
        check=check_hold,
    ),
    Spec(
        simulation.tracking_error_deg,
        {"scan_rate": st.sampled_from(simulation.PAPER_RATES_HZ), **FAST_MODEL},
        weight=0.5,
        check=check_that(is_float(0.0)),
    ),
    # --- margins -------------------------------------------------------------------------------
    Spec(
        simulation.relative_tilt_deg,
        {"run": st.just(RUN)},
        check=check_that(lambda r, kw: r.shape == (RUN.time_s.size, N)),
    ),
    Spec(
        simulation.friction_margin,
        {
            "run": st.just(RUN),
            "start": st.sampled_from(["lift_end", "lift_start", "grasp"]),
            **FAST_MODEL,
        },
        finite=False,  # NaN utilisation where a tip does not press (documented); see check
        check=check_friction_margin,
    ),
    Spec(
        simulation.cone_utilisation,
        CONE,
        check=check_broadcast("relative_tilt_deg", "grasp_force", "mu"),
    ),
    Spec(
        simulation.usable_relative_tilt_deg,
        {k: x for k, x in CONE.items() if k != "relative_tilt_deg"},
        finite=False,  # NaN where the weight alone exceeds the friction (documented)
        check=check_usable,
    ),
    Spec(
        simulation.max_rotation_amplitude_deg,
        CONE,
        finite=False,  # NaN where the weight alone exceeds the friction (documented)
        check=check_amplitude,
    ),
    Spec(simulation.relative_tilt_rate, MODEL, check=check_that(is_float(0.0, 1.0))),
    Spec(
        simulation.calculated_offset_deg,
        {
            "actual_deg": vector(reals(-40.0, 40.0)),
            "calculated_deg": vector(reals(-40.0, 40.0)),
            "k_theta": vector(reals(1e-3, 100.0)),
            "grasp_force": optional(vector(reals(0.1, 100.0))),
            "tip_line_deg": vector(reals(-40.0, 40.0)),
            "corrections": st.booleans(),
            **MODEL,
        },
        check=lambda r, kw: check_broadcast(
            "actual_deg",
            "calculated_deg",
            "k_theta",
            "grasp_force",
            *(("tip_line_deg",) if kw["corrections"] else ()),
        )(r, kw),
    ),
    # --- stability ---------------------------------------------------------------------------
    Spec(
        simulation.spectral_radius,
        {
            "k_theta": reals(1e-3, 100.0),
            "scheme": st.sampled_from(SCHEME_NAMES),
            "rate": st.sampled_from(ONE_AXIS_RATES),
            "latency_frames": optional(st.integers(1, 3)),
            "scan": st.sampled_from([SCAN, SNAPSHOT]),
            **MODEL,
        },
        check=check_that(is_float(0.0)),
    ),
    Spec(
        simulation.sampled_data_limit,
        {
            "scheme": st.sampled_from(SCHEME_NAMES),
            "rate": st.sampled_from(ONE_AXIS_RATES),
            "k_range": st.tuples(reals(1e-4, 1e-2), reals(1.0, 1e3)),
            "scan": st.sampled_from([SCAN, SNAPSHOT]),
            **MODEL,
        },
        weight=0.5,
        check=check_that(
            lambda r, kw: isinstance(r, float) and kw["k_range"][0] <= r <= kw["k_range"][1]
        ),
    ),
    Spec(
        simulation.damper_dominated_bound,
        {
            "damping": vector(reals(1e-4, 10.0)),
            "frame_period": vector(reals(0.002, 1.0)),
            "delay_frames": vector(st.integers(0, 5)),
        },
        check=check_broadcast("damping", "frame_period", "delay_frames"),
    ),
    Spec(
        simulation.max_stable_stiffness,
        {
            "schemes": st.sampled_from([("tactile_filtered",), ("model",)]),
            "rates": st.sampled_from([(100.0,), (200.0,)]),
            "k_range": st.just((0.03, 30.0)),
            "grid": st.integers(2, 3),
            "ratio": reals(1.5, 3.0),
            "scan": st.just(SCAN),
            **MODEL,
        },
        weight=0.3,
        finite=False,  # inf k_unstable / NaN radius beyond the limit (documented); see check
        check=check_limits,
    ),
    Spec(
        simulation.paper_stiffness_limits,
        MODEL,
        weight=0.2,
        finite=False,  # NaN grid radius far beyond the limits (documented); see check
        check=check_limits,
    ),
]


def test_every_public_function_has_a_spec():
    import inspect

    public = {n for n in simulation.__all__ if inspect.isfunction(getattr(simulation, n))}
    assert public == {s.id for s in SPECS}


@pytest.mark.parametrize("spec", SPECS, ids=fuzz_ids(SPECS))
def test_fuzz(spec):
    spec.run()

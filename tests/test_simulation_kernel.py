"""The compiled servo loop against the numpy reference controller; its generated closed forms."""

import numpy as np
import pytest

from tactstiff import grasp, simulation
from tactstiff.simulation import _closed_forms, generate
from tactstiff.tactile import forward

SCHEMES = ["none", "tactile_filtered", "tactile_interpolated", "model", "perfect"]


def test_generated_closed_forms_are_those_of_the_derivations():
    assert generate.TARGET.read_text() == generate.source()


def test_generated_tip_forces_equal_eq4():
    rng = np.random.default_rng(4)
    for _ in range(20):
        f_obj = rng.normal(size=4) * [1, 1, 0.05, 2]
        p1, p2, cc = rng.normal(size=(3, 2)) * 0.02
        want = grasp.tip_forces(f_obj, p1, p2, cc)
        got = _closed_forms.tip_forces(*f_obj, *p1, *p2, *cc)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_generated_flamant_cdf_equals_the_fast_form():
    for x in np.linspace(-20, 20, 41):
        assert _closed_forms.kernel_cdf(x, 2.4)[0] == pytest.approx(
            forward.kernel_cdf(x, 2.4), abs=1e-14
        )
        assert _closed_forms.kernel(x, 2.4)[0] == pytest.approx(
            forward.kernel_numeric().kernel(x, 2.4), rel=1e-12
        )


@pytest.fixture(scope="module")
def every_scheme():
    """Every scheme with read-out noise, at 25 Hz and (scheme (a)) at 200 Hz, through the
    whole Sec. 5.1 scenario, by both loops."""
    trials = simulation.make_trials(
        [*SCHEMES, "tactile_filtered"],
        tactile_rate=[25.0] * 5 + [200.0],
        seed=[11, 12, 13, 14, 15, 16],
    )
    compiled = simulation.simulate(trials)
    reference = simulation.simulate(trials, engine="numpy")
    return trials, compiled, reference


def test_compiled_loop_agrees_with_the_numpy_reference(every_scheme):
    _, compiled, reference = every_scheme
    assert np.isfinite(compiled.t_grasp_s).all()
    np.testing.assert_array_equal(compiled.t_grasp_s, reference.t_grasp_s)
    for field, tol in [
        ("actual_deg", 1e-9),
        ("calculated_deg", 1e-9),
        ("desired_deg", 1e-9),
        ("grasp_force_n", 1e-9),
        ("contact_normal_n", 1e-9),
        ("contact_tangential_n", 1e-8),
        ("tip_m", 1e-12),
        ("contact_point_m", 1e-12),
        ("peg_height_m", 1e-12),
        ("lift_m", 1e-12),
    ]:
        np.testing.assert_allclose(
            getattr(compiled, field), getattr(reference, field), rtol=0, atol=tol, err_msg=field
        )


def test_the_schemes_differ_so_the_agreement_is_not_trivial(every_scheme):
    _, compiled, _ = every_scheme
    final = compiled.calculated_deg[-1]
    assert np.ptp(final) > 1e-3  # estimates of different schemes part by more than the tolerance


def test_chunking_and_batch_do_not_change_a_trial(every_scheme):
    trials, compiled, _ = every_scheme
    chunked = simulation.simulate(trials, progress=True)  # twenty chunks of ticks
    np.testing.assert_array_equal(chunked.actual_deg, compiled.actual_deg)
    np.testing.assert_array_equal(chunked.calculated_deg, compiled.calculated_deg)
    alone = simulation.simulate(trials.take([3]))
    np.testing.assert_array_equal(alone.calculated_deg[:, 0], compiled.calculated_deg[:, 3])


def test_a_diverging_trial_is_stopped_at_the_same_time_by_both_loops():
    trials = simulation.make_trials(["tactile_filtered", "none"], k_theta=[900.0, 0.06], seed=3)
    compiled = simulation.simulate(trials, duration=3.0)
    reference = simulation.simulate(trials, duration=3.0, engine="numpy")
    assert np.isfinite(compiled.diverged_s[0]) and not np.isfinite(compiled.diverged_s[1])
    np.testing.assert_array_equal(compiled.diverged_s, reference.diverged_s)
    np.testing.assert_allclose(compiled.actual_deg, reference.actual_deg, atol=1e-9)


def test_engine_is_checked():
    trials = simulation.make_trials("none")
    with pytest.raises(ValueError, match="engine"):
        simulation.simulate(trials, duration=0.01, engine="fortran")


def test_held_grasp_loop_agrees_with_the_numpy_reference():
    """The period-map analysis's loop (physics first, then the controller), noisy, every
    tactile scheme: the compiled loop and the numpy controller give the same trace."""
    from tactstiff.simulation import hold, sensing

    m = hold.hold_model()
    with hold.session():
        runs = []
        for engine in ("compiled", "numpy"):
            trials = simulation.make_trials(
                ["tactile_filtered", "tactile_interpolated", "model"],
                k_theta=0.06,
                tactile_rate=[25.0, 25.0, 200.0],
                seed=[1, 2, 3],
                model=m,
            )
            s, c = hold._start(trials, m, sensing.SCAN)
            gens = [np.random.default_rng(k) for k in (1, 2, 3)]
            trace = np.empty((400, 3))
            failed = hold.run_ticks(s, c, trials, m, 0, 400, gens=gens, trace=trace, engine=engine)
            runs.append((trace, failed, s.theta.copy(), c.theta_est.copy(), c.command.copy()))
    (t1, f1, th1, e1, c1), (t2, f2, th2, e2, c2) = runs
    np.testing.assert_allclose(th1, th2, rtol=0, atol=1e-11)
    assert (f1 == 401).all() and (f2 == 401).all()
    assert np.ptp(t1[-1]) > 0  # the schemes' traces differ
    np.testing.assert_allclose(t1, t2, rtol=0, atol=1e-11)
    np.testing.assert_allclose(e1, e2, rtol=0, atol=1e-11)
    np.testing.assert_allclose(c1, c2, rtol=0, atol=1e-9)


def test_another_array_is_read_row_by_row_with_its_own_sensor():
    from dataclasses import replace

    from tactstiff import design
    from tactstiff.params import TACTILE_ARRAY

    fine = simulation.ArraySensor(
        replace(TACTILE_ARRAY, rows=16, cols=16, pitch=1e-3), design.sensor_model(16, 16)
    )
    trials = simulation.make_trials("tactile_filtered", k_theta=0.06, seed=5)  # a held grasp
    paper = simulation.simulate(trials)
    own = simulation.simulate(trials, sensor=fine)
    assert np.isfinite(own.calculated_deg).all()
    # each estimate tracks its own peg over the final hold, and the two sensors differ
    for run in (paper, own):
        hold = simulation.final_hold(run, None)[:, 0]
        error = run.calculated_deg[hold, 0] - run.actual_deg[hold, 0]
        assert np.abs(error).max() < 0.3
    assert np.abs(own.calculated_deg - paper.calculated_deg).max() > 1e-3
    paper = simulation.simulate(trials, duration=3.0)
    default = simulation.simulate(trials, duration=3.0, sensor=simulation.PAPER_SENSOR)
    np.testing.assert_array_equal(default.calculated_deg, paper.calculated_deg)
    with pytest.raises(ValueError, match="compiled"):
        simulation.simulate(trials, duration=0.1, sensor=fine, engine="numpy")
    with pytest.raises(TypeError, match="ArraySensor"):
        simulation.simulate(trials, duration=0.1, sensor="8x8")

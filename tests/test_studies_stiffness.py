"""Sec. 3.2 studies: E entries, K_act coupling, serial finger, against the package directly."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from tactstiff import stiffness
from tactstiff.params import FINGER_LINKAGE, STIFFNESS_EXAMPLE
from tactstiff.studies import stiffness as study
from tactstiff.studies.base import Result

EX = STIFFNESS_EXAMPLE


@pytest.fixture(scope="module")
def entries():
    return study.stiffness_error_entries()


@pytest.fixture(scope="module")
def coupling():
    return study.stiffness_coupling()


@pytest.fixture(scope="module")
def serial():
    return study.serial_finger_coupling()


# --- entries of E ---------------------------------------------------------------------------


def test_entries_columns_equal_stiffness_error(entries):
    assert isinstance(entries, Result) and entries.stem == "sec3_stiffness_error_entries"
    cols = entries.columns()
    assert list(cols)[:2] == ["tilt_deg", "convention"] and len(cols) == 2 + 16
    tilt, conv = np.asarray(cols["tilt_deg"]), np.asarray(cols["convention"])
    assert tilt.size == 2 * 201 and tilt.max() == 20.0
    for c in stiffness.CONVENTIONS:
        rows = conv == c
        E = stiffness.stiffness_error(tilt[rows], EX.tip_radius, EX.width, convention=c)
        for i in range(4):
            for j in range(4):
                np.testing.assert_allclose(
                    np.asarray(cols[f"E{i}{j}_SI"])[rows], E[:, i, j], rtol=1e-12, atol=1e-15
                )


def test_entries_printed_matrix_and_parameters(entries):
    k = np.flatnonzero(entries.tilt_deg == EX.tilt_deg)
    assert k.size == 1  # the printed tilt lies on the grid
    E_cm = stiffness.in_length_unit(entries.E_paper[k[0]], 0.01)
    np.testing.assert_allclose(E_cm, entries.printed_E, atol=5e-4)
    assert entries.parameters == {
        "tip_radius_m": EX.tip_radius,
        "width_m": EX.width,
        "equation": "eq 11",
        "finger": "parallel",
        "units": "SI (m, 1/m)",
    }


# --- coupling -------------------------------------------------------------------------------


def test_coupling_terms_equal_E_minus_identity_times_stiffness(coupling):
    kt, kr = coupling.translational_stiffness, coupling.rotational_stiffness
    assert coupling.torque_per_x.shape == (len(study.COUPLING_RATIOS), 2, 161)
    for a, ratio in enumerate(coupling.ratios):
        for b, conv in enumerate(coupling.conventions):
            E = stiffness.stiffness_error(
                coupling.tilt_deg, coupling.width / ratio, coupling.width, convention=conv
            )
            D = E - np.eye(4)
            per_mm, per_deg = kt * 1e-3, kr * np.pi / 180  # N/mm, N m/deg
            expected = {
                "torque_per_x": D[:, 2, 0] * per_mm * 1e3,  # N mm per mm
                "grasp_force_per_y": D[:, 3, 1] * per_mm * 1e3,  # mN per mm
                "torque_error_per_theta": D[:, 2, 2] * per_deg * 1e3,  # N mm per deg
                "grasp_force_per_theta": D[:, 3, 2] * per_deg * 1e3,  # mN per deg
            }
            for name, ref in expected.items():
                np.testing.assert_allclose(
                    getattr(coupling, name)[a, b],
                    ref,
                    rtol=1e-12,
                    atol=1e-15,
                    err_msg=f"{name} {ratio} {conv}",
                )


def test_coupling_rigid_parallel_has_no_translational_torque(coupling):
    b = coupling.conventions.index("rigid")
    np.testing.assert_allclose(coupling.torque_per_x[:, b], 0.0, atol=1e-12)
    assert np.abs(coupling.torque_per_x[:, coupling.conventions.index("paper")]).max() > 1.0


def test_coupling_columns_layout(coupling):
    cols = coupling.columns()
    n = len(coupling.ratios) * 2 * 161
    assert list(cols) == [
        "d_over_rf",
        "convention",
        "tilt_deg",
        "dtau_dx_Nmm_per_mm",
        "dfz_dy_mN_per_mm",
        "dtau_err_dtheta_Nmm_per_deg",
        "dfz_dtheta_mN_per_deg",
    ]
    assert all(len(c) == n for c in cols.values())
    ratio, conv = np.asarray(cols["d_over_rf"]), np.asarray(cols["convention"])
    rows = (ratio == 2.0) & (conv == "paper")
    a, b = coupling.ratios.index(2.0), coupling.conventions.index("paper")
    np.testing.assert_array_equal(np.asarray(cols["tilt_deg"])[rows], coupling.tilt_deg)
    np.testing.assert_array_equal(
        np.asarray(cols["dfz_dtheta_mN_per_deg"])[rows], coupling.grasp_force_per_theta[a, b]
    )
    assert coupling.parameters["ratios"] == list(study.COUPLING_RATIOS)
    assert coupling.parameters["k_t_N_per_m"] == 1000.0


# --- serial finger --------------------------------------------------------------------------


def test_serial_columns_equal_stiffness_error(serial):
    cols = serial.columns()
    t = np.asarray(cols["tilt_deg"])
    E = stiffness.stiffness_error(t, EX.tip_radius, EX.width, finger="serial")
    Ep = stiffness.stiffness_error(t, EX.tip_radius, EX.width, finger="parallel")
    for i in range(2):
        for j in range(4):
            np.testing.assert_allclose(
                cols[f"serial_E{i}{j}_minus_I"], E[:, i, j] - (i == j), rtol=1e-9, atol=1e-15
            )
            np.testing.assert_array_equal(cols[f"parallel_E{i}{j}_minus_I"], Ep[:, i, j] - (i == j))
    np.testing.assert_array_equal(cols["parallel_E10_minus_I"], 0.0)
    # the paper's remark: rotating tips couple the translational forces
    assert np.abs(serial.serial_deviation[1:, :2]).max() > 0.01
    assert serial.linkage == FINGER_LINKAGE
    assert serial.parameters["linkage"]["proximal_length"] == FINGER_LINKAGE.proximal_length


# --- plots ----------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["entries", "coupling", "serial"])
def test_plot_returns_figure_with_section_title_and_labels(name, request):
    result = request.getfixturevalue(name)
    fig = result.plot()
    try:
        assert isinstance(fig, Figure)
        assert "Sec. 3.2" in fig.get_suptitle()
        assert all(ax.get_ylabel() for ax in fig.axes)
        bottom = [ax for ax in fig.axes if ax.get_subplotspec().is_last_row()]
        assert bottom and all("deg" in ax.get_xlabel() for ax in bottom)
    finally:
        plt.close(fig)


@pytest.mark.parametrize(
    ("name", "shape"), [("entries", (1, 3)), ("coupling", (2, 2)), ("serial", (1, 2))]
)
def test_plot_draws_into_given_axes(name, shape, request):
    result = request.getfixturevalue(name)
    fig, axes = plt.subplots(*shape)
    try:
        assert result.plot(axes) is fig
        assert all(ax.get_lines() for ax in fig.axes)
        with pytest.raises(ValueError, match="Axes"):
            result.plot(axes.ravel()[:1])
    finally:
        plt.close(fig)

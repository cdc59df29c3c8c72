"""Planar rigid-body contact mechanics of the peg, the two fingertips and the table.

The inner loop runs ``sub`` integration steps per servo tick for every trial; it is compiled
with numba (``cache=True``: compiled once per machine, then loaded from ``__pycache__``),
because the per-step arithmetic on a few scalars per trial is exactly what vectorised numpy
does badly (one temporary array per operation). Trials are independent, so the loop over them
runs on all cores (``prange``) and a trial's result does not depend on the batch around it or
on the thread that ran it.

Model (parameters in :class:`~tactstiff.params.SimulationModel`):

* peg: rigid body; body frame origin at the base centre, ``+y`` along its axis; the handle's
  flat faces at ``x_b = -d/2`` (finger 1) and ``+d/2`` (finger 2);
* fingertips: circles of radius ``R`` translating without rotation (point masses);
* tip-face contact: penetration ``R - gap`` of the tip centre's distance ``gap`` from the face;
  normal force ``k depth + c depth_rate`` (no adhesion) at the foot of the perpendicular from
  the tip centre (the face normal passes through the tip centre, as in Sec. 2);
* friction: a tangential stick spring ``f = -k_t z - b_t v``; when ``|f| > mu N`` the contact
  slides with ``f = -sign(v) mu N - b_slide v`` and the anchor ``z`` is dragged onto the cone,
  so a grasp inside the cone holds without creep (real stick);
* table: the two base corners against the plane ``y = 0``, the same laws;
* semi-implicit (symplectic) Euler at the step ``dt``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import SimulationModel

# the argument checks of the simulation's public functions are validation's own
describe = v.show
scalar = v.scalar

MODEL_FIELDS = (
    "tip_radius",
    "handle_width",
    "base_half_width",
    "com_height",
    "peg_mass",
    "peg_inertia",
    "finger_mass",
    "finger_damping",
    "contact_stiffness",
    "contact_damping",
    "tangential_stiffness",
    "tangential_damping",
    "sliding_damping",
    "table_stiffness",
    "table_damping",
    "table_mu",
    "table_tangential_stiffness",
    "table_tangential_damping",
    "dt",
    "gravity",
)
"""The :class:`~tactstiff.params.SimulationModel` fields of the kernel's parameter vector, in
order (:func:`model_vector`); the kernel reads them through the ``P_*`` indices below."""

P_TIP_RADIUS = MODEL_FIELDS.index("tip_radius")
P_HANDLE_WIDTH = MODEL_FIELDS.index("handle_width")
P_BASE_HALF_WIDTH = MODEL_FIELDS.index("base_half_width")
P_COM_HEIGHT = MODEL_FIELDS.index("com_height")
P_PEG_MASS = MODEL_FIELDS.index("peg_mass")
P_PEG_INERTIA = MODEL_FIELDS.index("peg_inertia")
P_FINGER_MASS = MODEL_FIELDS.index("finger_mass")
P_FINGER_DAMPING = MODEL_FIELDS.index("finger_damping")
P_CONTACT_STIFFNESS = MODEL_FIELDS.index("contact_stiffness")
P_CONTACT_DAMPING = MODEL_FIELDS.index("contact_damping")
P_TANGENTIAL_STIFFNESS = MODEL_FIELDS.index("tangential_stiffness")
P_TANGENTIAL_DAMPING = MODEL_FIELDS.index("tangential_damping")
P_SLIDING_DAMPING = MODEL_FIELDS.index("sliding_damping")
P_TABLE_STIFFNESS = MODEL_FIELDS.index("table_stiffness")
P_TABLE_DAMPING = MODEL_FIELDS.index("table_damping")
P_TABLE_MU = MODEL_FIELDS.index("table_mu")
P_TABLE_TANGENTIAL_STIFFNESS = MODEL_FIELDS.index("table_tangential_stiffness")
P_TABLE_TANGENTIAL_DAMPING = MODEL_FIELDS.index("table_tangential_damping")
P_DT = MODEL_FIELDS.index("dt")
P_GRAVITY = MODEL_FIELDS.index("gravity")

# layout of the output vector of ``contact_forces`` (forces on the peg, then on the fingers);
# public for the compiled servo loop of :mod:`.kernel`
OUT_PEG_FORCE = 0  # Fx, Fy on the peg
OUT_PEG_TORQUE = 2  # torque on the peg about its centre of mass
OUT_TIP_FORCE = 3  # fx, fy on finger 1, then on finger 2
OUT_NORMAL = 7  # normal force of tip 1, tip 2
OUT_POINT = 9  # px, py of contact 1, then of contact 2
OUT_SIZE = 13


def model_vector(m: SimulationModel) -> np.ndarray:
    """The model's mechanical parameters as the float vector the kernel reads.

    Parameters
    ----------
    m : SimulationModel
        Physical parameters.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(MODEL_FIELDS),)``; ``m.<field>`` at index ``P_<FIELD>``.
    """
    return np.array([float(getattr(m, f)) for f in MODEL_FIELDS])


def clockwise_deg(theta: ArrayLike) -> np.ndarray:
    """Peg angle (rad, counter-clockwise) as the interface reports it: degrees from vertical,
    positive clockwise (the peg leaning towards finger 2).

    Parameters
    ----------
    theta : array_like
        Angle, rad, counter-clockwise.

    Returns
    -------
    numpy.ndarray
        Degrees, clockwise.
    """
    return -np.degrees(theta)


def theta_from_clockwise_deg(deg: ArrayLike) -> np.ndarray:
    """Inverse of :func:`clockwise_deg`: degrees clockwise to rad counter-clockwise.

    Parameters
    ----------
    deg : array_like
        Degrees from vertical, positive clockwise.

    Returns
    -------
    numpy.ndarray
        Rad, counter-clockwise.
    """
    return -np.radians(deg)


@dataclass
class State:
    """Mechanical state of ``N`` trials (arrays, SI, ``theta`` counter-clockwise).

    Attributes
    ----------
    com, vel : (2, N) arrays
        Peg centre of mass and its velocity.
    theta, omega : (N,) arrays
        Peg angle and rate.
    tip, tip_vel : (finger, xy, N) arrays
        Tip centres and their velocities.
    stick_tip, stick_table : (2, N) arrays
        Stretch of the tangential stick springs of the two tips and the two base corners.
    """

    com: np.ndarray
    vel: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    tip: np.ndarray
    tip_vel: np.ndarray
    stick_tip: np.ndarray
    stick_table: np.ndarray

    @classmethod
    def at_rest(cls, com: np.ndarray, theta: np.ndarray, tip: np.ndarray) -> State:
        """A state with the peg and tips at rest and the stick springs relaxed.

        Parameters
        ----------
        com : (2, N) array
            Peg centre of mass.
        theta : (N,) array
            Peg angle, rad, counter-clockwise.
        tip : (finger, xy, N) array
            Tip centres.

        Returns
        -------
        State
        """
        n = theta.shape[0]
        zeros = np.zeros((2, n))
        return cls(
            com,
            zeros.copy(),
            theta,
            np.zeros(n),
            tip,
            np.zeros((2, 2, n)),
            zeros.copy(),
            zeros.copy(),
        )

    def copy(self) -> State:
        """An independent copy."""
        return State(*(np.array(getattr(self, f), dtype=float) for f in self.__dataclass_fields__))

    def take(self, index: ArrayLike) -> State:
        """The trials selected by ``index`` (a copy)."""
        idx = np.atleast_1d(index)
        return State(
            *(np.array(getattr(self, f)[..., idx], dtype=float) for f in self.__dataclass_fields__)
        )


@njit(cache=True, inline="always", error_model="numpy")
def _friction(z, rate, normal, mu, k, b, b_slide, dt, update):
    """Stick-spring Coulomb friction; returns (force, new spring stretch)."""
    zn = z + rate * dt
    force = -k * zn - b * rate
    limit = mu * normal
    if abs(force) > limit:
        coulomb = limit if force > 0 else -limit
        force = coulomb - b_slide * rate
        zn = -coulomb / k
    return force, (zn if update else z)


@njit(cache=True, inline="always", error_model="numpy")
def contact_forces(
    i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, update, out
) -> None:
    """Contact wrench on the peg and forces on the tips for trial ``i``.

    Writes ``out`` (layout ``_OUT_*``): [Fx, Fy, torque, f1x, f1y, f2x, f2y, N1, N2, px1, py1,
    px2, py2], the forces on the peg, then on the fingers, the tip normal forces and the
    contact points. Updates the stick springs when ``update``.
    """
    R, d = p[P_TIP_RADIUS], p[P_HANDLE_WIDTH]
    w, hc = p[P_BASE_HALF_WIDTH], p[P_COM_HEIGHT]
    kc, bc = p[P_CONTACT_STIFFNESS], p[P_CONTACT_DAMPING]
    kt, bt, bs = p[P_TANGENTIAL_STIFFNESS], p[P_TANGENTIAL_DAMPING], p[P_SLIDING_DAMPING]
    kT, bT, muT = p[P_TABLE_STIFFNESS], p[P_TABLE_DAMPING], p[P_TABLE_MU]
    kTt, bTt = p[P_TABLE_TANGENTIAL_STIFFNESS], p[P_TABLE_TANGENTIAL_DAMPING]
    dt = p[P_DT]
    c, s = np.cos(theta[i]), np.sin(theta[i])
    gx, gy = com[0, i], com[1, i]
    bx, by = gx + hc * s, gy - hc * c
    fx_tot, fy_tot, tq = 0.0, 0.0, 0.0
    for f in range(2):
        side = -1.0 if f == 0 else 1.0
        tx, ty = tip[f, 0, i], tip[f, 1, i]
        gap = side * ((tx - bx) * c + (ty - by) * s) - d / 2
        depth = R - gap
        px, py = tx - side * gap * c, ty - side * gap * s
        rx, ry = px - gx, py - gy
        vx = vel[0, i] - omega[i] * ry - tip_vel[f, 0, i]
        vy = vel[1, i] + omega[i] * rx - tip_vel[f, 1, i]
        fn, ft = 0.0, 0.0
        if depth > 0:
            fn = max(0.0, kc * depth + bc * side * (vx * c + vy * s))
            ft, z = _friction(stick_tip[f, i], vy * c - vx * s, fn, mu[i], kt, bt, bs, dt, update)
            stick_tip[f, i] = z
        elif update:
            stick_tip[f, i] = 0.0
        fx = -side * fn * c - ft * s
        fy = -side * fn * s + ft * c
        fx_tot += fx
        fy_tot += fy
        tq += rx * fy - ry * fx
        out[OUT_TIP_FORCE + 2 * f] = -fx
        out[OUT_TIP_FORCE + 2 * f + 1] = -fy
        out[OUT_NORMAL + f] = fn
        out[OUT_POINT + 2 * f] = px
        out[OUT_POINT + 2 * f + 1] = py
    for j in range(2):
        side = -1.0 if j == 0 else 1.0
        cy_world = by + side * w * s
        rx, ry = bx + side * w * c - gx, cy_world - gy
        wx = vel[0, i] - omega[i] * ry
        wy = vel[1, i] + omega[i] * rx
        if cy_world < 0:
            tn = max(0.0, -kT * cy_world - bT * wy)
            tt, z = _friction(stick_table[j, i], wx, tn, muT, kTt, bTt, 0.0, dt, update)
            stick_table[j, i] = z
            fx_tot += tt
            fy_tot += tn
            tq += rx * tn - ry * tt
        elif update:
            stick_table[j, i] = 0.0
    out[OUT_PEG_FORCE], out[OUT_PEG_FORCE + 1], out[OUT_PEG_TORQUE] = fx_tot, fy_tot, tq


@njit(cache=True, error_model="numpy", parallel=True)
def advance(
    steps: int,
    com: np.ndarray,
    vel: np.ndarray,
    theta: np.ndarray,
    omega: np.ndarray,
    tip: np.ndarray,
    tip_vel: np.ndarray,
    stick_tip: np.ndarray,
    stick_table: np.ndarray,
    command: np.ndarray,
    mu: np.ndarray,
    p: np.ndarray,
    normal: np.ndarray,
) -> None:
    """Integrate every trial ``steps`` steps under constant finger forces ``command``.

    The state arrays (the fields of :class:`State`) are updated in place; on return
    ``normal`` (2, N) holds the tip normal forces at the final state (what the fingertip force
    sensors read at the next servo tick). :func:`advance_state` takes a :class:`State`.

    Parameters
    ----------
    steps : int
        Integration steps of ``p[P_DT]``.
    com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table : numpy.ndarray
        The fields of :class:`State`, updated in place.
    command : (finger, xy, N) array
        Forces the finger drives apply, N.
    mu : (N,) array
        Tip-handle friction coefficient of each trial (contiguous float).
    p : numpy.ndarray
        :func:`model_vector` of the model.
    normal : (2, N) array
        Output: tip normal forces, N.
    """
    scratch = np.empty((theta.shape[0], OUT_SIZE))
    for i in prange(theta.shape[0]):  # trials are independent: threads cannot change results
        advance_trial(
            i, steps, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, command,
            mu, p, normal, scratch[i],
        )  # fmt: skip


@njit(cache=True, inline="always", error_model="numpy")
def advance_trial(
    i, steps, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, command, mu, p,
    normal, out,
) -> None:  # fmt: skip
    """:func:`advance` for trial ``i`` alone (``out``: scratch of ``OUT_SIZE``); the compiled
    servo loop of :mod:`.kernel` calls it between its controller ticks."""
    mp, ip = p[P_PEG_MASS], p[P_PEG_INERTIA]
    mf, bf = p[P_FINGER_MASS], p[P_FINGER_DAMPING]
    dt, g = p[P_DT], p[P_GRAVITY]
    for _ in range(steps):
        contact_forces(
            i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, True, out
        )
        for f in range(2):
            fx, fy = out[OUT_TIP_FORCE + 2 * f], out[OUT_TIP_FORCE + 2 * f + 1]
            ax = (command[f, 0, i] + fx - bf * tip_vel[f, 0, i]) / mf
            ay = (command[f, 1, i] + fy - bf * tip_vel[f, 1, i]) / mf - g
            tip_vel[f, 0, i] += ax * dt
            tip_vel[f, 1, i] += ay * dt
            tip[f, 0, i] += tip_vel[f, 0, i] * dt
            tip[f, 1, i] += tip_vel[f, 1, i] * dt
        vel[0, i] += out[OUT_PEG_FORCE] / mp * dt
        vel[1, i] += (out[OUT_PEG_FORCE + 1] / mp - g) * dt
        omega[i] += out[OUT_PEG_TORQUE] / ip * dt
        com[0, i] += vel[0, i] * dt
        com[1, i] += vel[1, i] * dt
        theta[i] += omega[i] * dt
    contact_forces(
        i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, False, out
    )
    normal[0, i], normal[1, i] = out[OUT_NORMAL], out[OUT_NORMAL + 1]


def advance_state(
    s: State, steps: int, command: np.ndarray, mu: np.ndarray, p: np.ndarray, normal: np.ndarray
) -> None:
    """:func:`advance` on the arrays of ``s`` (updated in place).

    Parameters
    ----------
    s : State
        Mechanical state, updated in place.
    steps : int
        Integration steps of the model's ``dt``.
    command : (finger, xy, N) array
        Finger drive forces, N, held over the steps.
    mu : (N,) array
        Tip-handle friction coefficient (contiguous float).
    p : numpy.ndarray
        :func:`model_vector` of the model.
    normal : (2, N) array
        Output: tip normal forces at the final state, N.
    """
    advance(
        steps,
        s.com,
        s.vel,
        s.theta,
        s.omega,
        s.tip,
        s.tip_vel,
        s.stick_tip,
        s.stick_table,
        command,
        mu,
        p,
        normal,
    )


def contact_wrench(s: State, mu: ArrayLike, m: SimulationModel) -> dict[str, np.ndarray]:
    """Contact forces of the current state without advancing it (for analysis and tests).

    Parameters
    ----------
    s : State
        Mechanical state (not changed).
    mu : array_like
        Tip-handle friction coefficient in [0, :data:`MU_MAX`], a scalar or one per trial.
    m : SimulationModel
        Physical parameters.

    Returns
    -------
    dict of numpy.ndarray
        ``force_peg`` (2, N) and ``torque_peg`` (N,) about the centre of mass, ``force_tip``
        (finger, xy, N) on the fingers, ``normal`` (2, N) the tip normal forces and ``point``
        (finger, xy, N) the contact points on the faces.

    Raises
    ------
    ValueError, TypeError
        Naming the argument: ``s`` not a finite :class:`State`, ``mu`` out of range or not
        one per trial, ``m`` not a model.
    """
    check_state("s", s)
    check_model("m", m)
    n = s.theta.shape[0]
    mu = _trial_values("mu", v.in_closed_interval("mu", mu, 0.0, MU_MAX), n, "s")
    return unchecked_contact_wrench(s, mu, m)


def _trial_values(name: str, arr: np.ndarray, n: int, trials_name: str) -> np.ndarray:
    """``arr`` (a scalar or one value per trial) broadcast to the ``n`` trials."""
    if arr.shape not in ((), (1,), (n,)):
        raise ValueError(
            f"{name} (shape {arr.shape}) must be a scalar or one value per trial of "
            f"{trials_name} ({n})"
        )
    return np.broadcast_to(arr, (n,)).copy()


def unchecked_contact_wrench(s: State, mu: np.ndarray, m: SimulationModel) -> dict[str, np.ndarray]:
    """:func:`contact_wrench` without the checks, for the recorder of a run (whose diverged
    trials may hold non-finite values).

    Parameters
    ----------
    s : State
        Mechanical state (not changed).
    mu : numpy.ndarray
        Friction coefficient, broadcast to the trials.
    m : SimulationModel
        Physical parameters.

    Returns
    -------
    dict of numpy.ndarray
        As :func:`contact_wrench`.
    """
    n = s.theta.shape[0]
    p = model_vector(m)
    mu = np.broadcast_to(np.asarray(mu, dtype=float), (n,)).copy()
    res = np.empty((OUT_SIZE, n))
    out = np.empty(OUT_SIZE)
    st, sb = s.stick_tip.copy(), s.stick_table.copy()
    for i in range(n):
        contact_forces(
            i, s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, st, sb, mu, p, False, out
        )
        res[:, i] = out
    return {
        "force_peg": res[OUT_PEG_FORCE : OUT_PEG_FORCE + 2],
        "torque_peg": res[OUT_PEG_TORQUE],
        "force_tip": res[OUT_TIP_FORCE : OUT_TIP_FORCE + 4].reshape(2, 2, n),
        "normal": res[OUT_NORMAL : OUT_NORMAL + 2],
        "point": res[OUT_POINT : OUT_POINT + 4].reshape(2, 2, n),
    }


# --- argument checks shared by the simulation's public functions ----------------------------

MU_MAX = 1e3
"""Largest tip-handle friction coefficient the simulation accepts (the friction command's
range; far beyond any real pair of surfaces, and small enough that ``mu`` times a contact
force cannot overflow)."""

K_THETA_RANGE = (1e-6, 1e3)
"""Rotational stiffnesses the simulation accepts, N m/rad: from far below the paper's 0.06 to
far above the servo's stability limit (about 5), so the products with it cannot overflow."""

MAX_FORCE_N = 100.0
"""Largest squeeze or grasp force of a tip the simulation accepts, N (the hand's grasp force
is 2)."""

POSITION_LIMIT_M = 1.0
"""Largest coordinate of a tip centre or contact point the checks accept, m (the hand's
workspace is a few centimetres; beyond this the geometry's products could overflow)."""

DIVERGED_TILT_RAD = 1.5
"""A trial whose peg tilts further than this, rad (86 deg), has left the model's range: both
engines stop it as diverged (the grasp geometry assumes the peg upright within the tips)."""

DIVERGED_RATE_RAD_S = 1e3
"""A trial whose peg spins faster than this, rad/s, has diverged (both engines)."""

DIVERGED_TIP_TRAVEL_M = 0.5
"""A trial whose tip moved further than this from its start, m, was flung away (both
engines; the hand's workspace is a few centimetres)."""

HOLD_DIVERGED_TILT_RAD = 1.0
"""The held-grasp loop of the stability analysis stops a trial past this tilt, rad: the
linear hold model no longer describes it."""

HOLD_DIVERGED_TIP_TRAVEL_M = 0.05
"""The held-grasp loop stops a trial whose tip moved further than this from its start, m."""


def check_model(name: str, m: object) -> SimulationModel:
    """``m`` itself if it is a :class:`~tactstiff.params.SimulationModel`.

    Else a ``TypeError`` naming ``name``.
    """
    return v.instance(name, m, SimulationModel, "")


def whole(name: str, value: object, low: int, high: int, *, why: str = "") -> int:
    """:func:`tactstiff.validation.integer`, with a one-line message for any argument.

    Parameters
    ----------
    name : str
        The argument's name.
    value : object
        The argument: an integer, or a float with an integral value.
    low, high : int
        Inclusive range.
    why : str
        The reason for the range, for the message.

    Returns
    -------
    int
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        reason = f" ({why})" if why else ""
        raise ValueError(
            f"{name} must be an integer in [{low}, {high}]{reason} (got {describe(value)})"
        )
    return v.integer(name, value, low, high, why=why)


def choice(name: str, value: object, allowed: tuple[str, ...]) -> str:
    """:func:`tactstiff.validation.one_of`, with a one-line message for any argument.

    Parameters
    ----------
    name : str
        The argument's name.
    value : object
        The argument.
    allowed : tuple of str
        The accepted values.

    Returns
    -------
    str
    """
    if not isinstance(value, str):
        raise ValueError(f"{name} must be one of {', '.join(allowed)} (got {describe(value)})")
    return v.one_of(name, value, allowed)


_STATE_SHAPES = {
    "com": (2,),
    "vel": (2,),
    "theta": (),
    "omega": (),
    "tip": (2, 2),
    "tip_vel": (2, 2),
    "stick_tip": (2,),
    "stick_table": (2,),
}


def check_state(name: str, s: object) -> State:
    """``s`` itself if it is a :class:`State` of consistent shapes and finite values.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    s : object
        The argument.

    Returns
    -------
    State

    Raises
    ------
    TypeError
        If ``s`` is not a :class:`State`.
    ValueError
        If its arrays do not share one trial axis or hold a non-finite value.
    """
    if not isinstance(s, State):
        raise TypeError(f"{name} must be a State (got {describe(s)})")
    theta = np.asarray(s.theta)
    if theta.ndim != 1:
        raise ValueError(f"{name}.theta must be a 1-d array over trials (got shape {theta.shape})")
    n = theta.shape[0]
    for field, lead in _STATE_SHAPES.items():
        arr = np.asarray(getattr(s, field))
        if arr.shape != (*lead, n) or arr.dtype.kind not in "fi":
            raise ValueError(
                f"{name}.{field} must be a numeric array of shape {(*lead, n)} "
                f"(got shape {arr.shape}, dtype {arr.dtype})"
            )
        if not np.isfinite(arr).all():
            raise ValueError(f"{name}.{field} must be finite")
    for field in ("com", "tip"):
        if (np.abs(getattr(s, field)) > POSITION_LIMIT_M).any():
            raise ValueError(
                f"{name}.{field} must lie within {POSITION_LIMIT_M:g} m of the origin "
                "(the hand's workspace)"
            )
    return s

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

from ..params import SimulationModel

# indices into the parameter vector built by ``model_vector``
_FIELDS = (
    "tip_radius", "handle_width", "base_half_width", "com_height", "peg_mass", "peg_inertia",
    "finger_mass", "finger_damping", "contact_stiffness", "contact_damping",
    "tangential_stiffness", "tangential_damping", "sliding_damping", "table_stiffness",
    "table_damping", "table_mu", "table_tangential_stiffness", "table_tangential_damping",
    "dt", "gravity",
)  # fmt: skip


def model_vector(m: SimulationModel) -> np.ndarray:
    """The model's mechanical parameters as the float vector the kernel reads."""
    return np.array([float(getattr(m, f)) for f in _FIELDS])


@dataclass
class State:
    """Mechanical state of ``N`` trials (arrays, SI, ``theta`` counter-clockwise).

    ``com`` and ``vel`` (2, N): peg centre of mass; ``theta``, ``omega`` (N,): peg angle and
    rate; ``tip``, ``tip_vel`` (finger, xy, N): tip centres; ``stick_tip``, ``stick_table``
    (2, N): stretch of the tangential stick springs of the two tips and the two base corners.
    """

    com: np.ndarray
    vel: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    tip: np.ndarray
    tip_vel: np.ndarray
    stick_tip: np.ndarray
    stick_table: np.ndarray

    def copy(self) -> State:
        """An independent copy."""
        return State(*(np.array(getattr(self, f), dtype=float) for f in self.__dataclass_fields__))

    def take(self, index) -> State:
        """The trials selected by ``index``."""
        idx = np.atleast_1d(index)
        return State(*(np.array(getattr(self, f)[..., idx], dtype=float)
                       for f in self.__dataclass_fields__))  # fmt: skip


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
def _contacts(i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, update,
              out):  # fmt: skip
    """Contact wrench on the peg and forces on the tips for trial ``i``.

    ``out``: [Fx, Fy, torque, f1x, f1y, f2x, f2y, N1, N2, px1, py1, px2, py2] (forces on the
    peg, then on the fingers). Updates the stick springs when ``update``.
    """
    R, d, w, hc = p[0], p[1], p[2], p[3]
    kc, bc, kt, bt, bs = p[8], p[9], p[10], p[11], p[12]
    kT, bT, muT, kTt, bTt, dt = p[13], p[14], p[15], p[16], p[17], p[18]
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
        out[3 + 2 * f] = -fx
        out[4 + 2 * f] = -fy
        out[7 + f] = fn
        out[9 + 2 * f] = px
        out[10 + 2 * f] = py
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
    out[0], out[1], out[2] = fx_tot, fy_tot, tq


@njit(cache=True, error_model="numpy", parallel=True)
def advance(steps, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, command, mu,
            p, normal):  # fmt: skip
    """Integrate every trial ``steps`` steps under constant finger forces ``command``.

    On return ``normal`` (2, N) holds the tip normal forces at the final state (what the
    fingertip force sensors read at the next servo tick).
    """
    mp, ip, mf, bf, dt, g = p[4], p[5], p[6], p[7], p[18], p[19]
    scratch = np.empty((theta.shape[0], 13))
    for i in prange(theta.shape[0]):  # trials are independent: threads cannot change results
        out = scratch[i]
        for _ in range(steps):
            _contacts(i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p,
                      True, out)  # fmt: skip
            for f in range(2):
                ax = (command[f, 0, i] + out[3 + 2 * f] - bf * tip_vel[f, 0, i]) / mf
                ay = (command[f, 1, i] + out[4 + 2 * f] - bf * tip_vel[f, 1, i]) / mf - g
                tip_vel[f, 0, i] += ax * dt
                tip_vel[f, 1, i] += ay * dt
                tip[f, 0, i] += tip_vel[f, 0, i] * dt
                tip[f, 1, i] += tip_vel[f, 1, i] * dt
            vel[0, i] += out[0] / mp * dt
            vel[1, i] += (out[1] / mp - g) * dt
            omega[i] += out[2] / ip * dt
            com[0, i] += vel[0, i] * dt
            com[1, i] += vel[1, i] * dt
            theta[i] += omega[i] * dt
        _contacts(i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, False,
                  out)  # fmt: skip
        normal[0, i], normal[1, i] = out[7], out[8]


def contact_wrench(s: State, mu, m: SimulationModel) -> dict[str, np.ndarray]:
    """Contact forces of the current state without advancing it (for analysis and tests).

    Returns ``force_peg`` (2, N), ``torque_peg`` (N,) about the centre of mass,
    ``force_tip`` (finger, xy, N) on the fingers, ``normal`` (2, N) and ``point`` (finger,
    xy, N) the contact points on the faces.
    """
    n = s.theta.shape[0]
    p = model_vector(m)
    mu = np.broadcast_to(np.asarray(mu, dtype=float), (n,)).copy()
    res = np.empty((13, n))
    out = np.empty(13)
    st, sb = s.stick_tip.copy(), s.stick_table.copy()
    for i in range(n):
        _contacts(i, s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, st, sb, mu, p, False, out)
        res[:, i] = out
    return {
        "force_peg": res[0:2], "torque_peg": res[2],
        "force_tip": res[3:7].reshape(2, 2, n), "normal": res[7:9],
        "point": res[9:13].reshape(2, 2, n),
    }  # fmt: skip

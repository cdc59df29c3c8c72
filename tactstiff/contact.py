"""The fingertip contact and the hand's servo, derived from the hardware (Secs 4.1, 4.2, 5.2).

The paper gives the fingertip (a 25.4 mm core, a 0.6 mm array and a 2.4 mm silicone cover,
Sec. 4.2), the 500 Hz servo (Sec. 5.2) and a 2 cm handle (Sec. 4.1), but no contact or servo
constants. The Sec. 5 simulation needs them, and its headlines depend on them, so they are
derived here from the same cover the tactile forward model uses
(:mod:`tactstiff.tactile.sensor`), each with its model stated:

- **Contact patch.** A line contact of length ``L`` of the covered tip (radius ``R``) on the
  flat handle under the grasp force ``F``: Hertz half-width
  ``b = sqrt(4 F R / (pi E* L))``, ``E* = E / (1 - nu^2)``; patch area ``A = 2 b L``
  (1.73 mm and 34.6 mm^2 at 2 N).
- **Normal stiffness** ``k_n = E A / h``: the cover under the patch as a column of height
  ``h`` (1.44e4 N/m, a 0.14 mm indentation at 2 N). A bonded, nearly incompressible layer is
  stiffer than the unconfined column; the plausible range of ``params.ASSUMED`` covers a
  factor 2 either way.
- **Tangential (stick) stiffness** ``k_t = G A_eff / h``, ``G = E / (2 (1 + nu))``, with the
  shear spread one layer thickness around the patch, ``A_eff = (2 b + 2 h)(L + 2 h)``
  (1.70e4 N/m); without the spread ``G A / h`` = 4.8e3 N/m, the range's lower end.
- **Contact damping** from the cover's loss factor ``eta`` at the contact mode
  ``omega = sqrt(k / m_f)`` of the finger's tip mass: ``c = eta k / omega = eta sqrt(k m_f)``
  (eta = 0.15 for silicone: 4.0 and 4.4 N s/m).
- **Servo damping.** The object's rotational damping ``b_theta`` is applied by the two
  fingers at ``d / 2`` from the centre, so each finger's velocity loop has the gain
  ``b_f = 2 b_theta / d^2`` on its tip mass ``m_f``; an explicit velocity feedback sampled
  every ``T`` is stable for ``b_f T / m_f < 2``, i.e. ``b_theta < d^2 m_f / T`` (0.01 N m s/rad
  for the paper's hand). The design takes half of it (a gain margin of 2): 0.005.
- **The stiffness ceiling of schemes (b) and (c).** A stiffness ``K`` with the damping
  ``b_theta`` (plus the drives' own ``b_drive d^2 / 2``) sampled every ``T`` is stable for
  ``K < 2 (b_theta + b_drive d^2 / 2) / T``: 5.10 N m/rad at the paper's 500 Hz, the bracket
  4.96-5.17 the period map finds for (b) at 25 Hz and for (c) at every rate. It is set by the
  servo, not by touch.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from .codegen import NumericFunctions, cached_derivation, lambdify_named
from .params import COVER_LOSS_FACTOR, SimulationModel
from .setup import current


@dataclass(frozen=True)
class ContactDerivation:
    """The symbolic contact and servo model (module docstring for each equation).

    Attributes
    ----------
    F, L, R, E, nu, h, eta, m_f, d, T, b_drive, b_theta : sympy.Symbol
        Grasp force, contact length, tip radius, cover modulus and Poisson's ratio, cover
        thickness, loss factor, finger tip mass, handle width, servo period, drive damping
        (per finger, N s/m), object rotational damping.
    half_width, patch_area, normal_stiffness, shear_modulus, tangential_stiffness,
    tangential_stiffness_no_spread, damping_normal, damping_tangential, damping_bound,
    damping_design, stiffness_ceiling : sympy.Expr
        The closed forms.
    """

    F: sp.Symbol
    L: sp.Symbol
    R: sp.Symbol
    E: sp.Symbol
    nu: sp.Symbol
    h: sp.Symbol
    eta: sp.Symbol
    m_f: sp.Symbol
    d: sp.Symbol
    T: sp.Symbol
    b_drive: sp.Symbol
    b_theta: sp.Symbol
    half_width: sp.Expr
    patch_area: sp.Expr
    normal_stiffness: sp.Expr
    shear_modulus: sp.Expr
    tangential_stiffness: sp.Expr
    tangential_stiffness_no_spread: sp.Expr
    damping_normal: sp.Expr
    damping_tangential: sp.Expr
    damping_bound: sp.Expr
    damping_design: sp.Expr
    stiffness_ceiling: sp.Expr


@cached_derivation
def derivation() -> ContactDerivation:
    """Derive the contact stiffnesses, dampings and the servo bounds.

    The servo bounds come from the discrete loops themselves, solved for the pole at
    ``z = -1``: the finger's velocity loop ``v[k+1] = (1 - b_f T / m_f) v[k]`` and the
    damper-dominated stiffness loop of the object angle ``x[k+1] = (1 - K T / B) x[k]``.

    Returns
    -------
    ContactDerivation
    """
    F, L, R, E, h, eta, m_f, d, T = sp.symbols("F L R E h eta m_f d T", positive=True)
    nu = sp.Symbol("nu", positive=True)
    b_drive, b_theta, K = sp.symbols("b_drive b_theta K", positive=True)
    e_star = E / (1 - nu**2)
    b = sp.sqrt(4 * F * R / (sp.pi * e_star * L))
    area = 2 * b * L
    k_n = E * area / h
    g = E / (2 * (1 + nu))
    k_t = g * (2 * b + 2 * h) * (L + 2 * h) / h
    k_t0 = g * area / h
    # velocity loop of one finger: z = 1 - b_f T / m_f, stable for |z| < 1, b_f = 2 b / d^2
    b_f = 2 * b_theta / d**2
    pole = 1 - b_f * T / m_f
    bound = sp.solve(sp.Eq(pole, -1), b_theta)[0]
    # a stiffness K with the damping B on a light rotor, sampled every T: the damper carries
    # the spring's torque, B (x[k+1] - x[k]) / T = -K x[k], so z = 1 - K T / B, which reaches
    # -1 at K = 2 B / T; B the total damping (commanded and the drives' own, b_drive d^2 / 2)
    total = b_theta + b_drive * d**2 / 2
    ceiling = sp.solve(sp.Eq(1 - K * T / total, -1), K)[0]
    return ContactDerivation(
        F=F,
        L=L,
        R=R,
        E=E,
        nu=nu,
        h=h,
        eta=eta,
        m_f=m_f,
        d=d,
        T=T,
        b_drive=b_drive,
        b_theta=b_theta,
        half_width=b,
        patch_area=sp.simplify(area),
        normal_stiffness=sp.simplify(k_n),
        shear_modulus=g,
        tangential_stiffness=k_t,
        tangential_stiffness_no_spread=sp.simplify(k_t0),
        damping_normal=eta * sp.sqrt(k_n * m_f),
        damping_tangential=eta * sp.sqrt(k_t * m_f),
        damping_bound=sp.simplify(bound),
        damping_design=sp.simplify(bound / 2),
        stiffness_ceiling=sp.simplify(ceiling),
    )


@cache
def _numeric() -> NumericFunctions:
    dv = derivation()
    cover = {"F": dv.F, "L": dv.L, "R": dv.R, "E": dv.E, "nu": dv.nu, "h": dv.h}
    contact = lambdify_named(
        {
            "half_width": dv.half_width,
            "patch_area": dv.patch_area,
            "normal_stiffness": dv.normal_stiffness,
            "tangential_stiffness": dv.tangential_stiffness,
            "tangential_stiffness_no_spread": dv.tangential_stiffness_no_spread,
        },
        cover,
        docs={"normal_stiffness": "E A / h", "tangential_stiffness": "G A_eff / h"},
    )
    servo = lambdify_named(
        {"damping_bound": dv.damping_bound, "damping_design": dv.damping_design},
        {"d": dv.d, "m_f": dv.m_f, "T": dv.T},
    )
    ceiling = lambdify_named(
        {"stiffness_ceiling": dv.stiffness_ceiling},
        {"b_theta": dv.b_theta, "b_drive": dv.b_drive, "d": dv.d, "T": dv.T},
    )
    return NumericFunctions({**contact, **servo, **ceiling})


@dataclass(frozen=True)
class ContactParameters:
    """The contact and servo constants derived for one hand (SI).

    Attributes
    ----------
    half_width : float
        Hertz half-width of the line contact, m.
    patch_area : float
        ``2 b L``, m^2.
    normal_stiffness, tangential_stiffness, tangential_stiffness_no_spread : float
        ``E A / h``, ``G A_eff / h``, ``G A / h``, N/m.
    normal_damping, tangential_damping : float
        ``eta sqrt(k m_f)``, N s/m.
    damping_bound, damping_design : float
        ``d^2 m_f / T`` and half of it, N m s/rad.
    stiffness_ceiling : float
        ``2 (b_theta + b_drive d^2 / 2) / T`` at the model's ``b_theta``, N m/rad.
    """

    half_width: float
    patch_area: float
    normal_stiffness: float
    tangential_stiffness: float
    tangential_stiffness_no_spread: float
    normal_damping: float
    tangential_damping: float
    damping_bound: float
    damping_design: float
    stiffness_ceiling: float


def derived_parameters(
    grasp_force: float | None = None,
    *,
    loss_factor: float = COVER_LOSS_FACTOR,
    model=None,
    tactile=None,
    fingertip=None,
    hand=None,
    peg=None,
) -> ContactParameters:
    """The contact and servo constants of a hand, from its cover, fingers and servo.

    Parameters
    ----------
    grasp_force : float, optional
        Normal force at each fingertip, N, in (0, 1e3] (default the model's grasp force).
    loss_factor : float
        Loss factor of the cover, in (0, 2] (default :data:`~tactstiff.params.COVER_LOSS_FACTOR`).
    model, tactile, fingertip, hand, peg : optional
        :class:`~tactstiff.params.SimulationModel`, :class:`~tactstiff.params.TactileModel`,
        :class:`~tactstiff.params.Fingertip`, :class:`~tactstiff.params.Hand`,
        :class:`~tactstiff.params.Peg` (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    ContactParameters

    Raises
    ------
    ValueError
        Naming ``grasp_force`` or ``loss_factor`` out of range.
    """
    from . import validation as v

    s = current()
    model = s.simulation if model is None else model
    tactile = s.tactile_model if tactile is None else tactile
    fingertip = s.fingertip if fingertip is None else fingertip
    hand = s.hand if hand is None else hand
    peg = s.peg if peg is None else peg
    force = model.grasp_force if grasp_force is None else grasp_force
    force = v.scalar_in("grasp_force", force, 0.0, 1e3)
    if force <= 0:
        raise ValueError(f"grasp_force must lie in (0, 1000] N (got {force:g})")
    eta = v.scalar_in("loss_factor", loss_factor, 0.0, 2.0)
    if eta <= 0:
        raise ValueError(f"loss_factor must lie in (0, 2] (got {eta:g})")
    f = _numeric()
    cover = {
        "F": force,
        "L": tactile.contact_length,
        "R": fingertip.contact_radius,
        "E": tactile.elastic_modulus,
        "nu": tactile.poisson_ratio,
        "h": fingertip.cover_thickness,
    }
    k_n = float(f.normal_stiffness(**cover))
    k_t = float(f.tangential_stiffness(**cover))
    period = 1.0 / hand.servo_rate
    servo = {"d": peg.handle_width, "m_f": model.finger_mass, "T": period}
    return ContactParameters(
        half_width=float(f.half_width(**cover)),
        patch_area=float(f.patch_area(**cover)),
        normal_stiffness=k_n,
        tangential_stiffness=k_t,
        tangential_stiffness_no_spread=float(f.tangential_stiffness_no_spread(**cover)),
        normal_damping=eta * float(np.sqrt(k_n * model.finger_mass)),
        tangential_damping=eta * float(np.sqrt(k_t * model.finger_mass)),
        damping_bound=float(f.damping_bound(**servo)),
        damping_design=float(f.damping_design(**servo)),
        stiffness_ceiling=float(
            f.stiffness_ceiling(
                b_theta=model.b_theta, b_drive=model.finger_damping, d=peg.handle_width, T=period
            )
        ),
    )


def derived_model(
    model: SimulationModel | None = None, *, loss_factor: float = COVER_LOSS_FACTOR
) -> SimulationModel:
    """``model`` with its contact constants replaced by the hardware-derived ones.

    The normal and tangential stiffnesses and dampings of :func:`derived_parameters`
    (``E A / h``, ``G A_eff / h``, ``eta sqrt(k m_f)``); every other field as in ``model``
    (default: the setup in force (:func:`tactstiff.setup.current`); the paper's contact
    constants are the older assumptions). Figure 5 and 6 at both are compared in notebook 04.

    Returns
    -------
    SimulationModel
    """
    from dataclasses import replace

    model = current().simulation if model is None else model
    c = derived_parameters(model=model, loss_factor=loss_factor)
    return replace(
        model,
        contact_stiffness=c.normal_stiffness,
        tangential_stiffness=c.tangential_stiffness,
        contact_damping=c.normal_damping,
        tangential_damping=c.tangential_damping,
    )

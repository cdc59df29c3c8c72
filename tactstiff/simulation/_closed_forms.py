"""Scalar closed forms for the compiled kernel, generated from the sympy derivations.

Do not edit: ``python -m tactstiff.simulation.generate`` writes this file from
:func:`tactstiff.grasp.derivation` (eq 4) and
:func:`tactstiff.tactile.sensor.kernel_derivation` (the Flamant kernel of Sec. 4.2).
"""

# ruff: noqa: E501

import math

from numba import njit

_jit = njit(cache=True, inline="always", error_model="numpy")


@_jit
def tip_forces(f_x: float, f_y: float, tau: float, f_z: float, x1: float, y1: float, x2: float, y2: float, cx: float, cy: float) -> tuple[float, float, float, float]:
    """eq 4: f_tip = G^T f_obj"""
    _t0 = x1 - x2
    _t1 = -_t0
    _t2 = y1 - y2
    _t3 = -_t2
    _t4 = f_z/math.sqrt(_t1**2 + _t3**2)
    _t5 = _t1*_t4
    _t6 = x1**2
    _t7 = x2**2
    _t8 = y1**2
    _t9 = y2**2
    _t10 = x1*x2
    _t11 = y1*y2
    _t12 = 1/(-2*_t10 - 2*_t11 + _t6 + _t7 + _t8 + _t9)
    _t13 = _t12*tau
    _t14 = (1/2)*y2
    _t15 = _t14*x1
    _t16 = (1/2)*x2*y1
    _t17 = _t14*x2 - 1/2*x1*y1
    _t18 = _t15 - _t16 + _t17 + cx*y1 - cx*y2
    _t19 = _t12*f_y
    _t20 = cy*y1
    _t21 = cy*y2
    _t22 = -_t10 - _t11
    _t23 = _t22 + (1/2)*_t6 + (1/2)*_t7
    _t24 = _t12*f_x
    _t25 = _t3*_t4
    _t26 = -_t15 + _t16 + _t17 + cy*x1 - cy*x2
    _t27 = cx*x1
    _t28 = cx*x2
    _t29 = _t22 + (1/2)*_t8 + (1/2)*_t9
    return (_t13*_t3 - _t18*_t19 + _t24*(_t20 - _t21 + _t23 + _t9) + _t5, _t0*_t13 + _t19*(_t27 - _t28 + _t29 + _t7) - _t24*_t26 + _t25, _t13*_t2 + _t18*_t19 + _t24*(-_t20 + _t21 + _t23 + _t8) - _t5, _t1*_t13 + _t19*(-_t27 + _t28 + _t29 + _t6) + _t24*_t26 - _t25,)


@_jit
def kernel_cdf(x: float, z: float) -> tuple[float]:
    """K(x) = int_-oo^x k du: the fraction of a unit line load left of x (Sec. 4.2)"""
    _t0 = x**2 + z**2
    return ((_t0*math.atan(x/z) + (1/2)*math.pi*_t0 + x*z)/(math.pi*_t0),)


@_jit
def kernel(u: float, z: float) -> tuple[float]:
    """k(u) = 2 z^3 / (pi (z^2 + u^2)^2): sigma_z per unit line load (Sec. 4.2)"""
    return (2*z**3/(math.pi*(u**2 + z**2)**2),)

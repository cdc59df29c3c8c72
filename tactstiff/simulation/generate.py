"""Write :mod:`._closed_forms`: the scalar closed forms the compiled kernel calls.

The compiled servo loop (:mod:`.kernel`) evaluates eq 4 (the tip forces from the commanded
object wrench, :func:`tactstiff.grasp.tip_forces`) and the Flamant kernel's CDF of the tactile
forward model (:func:`tactstiff.tactile.sensor.kernel_derivation`) once per trial and servo
tick. numba compiles plain scalar functions, so the same sympy expressions are printed here as
Python source (:func:`tactstiff.codegen.scalar_source`) into a module numba can cache. The
module is committed; ``python -m tactstiff.simulation.generate`` rewrites it and
``tests/test_simulation_kernel.py`` fails if it differs from the derivations.
"""

from __future__ import annotations

import sys
from pathlib import Path

from .. import codegen, grasp
from ..io import atomic_write_text
from ..tactile import sensor

TARGET = Path(__file__).with_name("_closed_forms.py")
"""The generated module."""

_HEADER = '''"""Scalar closed forms for the compiled kernel, generated from the sympy derivations.

Do not edit: ``python -m tactstiff.simulation.generate`` writes this file from
:func:`tactstiff.grasp.derivation` (eq 4) and
:func:`tactstiff.tactile.sensor.kernel_derivation` (the Flamant kernel of Sec. 4.2).
"""

# ruff: noqa: E501

import math

from numba import njit

_jit = njit(cache=True, inline="always", error_model="numpy")
'''


def source() -> str:
    """The text of :data:`TARGET` as the derivations give it today."""
    dv = sensor.kernel_derivation()
    parts = [
        grasp.tip_forces_source("tip_forces"),
        codegen.scalar_source(
            "kernel_cdf",
            [dv.kernel_cdf],
            {"x": dv.x, "z": dv.z},
            "K(x) = int_-oo^x k du: the fraction of a unit line load left of x (Sec. 4.2)",
        ),
        codegen.scalar_source(
            "kernel",
            [dv.kernel],
            {"u": dv.u, "z": dv.z},
            "k(u) = 2 z^3 / (pi (z^2 + u^2)^2): sigma_z per unit line load (Sec. 4.2)",
        ),
    ]
    return _HEADER + "".join(f"\n\n@_jit\n{p}" for p in parts)


def main() -> int:
    """Rewrite :data:`TARGET`; print whether it changed."""
    text = source()
    changed = not TARGET.exists() or TARGET.read_text() != text
    if changed:
        atomic_write_text(TARGET, text)
    print(f"{TARGET.name}: {'rewritten' if changed else 'up to date'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

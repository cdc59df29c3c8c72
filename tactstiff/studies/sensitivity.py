"""Sec. 5 study: how much the headline numbers depend on the parameters the paper does not give.

:func:`sensitivity_study` runs :func:`tactstiff.sensitivity.sensitivity`: Morris screening of
every headline (:data:`tactstiff.sensitivity.HEADLINES`) over the box of assumed parameters
(:data:`tactstiff.params.ASSUMED` with ``sensitivity=True``), then first-order and total Sobol
indices over the parameters that matter, with each headline's nominal value and its range
over the box.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, TextIO

import numpy as np

from ..sensitivity import HEADLINE_LABELS, SensitivityResult, box_fractions

if TYPE_CHECKING:
    import os

    from ..plots.style import Figure

STICK_SPRING = "SIMULATION.tangential_stiffness"
"""The parameter expected to carry ``kmax_b_200``: the stick spring of the tip-handle
friction, which sets how far scheme (b)'s small-displacement model is off between frames."""


def _fmt(x: float) -> str:
    """A headline value to 3 significant digits (NaN as ``nan``)."""
    return "nan" if not math.isfinite(x) else f"{x:.3g}"


@dataclass(frozen=True)
class SensitivityStudy:
    """Sec. 5: the headlines' sensitivity to the assumed parameters (Morris, then Sobol).

    Attributes
    ----------
    result : tactstiff.sensitivity.SensitivityResult
        Nominal values, ranges over the box, Morris and Sobol indices.
    parameters : dict
        The JSON sidecar: the box, the designs, seeds, timings and notes.
    """

    stem: ClassVar[str] = "sec5_sensitivity"

    result: SensitivityResult
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (headline, box parameter): the headline's nominal value, range and 5-95 %
        band over the box, the parameter's Morris ``mu_star`` (with its interval) and
        ``sigma``, and its Sobol ``S1`` and ``ST`` with their 95 % half-widths (NaN where the
        parameter was not in the Sobol set)."""
        res = self.result
        morris, sobol = res.morris, res.sobol
        cols: dict[str, list] = {
            k: []
            for k in (
                "headline",
                "unit",
                "parameter",
                "parameter_unit",
                "parameter_low",
                "parameter_high",
                "nominal",
                "range_low",
                "range_high",
                "p05",
                "p95",
                "mu_star",
                "mu_star_conf",
                "sigma",
                "s1",
                "s1_conf",
                "st",
                "st_conf",
            )
        }
        for h, name in enumerate(res.headlines):
            for p, param in enumerate(res.box):
                cols["headline"].append(name)
                cols["unit"].append(res.units[h])
                cols["parameter"].append(param)
                cols["parameter_unit"].append(res.box_units[p])
                cols["parameter_low"].append(float(res.bounds[p, 0]))
                cols["parameter_high"].append(float(res.bounds[p, 1]))
                cols["nominal"].append(float(res.nominal[h]))
                cols["range_low"].append(float(res.range_low[h]))
                cols["range_high"].append(float(res.range_high[h]))
                cols["p05"].append(float(res.p05[h]))
                cols["p95"].append(float(res.p95[h]))
                m = morris.parameters.index(param) if param in morris.parameters else None
                for k, arr in (
                    ("mu_star", morris.mu_star),
                    ("mu_star_conf", morris.mu_star_conf),
                    ("sigma", morris.sigma),
                ):
                    cols[k].append(math.nan if m is None else float(arr[h, m]))
                s = sobol.parameters.index(param) if param in sobol.parameters else None
                for k, arr in (
                    ("s1", sobol.s1),
                    ("s1_conf", sobol.s1_conf),
                    ("st", sobol.st),
                    ("st_conf", sobol.st_conf),
                ):
                    cols[k].append(math.nan if s is None else float(arr[h, s]))
        return {k: np.array(v) for k, v in cols.items()}

    def plot(self, ax=None) -> Figure:
        """Draw the tornado figure (:func:`tactstiff.plots.sensitivity.plot_sensitivity`)."""
        from ..plots.sensitivity import plot_sensitivity

        return plot_sensitivity(self.result, ax)

    def summary_lines(self) -> list[str]:
        """What a command line prints: the designs; per headline its nominal value, its range
        over the box and the Sobol parameters by total index (``S1 = x ± c, ST = y ± c``); and
        which parameter carries ``kmax_b_200``.

        Returns
        -------
        list of str
        """
        res = self.result
        morris, sobol = res.morris, res.sobol
        lines = [
            f"Sec. 5 headlines over {len(res.box)} assumed parameters: Morris r = {morris.r} "
            f"({morris.y.shape[0]} points), Sobol N = {sobol.n} over {len(sobol.parameters)} "
            f"({sobol.y.shape[0]} points); {res.failed_points} of {res.points} points "
            "with a failed headline (dropped per headline)",
            "Sobol set: " + ", ".join(sobol.parameters),
        ]
        for h, name in enumerate(res.headlines):
            unit = "" if res.units[h] == "1" else f" {res.units[h]}"
            lines.append(
                f"{name} ({HEADLINE_LABELS[name]}): nominal {_fmt(res.nominal[h])}{unit}, "
                f"range over the box {_fmt(res.range_low[h])} to {_fmt(res.range_high[h])}"
                f"{unit} (5-95 %: {_fmt(res.p05[h])} to {_fmt(res.p95[h])})"
            )
            st = sobol.st[h]
            if not np.isfinite(st).any():
                lines.append("    constant over the Sobol set (indices undefined)")
                continue
            for q in np.argsort(-np.where(np.isfinite(st), st, -np.inf), kind="stable"):
                lines.append(
                    f"    {sobol.parameters[q]}: S1 = {sobol.s1[h, q]:.2f} ± "
                    f"{sobol.s1_conf[h, q]:.2f}, ST = {st[q]:.2f} ± {sobol.st_conf[h, q]:.2f}"
                )
        lines.append(self._stick_spring_line())
        fractions = self.parameters.get("box_fractions", {})
        if fractions:
            lines.append(
                "over the box, how often the paper's statements hold: "
                + "; ".join(
                    f"{k} {v['fraction']:.0%} of {v['points']}" for k, v in fractions.items()
                )
            )
        lines.extend(f"note: {n}" for n in res.notes)
        return lines

    def _stick_spring_line(self) -> str:
        """Which parameter has the largest total index of ``kmax_b_200``."""
        res = self.result
        sobol, morris = res.sobol, res.morris
        h = res.headlines.index("kmax_b_200")
        st = sobol.st[h]
        if not np.isfinite(st).any():
            return "kmax_b_200: no finite total index"
        q = int(np.nanargmax(st))
        top = sobol.parameters[q]
        if top == STICK_SPRING:
            return (
                f"kmax_b_200: largest total index {top} (ST = {st[q]:.2f}), the stick spring, "
                "as expected"
            )
        if STICK_SPRING in sobol.parameters:
            k = sobol.parameters.index(STICK_SPRING)
            why = f"{STICK_SPRING} has ST = {st[k]:.2f} ± {sobol.st_conf[h, k]:.2f}"
        else:
            why = f"{STICK_SPRING} is not in the Sobol set"
        m = morris.parameters
        if STICK_SPRING in m and top in m:
            why += (
                f"; Morris mu* {morris.mu_star[h, m.index(top)]:.3g} ({top}) vs "
                f"{morris.mu_star[h, m.index(STICK_SPRING)]:.3g} N m/rad ({STICK_SPRING})"
            )
        return (
            f"kmax_b_200: largest total index {top} (ST = {st[q]:.2f} ± "
            f"{sobol.st_conf[h, q]:.2f}), not the stick spring: {why}"
        )


def sensitivity_study(
    r: int = 8,
    n: int = 32,
    *,
    sobol_parameters: Sequence[str] | None = None,
    top: int = 4,
    max_parameters: int = 5,
    cache_dir: str | os.PathLike | None = None,
    scheduler: str | None = "inline",
    workers: int = 2,
    progress: bool = True,
    stream: TextIO | None = None,
) -> SensitivityStudy:
    """Sec. 5: Morris screening over the box, then Sobol indices over the parameters that matter.

    :func:`tactstiff.sensitivity.sensitivity` at ``r`` trajectories and ``n`` base samples:
    at the defaults 120 + 224 points, about 1 s each inline (measured): some 6 minutes
    inline, seconds from a warm ``cache_dir``.

    Parameters
    ----------
    r : int
        Morris trajectories.
    n : int
        Sobol base samples (a power of 2).
    sobol_parameters : sequence of str, optional
        The Sobol parameters (default chosen from the screening:
        :func:`tactstiff.sensitivity.important_parameters`).
    top, max_parameters : int
        Parameters per headline and most parameters of the default Sobol set.
    cache_dir : path, optional
        Cache of the sweeps (resumable).
    scheduler : str, optional
        ``"inline"`` (default), None for a local Dask cluster, or a scheduler's address.
    workers : int
        Workers of a local cluster.
    progress : bool
        Progress lines of the sweeps.
    stream : text file, optional
        Where the progress goes (default ``sys.stderr``).

    Returns
    -------
    SensitivityStudy
    """
    from .. import sensitivity as sens

    res = sens.sensitivity(
        r,
        n,
        sobol_parameters=sobol_parameters,
        top=top,
        max_parameters=max_parameters,
        cache_dir=cache_dir,
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        stream=stream,
    )
    parameters = {
        "box": {
            name: {
                "low": float(res.bounds[p, 0]),
                "high": float(res.bounds[p, 1]),
                "nominal": float(res.box_nominal[p]),
                "unit": res.box_units[p],
            }
            for p, name in enumerate(res.box)
        },
        "headlines": dict(zip(res.headlines, res.units, strict=True)),
        "morris": {
            "r": res.morris.r,
            "num_levels": res.morris.num_levels,
            "seed": res.morris.seed,
            "points": int(res.morris.y.shape[0]),
            "failed_points": res.morris.failed_points,
            "used_trajectories": dict(
                zip(res.headlines, res.morris.used_trajectories.tolist(), strict=True)
            ),
            "elapsed_s": res.morris.elapsed_s,
        },
        "sobol": {
            "parameters": list(res.sobol.parameters),
            "n": res.sobol.n,
            "seed": res.sobol.seed,
            "calc_second_order": False,
            "points": int(res.sobol.y.shape[0]),
            "failed_points": res.sobol.failed_points,
            "used_samples": dict(zip(res.headlines, res.sobol.used_samples.tolist(), strict=True)),
            "elapsed_s": res.sobol.elapsed_s,
            "selection": {"top": int(top), "max_parameters": int(max_parameters)}
            if sobol_parameters is None
            else "given",
        },
        "conf_level": sens.CONF_LEVEL,
        "analysis_seed": sens.ANALYSIS_SEED,
        "insertion": {
            "trials": sens.INSERTION_TRIALS,
            "seed": sens.INSERTION_SEED,
            "touch_seed": sens.TOUCH_SEED,
        },
        "rates_hz": list(sens.RATES_HZ),
        "sweep_key": sens.SWEEP_KEY,
        "notes": list(res.notes),
    }
    parameters["box_fractions"] = box_fractions(res)
    return SensitivityStudy(result=res, parameters=parameters)

"""The Secs 2-3 commands: ``limit`` (the friction-limited orientation, eqs 1-2) and
``stiffness-error`` (the stiffness error matrix of a tilted grasp, Sec. 3.2, eq 11).
"""

from __future__ import annotations

from .arguments import (
    LENGTH,
    UNITS,
    add_units,
    configured_geometry,
    integer,
    number,
    source_text,
)


def _cmd_limit(args) -> str:
    from ..friction import limiting_orientation

    g = configured_geometry(args, ("mu", "width", "tip_radius"))
    (mu, _), (width, _), (tip, _) = g["mu"], g["width"], g["tip_radius"]
    xi = limiting_orientation(mu, width, tip)
    return (
        f"limiting orientation xi_max = {xi:.2f} deg  "
        f"(mu = {mu:.4g}, d = {width:.4g} {args.units}, "
        f"r_f = {tip:.4g} {args.units}; eqs 1-2{source_text(g)})"
    )


# Sec. 3 commands


def _cmd_stiffness_error(args) -> str:
    import numpy as np

    from ..setup import current
    from ..stiffness import in_length_unit, stiffness_error

    unit = UNITS[args.units]
    finger = current().hand.finger_type if args.finger is None else args.finger
    g = configured_geometry(args, ("tip_radius", "width"))
    tip, d = g["tip_radius"][0], g["width"][0]
    E = stiffness_error(
        args.tilt,
        tip * unit,
        d * unit,
        assumed_tilt_deg=args.assumed_tilt,
        finger=finger,
        convention=args.convention,
    )
    shown = np.round(in_length_unit(E, unit), args.decimals) + 0.0  # + 0.0: no "-0.000"
    cells = [[f"{x:.{args.decimals}f}" for x in r] for r in shown]
    width = max(len(c) for r in cells for c in r) + 2  # columns stay aligned for wide numbers
    names = ["f_x", "f_y", "tau", "f_z"]
    head = " " * 6 + "".join(f"{c:>{width}s}" for c in ["x", "y", "theta", "1"])
    rows = [
        f"{n:<6s}" + "".join(f"{c:>{width}s}" for c in r) for n, r in zip(names, cells, strict=True)
    ]
    u = args.units
    return "\n".join(
        [
            f"stiffness error matrix E, K_act = E K_obj (Sec. 3.2, eq 11): {finger} finger, "
            f"{args.convention} convention",
            f"actual tilt {args.tilt:g} deg, assumed {args.assumed_tilt:g} deg; r_f = "
            f"{tip:.4g} {u}, d = {d:.4g} {u}; CC midway between the contacts"
            f"{source_text(g)}",
            head,
            *rows,
            f"units: row tau, columns x, y, 1 in {u} (torque per force); "
            f"column theta, rows f_x, f_y, f_z in 1/{u} (force per torque); the rest "
            "dimensionless",
            *([] if u == "mm" else [_in_mm(E)]),
        ]
    )


def _in_mm(E) -> str:
    mm = UNITS["mm"]
    tau = ", ".join(f"{c} {E[2, j] / mm + 0.0:.4g}" for j, c in ((0, "x"), (1, "y"), (3, "1")))
    rows = ((0, "f_x"), (1, "f_y"), (3, "f_z"))
    col = ", ".join(f"{r} {E[i, 2] * mm + 0.0:.4g}" for i, r in rows)
    return f"in mm: row tau: {tau} mm; column theta: {col} 1/mm"


def add_parsers(sub) -> None:
    """Add ``limit`` and ``stiffness-error`` to ``sub`` (the subparsers of the CLI)."""
    p = sub.add_parser("limit", help="friction-limited object orientation (Sec. 2, eqs 1-2)")
    p.add_argument(
        "--mu",
        type=number(0.0, 1e3),
        help="friction coefficient (>= 0; default the configured hand's)",
    )
    p.add_argument(
        "--width",
        type=LENGTH,
        help="object width d between the flat faces (default the configured object's)",
    )
    p.add_argument(
        "--tip-radius",
        type=number(0.0, 1e6),
        help="fingertip radius r_f (default the configured hand's contact radius)",
    )
    add_units(p)
    p.set_defaults(
        func=_cmd_limit,
        api_flags={
            "mu": "--mu",
            "width": "--width",
            "tip_radius / width": "--tip-radius / --width",
            "tip_radius": "--tip-radius",
        },
    )

    # Sec. 3 subparsers
    p = sub.add_parser(
        "stiffness-error", help="stiffness error matrix E for a tilted grasp (Sec. 3.2, eq 11)"
    )
    p.add_argument(
        "--tilt",
        type=number(-45.0, 45.0, unit="deg"),
        required=True,
        help="actual tilt xi, degrees",
    )
    p.add_argument(
        "--tip-radius",
        type=LENGTH,
        help="fingertip radius r_f (default the configured hand's contact radius)",
    )
    p.add_argument("--width", type=LENGTH, help="object width d (default the configured object's)")
    p.add_argument(
        "--assumed-tilt",
        type=number(-45.0, 45.0, unit="deg"),
        default=0.0,
        help="tilt the controller assumes, degrees (default 0: no tactile sensing)",
    )
    p.add_argument(
        "--convention",
        choices=["rigid", "paper"],
        default="rigid",
        help="rigid object geometry (default) or the paper's printed convention",
    )
    p.add_argument(
        "--finger",
        choices=["parallel", "serial"],
        default=None,
        help="parallel-linkage finger (Sec. 4.1) or serial 2R finger (default: the "
        "configuration's [hand] finger_type, the paper's parallel)",
    )
    p.add_argument(
        "--decimals", type=integer(0, 12), default=3, help="decimals printed (default 3)"
    )
    add_units(p)
    p.set_defaults(
        func=_cmd_stiffness_error,
        api_flags={
            "tilt_deg": "--tilt",
            "assumed_tilt_deg": "--assumed-tilt",
            "tip_radius and width": "--tip-radius and --width",
            "tip_radius": "--tip-radius",
            "width": "--width",
            "convention": "--convention",
            "finger": "--finger",
            "metres_per_unit": "--units",
        },
    )

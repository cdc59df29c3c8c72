"""Beyond the paper: ``grasp3d``, N fingers around a cylinder in 3D (force closure, the
friction-limited tilt about every axis, and the stiffness error E of an orientation error)."""

from __future__ import annotations

from .arguments import LENGTH, UNITS, add_units, configured_geometry, integer, number, source_text


def _cmd_grasp3d(args) -> str:
    import numpy as np

    from ..studies.multifinger import ring_grasp

    unit = UNITS[args.units]
    g = configured_geometry(args, ("mu", "tip_radius"))
    (mu, _), (tip, _) = g["mu"], g["tip_radius"]
    r = ring_grasp(args.fingers, args.cylinder_radius * unit, tip * unit, mu, args.error)
    worst_az, worst = r.worst
    best_az, best = r.best
    u = args.units
    head = (
        f"{r.fingers} rounded tips (r_f = {tip:.4g} {u}) around a cylinder of radius "
        f"{args.cylinder_radius:.4g} {u}, mu = {mu:.4g}, point contacts{source_text(g)}:"
    )
    names = ["f_x", "f_y", "f_z", "tau_x", "tau_y", "tau_z"]
    shown = np.round(r.E, 4) + 0.0
    rows = [
        f"    {n:<6s}" + "".join(f"{x:>9.4f}" for x in row)
        for n, row in zip(names, shown, strict=True)
    ]
    off = np.abs(r.E - np.eye(6))
    i, j = np.unravel_index(int(np.argmax(off)), off.shape)
    return "\n".join(
        [
            head,
            f"  force closure: yes ({r.closure.reason})",
            "  friction-limited tilt (Sec. 2 in 3D): free about the cylinder's axis; "
            f"{worst.low:.2f}-{worst.high:.2f} deg about the worst axis ({worst_az:g} deg from "
            f"finger 1), {best.low:.2f}-{best.high:.2f} deg about the best ({best_az:g} deg)",
            f"  stiffness error E at a {r.error_deg:g} deg orientation error about the worst axis "
            "(eq 11 in 3D, translating tips, SI; row: the wrench applied, column: the one "
            "commanded):",
            "    " + " " * 6 + "".join(f"{n:>9s}" for n in names),
            *rows,
            f"  most corrupted: E[{names[i]}, {names[j]}] = {r.E[i, j]:+.4f} "
            f"(identity {1.0 if i == j else 0.0:g})",
        ]
    )


def add_parsers(sub) -> None:
    """The ``grasp3d`` subcommand."""
    p = sub.add_parser(
        "grasp3d",
        help="N fingers around a cylinder in 3D: force closure, tilt limits, stiffness error",
    )
    p.add_argument("--fingers", type=integer(2, 12), default=3, help="fingers (default 3)")
    p.add_argument(
        "--cylinder-radius", type=LENGTH, default=10.0, help="object radius (default 10 mm)"
    )
    p.add_argument(
        "--tip-radius",
        type=LENGTH,
        help="fingertip radius r_f (default the configured hand's contact radius)",
    )
    p.add_argument(
        "--mu", type=number(0.0, 10.0, open_low=True), help="friction (default the configured)"
    )
    p.add_argument(
        "--error",
        type=number(-45.0, 45.0, open_low=True, open_high=True, unit="deg"),
        default=5.0,
        help="orientation error of the estimated contacts for E, degrees (default 5)",
    )
    add_units(p)
    p.set_defaults(
        func=_cmd_grasp3d,
        api_flags={
            "fingers": "--fingers",
            "mu": "--mu",
            "error_deg": "--error",
            "cylinder_radius": "--cylinder-radius",
            "tip_radius": "--tip-radius",
        },
    )

"""The Sec. 4.2 commands: ``locate`` (the contact from one rendered frame or a recording)
and ``touch-error`` (the tilt error of the orientation from touch, Secs 3.3 and 4.2).
"""

from __future__ import annotations

from .arguments import SEED, UsageError, integer, number


def _cmd_locate(args) -> str:
    from ..tactile import locate, render_frame

    scheme_given, seed_given = args.scheme is not None, args.seed is not None
    args.scheme = "thresholded_centroid" if args.scheme is None else args.scheme
    args.seed = 0 if args.seed is None else args.seed
    single = ("--arc", "--axial", "--force")
    values = (args.arc, args.axial, args.force)
    given = [f for f, x in zip(single, values, strict=True) if x is not None]
    recording = [
        f
        for f, x in (
            ("--timestamps", args.timestamps),
            ("--calibration", args.calibration),
            ("--out", args.out),
        )
        if x is not None
    ]
    if args.write_example is not None:
        if given or recording or args.frames is not None:
            raise UsageError("--write-example takes no other input flags")
        unused = [
            f
            for f, used in (
                ("--no-noise", args.no_noise),
                ("--threshold", args.threshold is not None),
                ("--scheme", scheme_given),
            )
            if used
        ]
        if unused:
            raise UsageError(
                f"{unused[0]} does not apply to --write-example (the example is rendered with "
                "the sensor's read-out noise; only --seed sets it)"
            )
        from ..recordings import write_example

        return (
            f"wrote an example recording into {write_example(args.write_example, seed=args.seed)}"
        )
    if args.frames is not None:
        if given:
            raise UsageError(f"{given[0]} describes one rendered frame; not with --frames")
        for flag, used in (("--no-noise", args.no_noise), ("--seed", seed_given)):
            if used:
                raise UsageError(
                    f"{flag} sets the rendered frame's noise; a recording (--frames) has its own"
                )
        return _locate_recording(args)
    if recording:
        raise UsageError(f"{recording[0]} applies to --frames FILE")
    if len(given) < 3:
        missing = ", ".join(f for f in single if f not in given)
        raise UsageError(f"the following arguments are required: {missing} (or --frames FILE)")
    frame = render_frame(args.arc, args.axial, args.force, noise=not args.no_noise, rng=args.seed)
    if args.threshold is not None and args.scheme != "thresholded_centroid":
        raise UsageError(f"--threshold applies to --scheme thresholded_centroid, not {args.scheme}")
    kwargs = {"threshold": args.threshold} if args.scheme == "thresholded_centroid" else {}
    est = locate(frame, args.scheme, **kwargs)
    if not est.found:
        return f"no contact found ({args.scheme}; total force {est.force_n:.3f} N)"
    return (
        f"{args.scheme}: arc {est.arc_mm:.3f} mm, axial {est.axial_mm:.3f} mm, "
        f"contact angle {est.angle_deg:.2f} deg, force {est.force_n:.3f} N  "
        f"(error arc {est.arc_mm - args.arc:+.3f} mm, axial {est.axial_mm - args.axial:+.3f} mm;"
        f" {'noiseless' if args.no_noise else f'noise seed {args.seed}'}; Sec. 4.2)"
    )


def _locate_recording(args) -> str:
    from ..recordings import locate_file

    if args.threshold is not None and args.scheme != "thresholded_centroid":
        raise UsageError(f"--threshold applies to --scheme thresholded_centroid, not {args.scheme}")
    est = locate_file(
        args.frames,
        args.out,
        scheme=args.scheme,
        threshold=args.threshold,
        timestamps_path=args.timestamps,
        calibration_path=args.calibration,
    )
    where = f"\nwrote the estimates into {args.out}" if args.out is not None else ""
    return est.summary() + where


def _cmd_touch_error(args) -> str:
    from ..tactile import TILT_HALF_RANGE_DEG, orientation_error_from_touch

    err = orientation_error_from_touch(args.scheme, not args.no_noise, args.n, args.seed)
    return (
        f"tilt error from touch ({args.scheme}, {args.n} grasps, tilt +-{TILT_HALF_RANGE_DEG:.3g}"
        " deg, the hand's friction bound): "
        f"RMS {err.rms_deg:.3f} deg, worst {err.worst_deg:.3f} deg, mean {err.mean_deg:+.3f} deg"
        f" (Sec. 3.3, 4.2)"
    )


def add_parsers(sub) -> None:
    """Add ``locate`` and ``touch-error`` to ``sub`` (the subparsers of the CLI)."""
    # Sec. 4.2 subparsers
    from ..tactile import SCHEMES

    p = sub.add_parser(
        "locate",
        help="locate the contact: one rendered frame (Sec. 4.2), or a recording (--frames)",
    )
    p.add_argument(
        "--arc",
        type=number(-50.0, 50.0, unit="mm"),
        help="contact arc on the sensing layer, mm from the array centre",
    )
    p.add_argument("--axial", type=number(-50.0, 50.0, unit="mm"), help="axial position, mm")
    p.add_argument("--force", type=number(0.0, 100.0, unit="N"), help="normal force, N")
    p.add_argument(
        "--frames",
        metavar="FILE",
        help="a recording: .npy of shape (N, rows, cols) or a CSV (time_s, e_<row>_<col> ...)",
    )
    p.add_argument("--timestamps", metavar="FILE", help="with --frames: times, s (.npy or CSV)")
    p.add_argument(
        "--calibration",
        metavar="FILE",
        help="with --frames: raw ADC counts, with this two-load calibration (.npz)",
    )
    p.add_argument(
        "--out", metavar="FILE", help="with --frames: write the estimates CSV (and .json)"
    )
    p.add_argument(
        "--write-example",
        metavar="FILE",
        help="write an example recording from the package's sensor model (.npy or .csv)",
    )
    p.add_argument(
        "--scheme",
        choices=SCHEMES,
        default=None,
        help="localisation scheme (Sec. 4.2; default the paper's thresholded centroid)",
    )
    p.add_argument(
        "--threshold",
        type=number(0.0, 1.0, open_high=True),
        default=None,
        help="thresholded centroid: fraction of the peak (default the configured sensor's)",
    )
    p.add_argument(
        "--seed",
        type=SEED,
        default=None,
        help="read-out noise seed of the rendered frame or the example (default 0)",
    )
    p.add_argument("--no-noise", action="store_true", help="ideal frame (no read-out chain)")
    p.set_defaults(
        func=_cmd_locate,
        api_flags={
            "arc_mm": "--arc",
            "axial_mm": "--axial",
            "force_n": "--force",
            "force": "--force",
            "threshold": "--threshold",
            "scheme": "--scheme",
            "rng": "--seed",
        },
    )

    p = sub.add_parser("touch-error", help="tilt error of orientation from touch (Sec. 3.3)")
    p.add_argument(
        "--scheme",
        choices=SCHEMES,
        default="thresholded_centroid",
        help="localisation scheme (Sec. 4.2; default the paper's thresholded centroid)",
    )
    p.add_argument(
        "--n",
        type=integer(1, 10**6, "memory"),
        default=4000,
        help="simulated grasps (default 4000)",
    )
    p.add_argument("--seed", type=SEED, default=0, help="random seed (default 0)")
    p.add_argument("--no-noise", action="store_true", help="ideal frames")
    p.set_defaults(
        func=_cmd_touch_error, api_flags={"scheme": "--scheme", "n": "--n", "seed": "--seed"}
    )

"""Command-line interface: ``python -m tactstiff <command> --help``.

Each command parses its options, calls one package function and prints the answer. Invalid
input prints a single ``error: ...`` line to stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import math
import sys

from .setup import current, reference_name

UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "in": 25.4e-3}
"""Length units accepted by ``--units`` (value: metres per unit)."""


def _number(
    low: float | None,
    high: float | None,
    *,
    open_low: bool = False,
    open_high: bool = False,
    unit: str = "",
):
    """An argparse type: a finite real number in a range, refused with the range as typed."""
    lo_b, hi_b = "(" if open_low else "[", ")" if open_high else "]"
    u = f" {unit}" if unit else ""
    lo_s = "-inf" if low is None else f"{low:g}"
    hi_s = "inf" if high is None else f"{high:g}"
    where = f"must be a finite number in {lo_b}{lo_s}, {hi_s}{hi_b}{u}"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{where} (got {text!r})") from None
        bad = not math.isfinite(value)
        if low is not None:
            bad |= value <= low if open_low else value < low
        if high is not None:
            bad |= value >= high if open_high else value > high
        if bad:
            raise argparse.ArgumentTypeError(f"{where} (got {text})")
        return value

    return parse


def _integer(low: int, high: int, what: str = ""):
    """An argparse type: an integer in ``[low, high]``."""
    reason = f" ({what})" if what else ""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{low}, {high}]{reason} (got {text!r})"
            ) from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{low}, {high}]{reason} (got {text})"
            )
        return value

    return parse


# A length in any of UNITS: 1e-9 of the smallest unit (mm) is the package's 1e-12 m floor.
_LENGTH = _number(1e-9, 1e6, unit="in --units")
_SEED = _integer(0, 2**63 - 1, "a numpy seed")


class UsageError(Exception):
    """Raised instead of argparse's multi-line usage exit."""


class _Parser(argparse.ArgumentParser):
    """Errors as one line (exit 2), and no abbreviated flags: ``--conf`` is refused, never
    read as ``--config`` by argparse while the configuration step did not see it."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _add_units(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--units",
        choices=sorted(UNITS),
        default="mm",
        help="length unit of the options (default mm)",
    )


def _configured_geometry(args, names: tuple[str, ...]) -> dict[str, tuple[float, str]]:
    """Each of ``names`` ("mu", "width", "tip_radius") as given on the command line, or the
    configured hand's (in ``args.units``): ``{name: (value, "given" | "configured")}``."""
    from . import friction
    from .setup import current

    unit = UNITS[args.units]
    configured = {
        "mu": lambda: float(friction.configured_friction()),
        "width": lambda: current().peg.handle_width / unit,
        "tip_radius": lambda: current().fingertip.contact_radius / unit,
    }
    out = {}
    for name in names:
        given = getattr(args, name)
        out[name] = (given, "given") if given is not None else (configured[name](), "configured")
    return out


def _source_text(values: dict[str, tuple[float, str]]) -> str:

    configured = [n for n, (_, how) in values.items() if how == "configured"]
    if not configured:
        return ""
    where = "the paper's hand" if current().configuration.is_paper else current().configuration.name
    flags = ", ".join("--" + n.replace("_", "-") for n in configured)
    return f"; {flags} from {where}"


def _cmd_limit(args) -> str:
    from .friction import limiting_orientation

    g = _configured_geometry(args, ("mu", "width", "tip_radius"))
    (mu, _), (width, _), (tip, _) = g["mu"], g["width"], g["tip_radius"]
    xi = limiting_orientation(mu, width, tip)
    return (
        f"limiting orientation xi_max = {xi:.2f} deg  "
        f"(mu = {mu:.4g}, d = {width:.4g} {args.units}, "
        f"r_f = {tip:.4g} {args.units}; eqs 1-2{_source_text(g)})"
    )


def _cmd_figures(args) -> str:
    from pathlib import Path

    from . import pipeline

    dirs = {}
    if args.out is not None:
        if args.out.strip() == "":
            raise UsageError("--out '': an empty path (give the folder to write into)")
        out = Path(args.out)
        dirs = {"figures_dir": out / "figures", "data_dir": out / "data"}
        try:  # before any computing: a bad folder is refused in a second, not after minutes
            pipeline.check_destinations(**dirs, paper=current().configuration.is_paper)
        except ValueError as exc:
            raise UsageError(f"--out {args.out}: {exc}") from None
    elif not current().configuration.is_paper:
        raise UsageError(
            f"--config {args.config} needs --out DIR: figures/ and data/ hold the paper's set"
        )
    try:
        done = pipeline.run(args.only, progress=not args.quiet, jobs=args.jobs, **dirs)
    except ValueError as exc:
        raise ValueError(f"--only: {exc}") from None
    where = f" into {args.out}" if args.out is not None else ""
    message = f"wrote {len(done)} outputs{where}: {', '.join(done)}"
    if args.only is None and args.out is None:
        pipeline.write_readme_table()
        message += "; README claims table refreshed"
    elif args.only is None:
        table = pipeline.write_claims_table(Path(args.out) / "claims.md")
        message += f"; claims for this configuration in {table}"
    return message


def _cmd_sensitivity(args) -> str:
    from . import pipeline

    if args.write and not current().configuration.is_paper:
        raise UsageError("--write writes the paper's figures/ and data/: drop --config")
    kwargs = {"r": args.r, "n": args.n, "progress": not args.quiet}
    if args.sobol:
        kwargs["sobol_parameters"] = args.sobol
    if args.no_cache:
        kwargs["cache_dir"] = None
    kwargs["scheduler"] = None if args.workers > 0 else "inline"
    if args.workers > 0:
        kwargs["workers"] = args.workers
    try:
        result = pipeline.sensitivity(**kwargs)
    except ValueError as exc:
        message = str(exc).replace("sobol_parameters", "--sobol").replace("r must", "--r must")
        raise ValueError(message.replace("n must", "--n must")) from None
    lines = result.summary_lines()
    if args.write:
        paths = pipeline.write_result(result)
        lines.append("wrote " + ", ".join(str(p.relative_to(pipeline.ROOT)) for p in paths))
    return "\n".join(lines)


def _cmd_design_robustness(args) -> str:
    from . import pipeline
    from .studies.design_robustness import design_robustness

    if args.write and not current().configuration.is_paper:
        raise UsageError("--write writes the paper's figures/ and data/: drop --config")
    result = design_robustness(workers=args.workers, progress=not args.quiet)
    nominal, low, high = result.answer_range()
    lines = [
        f"smallest square array over 16 mm meeting P(inserted) >= {result.target:g} from touch "
        "alone (lower 95 % bound), per setting:"
    ]
    for (knob, setting), n in zip(result.settings, result.smallest(), strict=True):
        answer = "none of " + ", ".join(map(str, result.sizes)) if n is None else f"{n} x {n}"
        lines.append(f"  {knob:22s} {setting:40s} {answer}")
    span = "beyond " + str(max(result.sizes)) if high is None else f"{high} x {high}"
    lines.append(f"nominal {nominal} x {nominal}; over the knobs {low} x {low} to {span}")
    if args.write:
        paths = pipeline.write_result(result)
        lines.append("wrote " + ", ".join(str(p.relative_to(pipeline.ROOT)) for p in paths))
    return "\n".join(lines)


class DataMismatch(Exception):
    """The regenerated data lie outside the reproducibility tolerances (exit status 1)."""


def _cmd_check_data(args) -> str:
    import tempfile
    from pathlib import Path

    from . import io, pipeline, reproducibility

    if not current().configuration.is_paper:
        raise UsageError("check-data compares the paper's committed set: drop --config")
    on_demand = [n for n, o in pipeline.OUTPUTS.items() if o.on_demand]
    if args.regenerated is not None:
        fresh = Path(args.regenerated)
        if not fresh.is_dir():
            raise UsageError(f"--regenerated {args.regenerated}: no such folder")
        report = reproducibility.compare_data(io.DATA_DIR, fresh, skip=on_demand)
    else:
        with tempfile.TemporaryDirectory(prefix="tactstiff-check-data-") as tmp:
            out = Path(tmp)
            pipeline.run(
                figures_dir=out / "figures",
                data_dir=out / "data",
                progress=not args.quiet,
                jobs=args.jobs,
            )
            report = reproducibility.compare_data(io.DATA_DIR, out / "data", skip=on_demand)
    extra = [
        check(io.DATA_DIR)
        for check in (reproducibility.check_sensitivity, reproducibility.check_design_robustness)
    ]
    report = reproducibility.DataCheck((*report.files, *(e for e in extra if e is not None)))
    text = "\n".join(report.lines())
    if not report.ok:
        raise DataMismatch(text)
    return text


def _hz(rate: float) -> str:
    """A rate for a table: one decimal from 10 Hz, three significant digits below."""
    return f"{rate:.1f}" if rate >= 10 else f"{rate:.3g}"


def _cmd_design(args) -> str:
    from . import design
    from .studies.design import design_tradeoff

    r = design_tradeoff(
        args.sizes,
        square=not args.all_shapes,
        hold=args.hold,
        readout_model=args.readout_model,
        chamfer_mm=args.chamfer,
        lever_arm_mm=args.lever_arm,
        target=args.target,
        scheduler=args.scheduler,
        workers=args.workers,
        cache_dir=args.cache,
        progress=not args.quiet,
    )

    slowest = min(design.analysable_rates())

    def stiffness(scheme: str, k: float, bounded: bool) -> str:
        if k != k:  # NaN: the rate is below every analysable one
            return f"{scheme} not analysed (below {slowest:g} Hz)"
        return f"{scheme} {'' if bounded else '>='}{k:.3g}"

    def line(d) -> str:
        ks = ", ".join(stiffness(s, k, d["k_bounded"][s]) for s, k in d["k_max"].items())
        return (
            f"  {d['rows']:>2} x {d['cols']:<2} {d['pitch_mm']:.2f} mm  {d['electronics']:<8} "
            f"{d['readout']:<12} {_hz(d['rate_hz']):>7} Hz  threshold {d['threshold']:.2f}  "
            f"touch error RMS {d['touch_tilt_deg']:.2f} deg  "
            f"P {d['p']:.4f} [{d['p_low']:.4f}, {d['p_high']:.4f}]  K_max (N m/rad): {ks}"
        )

    from .design import coverage_mm
    from .setup import current

    array = current().tactile_array
    ranked = r.ranked()
    rows, cols = array.rows, array.cols
    in_grid = any((d["rows"], d["cols"]) == (rows, cols) for d in r.designs())
    paper = r.design(rows, cols, "paper") if in_grid else None
    name = reference_name()
    head = (
        f"arrays over {coverage_mm():g} mm (the longer side; one pitch) that insert a peg with a "
        f"{args.chamfer:g} mm chamfer at a "
        f"{args.lever_arm:g} mm lever arm with P >= {args.target:g} (lower end of the 95 % "
        "interval: the hull of the t-interval over the sensor seeds and the Wilson interval, "
        f"P(inserted): jammed grasps and lost contacts fail) at {r.min_rate_hz:g} Hz or faster "
        f"({r.parameters['readout_model']} read-out model; threshold per design; "
        + (
            "with the controller's hold error at each rate"
            if args.hold
            else "from touch alone: add --hold for the controller's hold error"
        )
        + "), fewest elements first:"
    )
    body = [line(d) for d in ranked] or ["  none in this grid"]
    failing = [d for d in r.designs() if not d["meets"]]
    if failing:
        body += ["arrays that do not meet it, with the reason:"] + [
            line(d) + f"  found {d['found_fraction']:.3f}: {r.reason(d)}"
            for d in sorted(failing, key=lambda d: (d["elements"], -d["rate_hz"]))
        ]
    if paper is None:
        missing = f"{name} {rows} x {cols} array is not in this grid (--sizes {rows})"
        return "\n".join([head, *body, missing])
    verdict = "meets" if paper["meets"] else "does not meet"
    array = f"{name} {rows} x {cols} / {array.pitch * 1e3:g} mm array at {array.scan_rate:g} Hz"
    return "\n".join([head, *body, f"{array} {verdict} the task:", line(paper)])


def _cmd_config(args) -> str:
    from . import config

    if args.write.strip() == "":
        raise UsageError("--write '': an empty file name")

    path = config.write(args.write, current().configuration)
    name = current().configuration.name
    return (
        f"wrote the {name} configuration into {path}; edit it, then run "
        f"`python -m tactstiff figures --config {path} --out DIR`"
    )


def _cmd_readme(args) -> str:
    from . import pipeline

    return f"wrote the claims table into {pipeline.write_readme_table()}"


def _cmd_claims(args) -> str:
    from . import claims

    evaluations = claims.evaluate()
    if args.markdown:
        return claims.markdown(evaluations).rstrip("\n")
    return claims.text_table(evaluations) + "\n" + claims.summary(evaluations)


# Sec. 3 commands


def _cmd_stiffness_error(args) -> str:
    import numpy as np

    from .setup import current
    from .stiffness import in_length_unit, stiffness_error

    unit = UNITS[args.units]
    finger = current().hand.finger_type if args.finger is None else args.finger
    g = _configured_geometry(args, ("tip_radius", "width"))
    tip, d = g["tip_radius"][0], g["width"][0]
    E = stiffness_error(
        args.tilt,
        tip * unit,
        d * unit,
        xi_calc_deg=args.assumed_tilt,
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
            f"{_source_text(g)}",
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


# Sec. 4.2 commands


def _cmd_locate(args) -> str:
    from .tactile import locate, render_frame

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
        from .recordings import write_example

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
    from .recordings import locate_file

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
    from .tactile import TILT_HALF_RANGE_DEG, orientation_error_from_touch

    err = orientation_error_from_touch(args.scheme, not args.no_noise, args.n, args.seed)
    return (
        f"tilt error from touch ({args.scheme}, {args.n} grasps, tilt +-{TILT_HALF_RANGE_DEG:.3g}"
        " deg, the hand's friction bound): "
        f"RMS {err.rms_deg:.3f} deg, worst {err.worst_deg:.3f} deg, mean {err.mean_deg:+.3f} deg"
        f" (Sec. 3.3, 4.2)"
    )


# Sec. 5 commands


def _cmd_simulate(args) -> str:
    from .simulation import make_trials, simulate, summarize

    if args.rate is not None and args.sensing not in (
        "tactile_filtered",
        "tactile_interpolated",
        "model",
    ):
        raise UsageError(f"--rate applies to tactile sensing, not --sensing {args.sensing}")
    from .setup import current

    model = current().simulation

    gain = args.gain
    if gain is None and args.sensing != "none":
        gain = model.k_theta_tactile
    trials = make_trials(
        args.sensing,
        k_theta=gain,
        tactile_rate=args.rate,
        seed=args.seed,
        noise=not args.no_noise,
    )
    run = simulate(trials, progress=not args.quiet)
    tactile = args.sensing in ("tactile_filtered", "tactile_interpolated", "model")
    at_rate = f", tactile {trials.tactile_rate[0]:g} Hz" if tactile else ""
    head = (
        f"grasp-lift-rotate (Sec. 5.1), sensing {args.sensing}, rotational stiffness "
        f"{trials.k_theta[0]:g} N m/rad{at_rate}:"
    )
    from .simulation.outcomes import DIVERGED, trial_outcome

    outcome = trial_outcome(run, 0)
    rate = float(trials.tactile_rate[0])
    if outcome.outcome == DIVERGED and not tactile:
        return (
            f"{head}\n  the grasp went unstable at t = {outcome.when_s:.2f} s and the run was "
            f"stopped (the peg turned or moved past the simulation's limits): "
            f"{trials.k_theta[0]:g} N m/rad is outside the range that holds the peg without "
            "touch (too soft to hold its orientation, or too stiff for the servo); try the "
            f"setup's {model.k_theta:g} N m/rad"
        )
    if outcome.outcome == DIVERGED:
        from .simulation.stability import check_analysable_rate

        try:
            check_analysable_rate(rate)
            see = f"see `tactstiff stiffness-limit --rate {rate:g}`"
        except ValueError:
            see = (
                "`tactstiff stiffness-limit` analyses rates whose period divides its warm-up, "
                "e.g. 25, 50, 100, 200 Hz"
            )
        return (
            f"{head}\n  the grasp went unstable at t = {outcome.when_s:.2f} s and the run was "
            f"stopped: {trials.k_theta[0]:g} N m/rad is above the stable stiffness at this "
            f"tactile rate ({see}; Sec. 5.2)"
        )
    if tactile:
        scanned = float(run.time_s[-1] - run.t_grasp_s[0])
        if scanned * rate < 1:
            head += (
                f"\n  no tactile frame arrived: the {scanned:.1f} s after the grasp are "
                f"shorter than one frame at {rate:g} Hz ({1 / rate:.3g} s), so the controller "
                "never corrected its grasp estimate"
            )
    r = summarize(run, 0)
    lines = [
        head,
        f"  outcome                      {outcome.outcome}: {outcome.detail}",
        f"  tilt when the grasp closes   {r.initial_tilt_deg:6.2f} deg   (paper 14)",
        f"  after the squeeze            {r.settled_tilt_deg:6.2f} deg   (paper about 6.5)",
    ]
    if not outcome.held:
        hint = (
            f"; `tactstiff stiffness-limit --scheme {args.sensing}` gives the usable range"
            if args.sensing in ("tactile_filtered", "tactile_interpolated", "model")
            else ""
        )
        lines.append(
            "  no lift, hold or tracking numbers: the grasp did not hold the peg (try a lower "
            f"--gain{hint})"
        )
        return "\n".join(lines)
    return "\n".join(
        [
            *lines,
            f"  after the lift               {r.lifted_tilt_deg:6.2f} deg",
            f"  actual - calculated, lift    {r.lifted_error_deg:+6.2f} deg",
            f"  actual - calculated, end     {r.persistent_error_deg:+6.2f} deg (final hold)",
            f"  actual - desired, end        {r.residual_error_deg:+6.2f} deg (final hold)",
            f"  tracking RMS during rotation {r.tracking_rms_deg:6.2f} deg",
        ]
    )


def _cmd_stiffness_limit(args) -> str:
    from .simulation import damper_dominated_bound, sampled_data_limit
    from .simulation.sensing import SCAN, SNAPSHOT
    from .simulation.stability import axis_parameters, max_stable_stiffness
    from .simulation.usable import usable_stiffness

    lim = max_stable_stiffness((args.scheme,), (args.rate,))
    low, high = float(lim.k_max[0, 0]), float(lim.k_unstable[0, 0])
    use = usable_stiffness((args.scheme,), (args.rate,), ceilings=lim.k_unstable)
    rows = sampled_data_limit(args.scheme, args.rate, scan=SCAN)
    snapshot = sampled_data_limit(args.scheme, args.rate, scan=SNAPSHOT)
    _, b = axis_parameters()
    bound = damper_dominated_bound(b, 1 / args.rate, 1)

    def bracket(q: int) -> str:
        a, c = float(use.low[q, 0, 0]), float(use.high[q, 0, 0])
        if not math.isfinite(a):
            return "none"
        return f"{a:.3g}-{c:.3g}" if math.isfinite(c) else f">= {a:.3g}"

    half = use.shares[0] * use.allowance_deg
    return "\n".join(
        [
            f"rotational stiffness, {args.scheme} at {args.rate:g} Hz (Sec. 5.2), N m/rad:",
            f"  usable for the task      {bracket(0):14s} {use.seeds} noisy lift-rotate-hold "
            f"trials per gain: none dropped or slid, 3 sigma <= {half:.2f} deg (half the "
            f"{use.allowance_deg:.2f} deg chamfer allowance); above it: {use.failure[0, 0, 0]}",
            f"  usable, whole allowance  {bracket(1):14s} above it: {use.failure[1, 0, 0]}",
            f"  stability ceiling        {low:.3g}-{high:.3g}{'':6s} full model, noise-free: the "
            f"held grasp stops decaying (unstable mode {float(lim.frequency_hz[0, 0]):.3g} Hz)",
            f"  one-axis models          {rows:.3g} (rows read over the frame), {snapshot:.3g} "
            f"(snapshot), damper bound {bound:.3g}",
            "design with the usable stiffness: the ceiling ignores noise, drops and slides.",
        ]
    )


def _cmd_budget(args) -> str:
    from dataclasses import replace

    from .insertion import check_insertion
    from .setup import current
    from .validation import nonnegative, positive

    PEG, INSERTION = current().peg, current().insertion

    unit = UNITS[args.units]

    def length(name, check, default):
        value = getattr(args, name.replace("-", "_"))
        return default if value is None else float(check(f"--{name}", value)) * unit

    peg = replace(
        PEG,
        diameter=length("diameter", positive, PEG.diameter),
        clearance=length("clearance", nonnegative, PEG.clearance),
        chamfer=length("chamfer", nonnegative, PEG.chamfer),
    )
    mu = (
        INSERTION.slot_friction
        if args.slot_friction is None
        else float(positive("--slot-friction", args.slot_friction))
    )
    setup = replace(
        INSERTION, lever_arm=length("lever-arm", positive, INSERTION.lever_arm), slot_friction=mu
    )
    pos = length("positioning-error", nonnegative, 0.0)
    r = check_insertion(args.tilt, peg=peg, setup=setup, positioning_error=pos)

    def fmt(x):
        return f"{x / unit:.4g} {args.units}"

    def verdict(ok):
        return "passes" if ok else "fails"

    return "\n".join(
        [
            f"tip lateral error = {fmt(r.tip_error)}  (L sin(theta): L = {fmt(setup.lever_arm)}, "
            f"theta = {r.tilt_deg:g} deg" + (f", + {fmt(pos)} positioning)" if pos else ")"),
            f"chamfer: {verdict(r.crosses_chamfer)}  "
            f"(allowance w + (D - d)/2 = {fmt(r.allowance)}, "
            f"margin {r.margin / unit:+.4g} {args.units})",
            f"entry: {verdict(r.enters)}  (theta_m = acos(d/D) = {r.max_entry_tilt_deg:.3f} deg)",
            f"wedging: {'possible' if r.wedging_possible else 'not possible'}  ("
            + (
                f"two-point contact wedges above {r.wedging_tilt_deg:.3f} deg for "
                f"mu = {setup.slot_friction:g}"
                if math.isfinite(r.wedging_tilt_deg)
                else f"mu = {setup.slot_friction:g} <= sin(theta_m): no tilt that fits wedges"
            )
            + "; Whitney 1982"
            + (")" if r.enters else "; the peg does not fit at this tilt)"),
        ]
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="tactstiff",
        description="Son, Monteverde & Howe (1996): tactile sensing and stiffness control.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("limit", help="friction-limited object orientation (Sec. 2, eqs 1-2)")
    p.add_argument(
        "--mu",
        type=_number(0.0, 1e3),
        help="friction coefficient (>= 0; default the configured hand's)",
    )
    p.add_argument(
        "--width",
        type=_LENGTH,
        help="object width d between the flat faces (default the configured object's)",
    )
    p.add_argument(
        "--tip-radius",
        type=_number(0.0, 1e6),
        help="fingertip radius r_f (default the configured hand's contact radius)",
    )
    _add_units(p)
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
        type=_number(-45.0, 45.0, unit="deg"),
        required=True,
        help="actual tilt xi, degrees",
    )
    p.add_argument(
        "--tip-radius",
        type=_LENGTH,
        help="fingertip radius r_f (default the configured hand's contact radius)",
    )
    p.add_argument("--width", type=_LENGTH, help="object width d (default the configured object's)")
    p.add_argument(
        "--assumed-tilt",
        type=_number(-45.0, 45.0, unit="deg"),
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
        "--decimals", type=_integer(0, 12), default=3, help="decimals printed (default 3)"
    )
    _add_units(p)
    p.set_defaults(
        func=_cmd_stiffness_error,
        api_flags={
            "xi_deg": "--tilt",
            "xi_calc_deg": "--assumed-tilt",
            "tip_radius and width": "--tip-radius and --width",
            "tip_radius": "--tip-radius",
            "width": "--width",
            "convention": "--convention",
            "finger": "--finger",
            "metres_per_unit": "--units",
        },
    )

    # Sec. 4.2 subparsers
    from .tactile import SCHEMES

    p = sub.add_parser(
        "locate",
        help="locate the contact: one rendered frame (Sec. 4.2), or a recording (--frames)",
    )
    p.add_argument(
        "--arc",
        type=_number(-50.0, 50.0, unit="mm"),
        help="contact arc on the sensing layer, mm from the array centre",
    )
    p.add_argument("--axial", type=_number(-50.0, 50.0, unit="mm"), help="axial position, mm")
    p.add_argument("--force", type=_number(0.0, 100.0, unit="N"), help="normal force, N")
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
        type=_number(0.0, 1.0, open_high=True),
        default=None,
        help="thresholded centroid: fraction of the peak (default the configured sensor's)",
    )
    p.add_argument(
        "--seed",
        type=_SEED,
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
        type=_integer(1, 10**6, "memory"),
        default=4000,
        help="simulated grasps (default 4000)",
    )
    p.add_argument("--seed", type=_SEED, default=0, help="random seed (default 0)")
    p.add_argument("--no-noise", action="store_true", help="ideal frames")
    p.set_defaults(
        func=_cmd_touch_error, api_flags={"scheme": "--scheme", "n": "--n", "seed": "--seed"}
    )

    # Sec. 5 subparsers
    from .simulation import SCHEMES, SENSING
    from .simulation.physics import K_THETA_RANGE

    p = sub.add_parser("simulate", help="grasp-lift-rotate simulation, Sec. 5.1 numbers")
    p.add_argument(
        "--sensing",
        choices=list(SENSING),
        default="none",
        help="contact sensing scheme (default none: Figure 5)",
    )
    p.add_argument(
        "--gain",
        type=_number(*K_THETA_RANGE, unit="N m/rad"),
        default=None,
        help="rotational stiffness, N m/rad (default: 0.3 without touch; with touch the Fig. 6 "
        "gain 0.06, inside the usable range of every tactile scheme that has one)",
    )
    p.add_argument(
        "--rate",
        type=_number(0.0, 500.0, open_low=True, unit="Hz (the servo rate)"),
        default=None,
        help="tactile rate, Hz (default 25; tactile sensing only)",
    )
    p.add_argument("--seed", type=_SEED, default=0, help="tactile noise seed (default 0)")
    p.add_argument("--no-noise", action="store_true", help="noise-free tactile frames")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(
        func=_cmd_simulate,
        api_flags={
            "sensing": "--sensing",
            "k_theta": "--gain",
            "tactile_rate": "--rate",
            "seed": "--seed",
        },
    )

    p = sub.add_parser(
        "stiffness-limit", help="stability limit of the stiffness vs tactile rate (Sec. 5.2)"
    )
    p.add_argument("--scheme", choices=SCHEMES, default="tactile_filtered")
    p.add_argument(
        "--rate",
        type=_number(0.0, 500.0, open_low=True, unit="Hz (the servo rate)"),
        default=25.0,
        help="tactile rate, Hz (default 25)",
    )
    p.set_defaults(
        func=_cmd_stiffness_limit,
        api_flags={
            "rates entry": "--rate",
            "rates": "--rate",
            "rate": "--rate",
            "schemes": "--scheme",
            "scheme": "--scheme",
        },
    )

    # Sec. 5.2 insertion subparsers
    p = sub.add_parser("budget", help="peg-insertion conditions for one tilt (Sec. 5.2)")
    p.add_argument(
        "--tilt",
        type=_number(-90.0, 90.0, open_low=True, open_high=True, unit="deg"),
        required=True,
        help="orientation error, degrees",
    )
    from .setup import current

    PEG, INSERTION = current().peg, current().insertion
    p.add_argument(
        "--diameter",
        type=_LENGTH,
        help=f"peg diameter (default the configured {PEG.diameter * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--clearance",
        type=_number(0.0, 1e6),
        help=f"diametral slot clearance (default the configured {PEG.clearance * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--chamfer",
        type=_number(0.0, 1e6),
        help=f"chamfer width (default the configured {PEG.chamfer * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--lever-arm",
        type=_LENGTH,
        help=f"grasp-to-tip distance (default the configured {INSERTION.lever_arm * 1e3:.4g} mm; "
        "the paper's 44.96 mm = 4.7 mm / sin 6 deg)",
    )
    p.add_argument(
        "--slot-friction",
        type=_number(0.0, 10.0, open_low=True),
        help="peg-slot friction of the wedging check (default the configured "
        f"{INSERTION.slot_friction:g}; --mu of `limit` is the finger's)",
    )
    p.add_argument(
        "--positioning-error", type=_number(0.0, 1e6), help="lateral finger positioning error"
    )
    _add_units(p)
    p.set_defaults(
        func=_cmd_budget,
        api_flags={
            "tilt_deg": "--tilt",
            "peg_diameter": "--diameter",
            "slot_clearance": "--clearance",
            "chamfer": "--chamfer",
            "lever_arm": "--lever-arm",
            "mu": "--slot-friction",
            "slot_friction": "--slot-friction",
            "positioning_error": "--positioning-error",
        },
    )

    p = sub.add_parser("figures", help="regenerate every figure and data file (the pipeline)")
    p.add_argument(
        "--only",
        nargs="+",
        metavar="NAME",
        help="only these outputs (file stems, e.g. fig2_orientation_uncertainty)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write into DIR/figures and DIR/data instead of figures/ and data/",
    )
    p.add_argument(
        "--jobs",
        type=int,
        choices=(1, 2),
        default=2,
        help="processes: 2 (default) runs Secs 2-4 beside the Sec. 5 simulation",
    )
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_cmd_figures)

    p = sub.add_parser(
        "sensitivity",
        help="Sec. 5 headlines against the assumed parameters (Morris, then Sobol; SALib)",
        description=(
            "Morris screening of the Sec. 5 headlines (pre-lift tilt, persisting error, "
            "Fig. 6 residual, K_max of (a)/(b)/(c) at 25 and 200 Hz, P(insertion) at 25 and "
            "200 Hz) over the plausible box of the assumed parameters (params.ASSUMED), then "
            "Sobol indices with 95 % intervals over the parameters that matter. Prints, per "
            "headline, the nominal value, its range over the box and the indices. The sweeps "
            "are cached and resumable in .sweep/sensitivity."
        ),
    )
    p.add_argument("--r", type=int, default=8, help="Morris trajectories (default 8)")
    p.add_argument("--n", type=int, default=32, help="Sobol base samples, a power of 2 (32)")
    p.add_argument("--sobol", nargs="+", metavar="NAME", help="the Sobol parameters (owner.name)")
    p.add_argument(
        "--workers", type=int, choices=(0, 1, 2), default=0, help="Dask workers (0: inline)"
    )
    p.add_argument("--no-cache", action="store_true", help="do not read or write the cache")
    p.add_argument(
        "--write", action="store_true", help="write figures/ and data/sec5_sensitivity.*"
    )
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_cmd_sensitivity)

    p = sub.add_parser(
        "design-robustness",
        help="the design study's smallest array against the threshold rule, noise, "
        "positioning error, cover and slot friction",
        description=(
            "For each knob at the ends of its plausible range (one at a time), P(inserted) "
            "from touch alone of square arrays of 4-16 elements per side over 16 mm, and the "
            "smallest that meets the design target. About 20 s (configured knobs run in "
            "fresh processes, two at a time)."
        ),
    )
    p.add_argument(
        "--workers", type=int, choices=(1, 2), default=2, help="configured processes at once"
    )
    p.add_argument(
        "--write", action="store_true", help="write figures/ and data/design_robustness.*"
    )
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_cmd_design_robustness)

    p = sub.add_parser(
        "check-data",
        help="regenerate the data into a temporary folder and compare with data/",
        description=(
            "Regenerate every data file into a temporary folder and compare it with the "
            "committed data/: text equal, numbers within 1e-6 relative (1e-9 of their "
            "column's scale, 1e-12 absolute), Monte Carlo cells within 1e-9 (an identical "
            "draw). Exit status 1 when a file lies outside its tolerance."
        ),
    )
    p.add_argument(
        "--regenerated",
        metavar="DIR",
        help="compare this already regenerated data folder instead of regenerating",
    )
    p.add_argument("--jobs", type=int, choices=(1, 2), default=2, help="processes (default 2)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_cmd_check_data)

    p = sub.add_parser("claims", help="every claim of the paper, computed, with its verdict")
    p.add_argument("--markdown", action="store_true", help="the README's Markdown table")
    p.set_defaults(func=_cmd_claims)

    p = sub.add_parser("readme", help="regenerate the README's claims table from the registry")
    p.set_defaults(func=_cmd_readme)

    p = sub.add_parser(
        "design", help="which tactile array meets a peg task, and how stiff the grasp can be"
    )
    from .params import MM
    from .setup import current
    from .studies.design import SIZES

    TARGET = current().insertion.success_target

    chamfer, lever = current().peg.chamfer / MM, current().insertion.lever_arm / MM
    p.add_argument(
        "--chamfer",
        type=_number(0.0, 20.0, unit="mm"),
        default=chamfer,
        help=f"peg chamfer, mm (default {chamfer:g})",
    )
    p.add_argument(
        "--lever-arm",
        type=_number(1.0, 1000.0, unit="mm"),
        default=lever,
        help=f"grasp-to-tip, mm (default {lever:.4g})",
    )
    p.add_argument(
        "--target",
        type=_number(0.0, 1.0, open_low=True, open_high=True),
        default=TARGET,
        help="first-attempt insertion probability to reach "
        f"(95 %% lower bound; default {TARGET:g})",
    )
    p.add_argument(
        "--sizes",
        type=_integer(2, 64, "elements per side"),
        nargs="+",
        default=list(SIZES),
        help="elements per side of the square arrays over 16 mm "
        f"(default {' '.join(map(str, SIZES))})",
    )
    p.add_argument(
        "--all-shapes",
        action="store_true",
        help="every rows x cols pair of --sizes, not squares (one pitch, the longer side over "
        "16 mm: an 8 x 4 array covers 16 x 8 mm)",
    )
    p.add_argument(
        "--hold",
        action="store_true",
        help="include the controller's hold error in P(success) (a grasp simulation per rate)",
    )
    p.add_argument(
        "--readout-model",
        choices=("coupled", "decoupled"),
        default="coupled",
        help="coupled (default): a smaller element integrates longer to keep the paper's "
        "signal to noise; decoupled: the same element time at every size",
    )
    p.add_argument("--workers", type=_integer(1, 64), default=2, help="Dask workers (default 2)")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="an existing Dask scheduler, or 'inline': this process, no cluster",
    )
    p.add_argument("--cache", metavar="DIR", help="cache finished chunks here (resumable)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(
        func=_cmd_design, api_flags={"chamfer_mm": "--chamfer", "lever_arm_mm": "--lever-arm"}
    )

    p = sub.add_parser("config", help="write the paper's configuration (a TOML file to edit)")
    p.add_argument("--write", metavar="FILE", required=True, help="the file to write")
    p.set_defaults(func=_cmd_config)

    parser.add_argument(
        "--config",
        metavar="FILE",
        help="a hand/object/sensor/task configuration (TOML; default the paper's); also "
        "accepted after the command",
    )
    summaries = {action.dest: action.help for action in sub._choices_actions}
    for name, command in sub.choices.items():
        command.add_argument(
            "--config",
            metavar="FILE",
            help="a hand/object/sensor/task configuration (TOML; default the paper's)",
        )
        if command.description is None and summaries.get(name):
            command.description = summaries[name][0].upper() + summaries[name][1:] + "."
    return parser


def _as_flags(message: str, api_flags: dict[str, str]) -> str:
    """Name the flag, not the function argument, at the start of an API error message."""
    message = " ".join(message.split())
    for name, flag in api_flags.items():
        if message.startswith((f"{name} ", f"{name}:", f"{name}[")):
            return flag + message[len(name) :]
    return message


def _config_argument(argv: list[str]) -> str | None:
    """The value of ``--config`` in ``argv`` (before parsing: it must act before imports).

    Raises
    ------
    UsageError
        ``--config`` given twice (which file would hold is not what a user expects), or
        without a value.
    """
    found = []
    for i, arg in enumerate(argv):
        if arg == "--":
            break
        if arg == "--config":
            if i + 1 >= len(argv) or argv[i + 1].startswith("-"):
                raise UsageError("tactstiff: --config needs a FILE")
            found.append(argv[i + 1])
        elif arg.startswith("--config="):
            found.append(arg.split("=", 1)[1])
    if len(found) > 1:
        raise UsageError(f"tactstiff: --config given {len(found)} times: give one file")
    return found[0] if found else None


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""
    from .setup import Setup, using

    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        path = _config_argument(argv)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    chosen = None
    if path is not None:
        try:
            chosen = Setup.load(path)
        except ValueError as exc:
            print(f"error: tactstiff: --config: {' '.join(str(exc).split())}", file=sys.stderr)
            return 2
    with using(chosen):
        return _run(argv)


def _run(argv: list[str]) -> int:
    """Parse ``argv`` and run its command under the setup in force."""
    parser = build_parser()
    args = argparse.Namespace(command="")
    try:
        args = parser.parse_args(argv)
        _refuse_committed_outputs(args)
        print(args.func(args))
    except BrokenPipeError:  # the reader (e.g. `head`) closed the pipe: not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except DataMismatch as exc:
        print(exc)
        return 1
    except KeyboardInterrupt:
        command = getattr(args, "command", "") or "tactstiff"
        print(
            f"interrupted: tactstiff {command} stopped (a cached sweep resumes where it "
            "stopped when run again)",
            file=sys.stderr,
        )
        return 130
    except ValueError as exc:
        message = _as_flags(str(exc), getattr(args, "api_flags", {}))
        print(f"error: tactstiff {args.command}: {message}", file=sys.stderr)
        return 2
    except OSError as exc:  # the file system refused a path: one line naming it
        where = exc.filename if exc.filename is not None else ""
        reason = exc.strerror or str(exc)
        print(f"error: tactstiff {args.command}: {where}: {reason}", file=sys.stderr)
        return 2
    return 0


_WRITE_FLAGS = {
    "out": "--out",
    "write_example": "--write-example",
    "cache": "--cache",
    "write": "--write",
}
"""The flags that name a file or folder to write (by their argparse ``dest``)."""


def _refuse_committed_outputs(args) -> None:
    """With a configuration other than the paper's, no write flag may point into the committed
    ``figures/`` or ``data/``, whatever it holds (the paper's set lives there)."""

    if current().configuration.is_paper:
        return
    from .pipeline import refuse_committed

    for dest, flag in _WRITE_FLAGS.items():
        value = getattr(args, dest, None)
        if isinstance(value, str) and value.strip():
            try:
                refuse_committed(flag, value)
            except ValueError as exc:
                raise UsageError(f"tactstiff {args.command}: {exc}") from None


if __name__ == "__main__":
    sys.exit(main())

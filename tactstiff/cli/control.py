"""The Sec. 5 commands: ``simulate`` (the grasp-lift-rotate simulation, Sec. 5.1),
``stiffness-limit`` (the usable and stable stiffness against the tactile rate, Sec. 5.2),
``budget`` (the peg-insertion conditions for one tilt, Sec. 5.2) and ``design`` (which
tactile array meets a peg task, and how stiff its grasp can be).
"""

from __future__ import annotations

import math

from ..setup import reference_name
from .arguments import LENGTH, SEED, UNITS, UsageError, add_units, integer, number


def _cmd_simulate(args) -> str:
    from ..simulation import make_trials, simulate, summarize

    if args.rate is not None and args.sensing not in (
        "tactile_filtered",
        "tactile_interpolated",
        "model",
    ):
        raise UsageError(f"--rate applies to tactile sensing, not --sensing {args.sensing}")
    from ..setup import current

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
    from ..simulation.outcomes import DIVERGED, trial_outcome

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
        from ..simulation.stability import check_analysable_rate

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
    from ..simulation import damper_dominated_bound, sampled_data_limit
    from ..simulation.sensing import SCAN, SNAPSHOT
    from ..simulation.stability import axis_parameters, max_stable_stiffness
    from ..simulation.usable import usable_stiffness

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

    from ..insertion import check_insertion
    from ..setup import current
    from ..validation import nonnegative, positive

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


def _hz(rate: float) -> str:
    """A rate for a table: one decimal from 10 Hz, three significant digits below."""
    return f"{rate:.1f}" if rate >= 10 else f"{rate:.3g}"


def _cmd_design(args) -> str:
    from .. import design
    from ..studies.design import design_tradeoff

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

    from ..design import coverage_mm
    from ..setup import current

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


def add_parsers(sub) -> None:
    """Add ``simulate``, ``stiffness-limit`` and ``budget`` to ``sub`` (the CLI's
    subparsers)."""
    # Sec. 5 subparsers
    from ..simulation import SCHEMES, SENSING
    from ..simulation.physics import K_THETA_RANGE

    p = sub.add_parser("simulate", help="grasp-lift-rotate simulation, Sec. 5.1 numbers")
    p.add_argument(
        "--sensing",
        choices=list(SENSING),
        default="none",
        help="contact sensing scheme (default none: Figure 5)",
    )
    p.add_argument(
        "--gain",
        type=number(*K_THETA_RANGE, unit="N m/rad"),
        default=None,
        help="rotational stiffness, N m/rad (default: 0.3 without touch; with touch the Fig. 6 "
        "gain 0.06, inside the usable range of every tactile scheme that has one)",
    )
    p.add_argument(
        "--rate",
        type=number(0.0, 500.0, open_low=True, unit="Hz (the servo rate)"),
        default=None,
        help="tactile rate, Hz (default 25; tactile sensing only)",
    )
    p.add_argument("--seed", type=SEED, default=0, help="tactile noise seed (default 0)")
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
        type=number(0.0, 500.0, open_low=True, unit="Hz (the servo rate)"),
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
        type=number(-90.0, 90.0, open_low=True, open_high=True, unit="deg"),
        required=True,
        help="orientation error, degrees",
    )
    from ..setup import current

    PEG, INSERTION = current().peg, current().insertion
    p.add_argument(
        "--diameter",
        type=LENGTH,
        help=f"peg diameter (default the configured {PEG.diameter * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--clearance",
        type=number(0.0, 1e6),
        help=f"diametral slot clearance (default the configured {PEG.clearance * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--chamfer",
        type=number(0.0, 1e6),
        help=f"chamfer width (default the configured {PEG.chamfer * 1e3:.4g} mm)",
    )
    p.add_argument(
        "--lever-arm",
        type=LENGTH,
        help=f"grasp-to-tip distance (default the configured {INSERTION.lever_arm * 1e3:.4g} mm; "
        "the paper's 44.96 mm = 4.7 mm / sin 6 deg)",
    )
    p.add_argument(
        "--slot-friction",
        type=number(0.0, 10.0, open_low=True),
        help="peg-slot friction of the wedging check (default the configured "
        f"{INSERTION.slot_friction:g}; --mu of `limit` is the finger's)",
    )
    p.add_argument(
        "--positioning-error", type=number(0.0, 1e6), help="lateral finger positioning error"
    )
    add_units(p)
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


def add_design_parser(sub) -> None:
    """Add ``design`` to ``sub`` (the subparsers of the CLI)."""
    p = sub.add_parser(
        "design", help="which tactile array meets a peg task, and how stiff the grasp can be"
    )
    from ..params import MM
    from ..setup import current
    from ..studies.design import SIZES

    TARGET = current().insertion.success_target

    chamfer, lever = current().peg.chamfer / MM, current().insertion.lever_arm / MM
    p.add_argument(
        "--chamfer",
        type=number(0.0, 20.0, unit="mm"),
        default=chamfer,
        help=f"peg chamfer, mm (default {chamfer:g})",
    )
    p.add_argument(
        "--lever-arm",
        type=number(1.0, 1000.0, unit="mm"),
        default=lever,
        help=f"grasp-to-tip, mm (default {lever:.4g})",
    )
    p.add_argument(
        "--target",
        type=number(0.0, 1.0, open_low=True, open_high=True),
        default=TARGET,
        help="first-attempt insertion probability to reach "
        f"(95 %% lower bound; default {TARGET:g})",
    )
    p.add_argument(
        "--sizes",
        type=integer(2, 64, "elements per side"),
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
    p.add_argument("--workers", type=integer(1, 64), default=2, help="Dask workers (default 2)")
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

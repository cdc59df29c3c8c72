"""The commands of the committed outputs: ``figures`` (the pipeline), ``sensitivity`` and
``design-robustness`` (the Sec. 5 studies against the assumed parameters), ``check-data``
(the reproducibility check of data/), ``claims`` and ``readme`` (the paper's claims,
computed) and ``config`` (the configuration file to edit).
"""

from __future__ import annotations

from ..setup import current
from .arguments import UsageError


def _cmd_figures(args) -> str:
    from pathlib import Path

    from .. import pipeline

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
    from .. import pipeline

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
    from .. import pipeline
    from ..studies.design_robustness import design_robustness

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

    from .. import io, pipeline, reproducibility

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


def _cmd_config(args) -> str:
    from .. import config

    if args.write.strip() == "":
        raise UsageError("--write '': an empty file name")

    path = config.write(args.write, current().configuration)
    name = current().configuration.name
    return (
        f"wrote the {name} configuration into {path}; edit it, then run "
        f"`python -m tactstiff figures --config {path} --out DIR`"
    )


def _cmd_readme(args) -> str:
    from .. import pipeline

    return f"wrote the claims table into {pipeline.write_readme_table()}"


def _cmd_claims(args) -> str:
    from .. import claims

    evaluations = claims.evaluate_all()
    if args.markdown:
        return claims.markdown(evaluations).rstrip("\n")
    return claims.text_table(evaluations) + "\n" + claims.summary(evaluations)


def add_parsers(sub) -> None:
    """Add ``figures``, ``sensitivity``, ``design-robustness``, ``check-data``, ``claims``
    and ``readme`` to ``sub`` (the subparsers of the CLI)."""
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


def add_config_parser(sub) -> None:
    """Add ``config`` to ``sub`` (the subparsers of the CLI)."""
    p = sub.add_parser("config", help="write the paper's configuration (a TOML file to edit)")
    p.add_argument("--write", metavar="FILE", required=True, help="the file to write")
    p.set_defaults(func=_cmd_config)

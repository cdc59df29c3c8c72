"""`make report`: execute every notebook and build a browsable HTML report under ``report/``.

``python -m tactstiff.report [--out DIR] [--no-execute]`` runs each ``notebooks/*.ipynb`` in a
fresh kernel (the stored notebooks are not modified), exports it to ``report/<name>.html``,
copies ``figures/*.png`` and writes ``report/index.html``: the chapters, the claims table
(:mod:`tactstiff.claims`), the insertion budget (``data/insertion_budget.md``) and every
figure. ``report/`` is git-ignored; run ``make figures`` first for current figures.
"""

from __future__ import annotations

import argparse
import html
import os
import re
import sys
from pathlib import Path

from .io import DATA_DIR, FIGURES_DIR, ROOT, atomic_write_bytes, atomic_write_text

NOTEBOOKS_DIR = ROOT / "notebooks"
REPORT_DIR = ROOT / "report"
MATHJAX_PACKAGE = "mathjax@2.7.9"
"""The MathJax nbconvert's HTML template is written for (2.7), from the npm registry."""
_MATHJAX_PARTS = (
    "MathJax.js",
    "config/",
    "extensions/",
    "jax/input/TeX/",
    "jax/element/",
    "jax/output/CommonHTML/",
    "fonts/HTML-CSS/TeX/woff/",
    "localization/en/",
)
_MATHJAX_CDN = "https://cdnjs.cloudflare.com/ajax/libs/mathjax/2.7.7/latest.js"

_CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.45; }
h1 { margin-bottom: 0.2em; } .sub { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.88em; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; }
th { background: #f2f2f2; } tr:nth-child(even) td { background: #fafafa; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { color: #555; font-size: 0.9em; } code { background: #f4f4f4; padding: 0 3px; }
"""


def _title(nb) -> str:
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("#"):
                    return line.lstrip("#").strip()
    return "untitled"


def local_mathjax(out_dir: Path) -> str:
    """Put MathJax beside the report so equations render offline; return its script URL.

    Unpacks the needed parts of the pinned npm package into ``out_dir/mathjax`` (once). If
    npm is missing or fails, says so and falls back to the public CDN nbconvert uses.
    """
    import subprocess
    import tarfile
    import tempfile

    target = Path(out_dir) / "mathjax"
    url = "mathjax/MathJax.js?config=TeX-AMS_CHTML-full,Safe"
    if (target / "MathJax.js").exists():
        return url
    try:
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run(
                ["npm", "pack", MATHJAX_PACKAGE, "--silent"],
                cwd=tmp,
                check=True,
                capture_output=True,
                timeout=300,
            )
            (tgz,) = Path(tmp).glob("mathjax-*.tgz")
            with tarfile.open(tgz) as tar:
                members = [
                    m
                    for m in tar.getmembers()
                    if m.isfile() and m.name.removeprefix("package/").startswith(_MATHJAX_PARTS)
                ]
                for m in members:
                    name = m.name.removeprefix("package/")
                    if name.startswith("/") or ".." in Path(name).parts:
                        raise ValueError(f"unsafe path in the MathJax package: {name}")
                    atomic_write_bytes(target / name, tar.extractfile(m).read())
    except (OSError, subprocess.SubprocessError, ValueError) as exc:
        print(
            f"note: MathJax not installed locally ({exc}); equations need the online CDN",
            file=sys.stderr,
        )
        return f"{_MATHJAX_CDN}?config=TeX-AMS_CHTML-full,Safe"
    return url


def build_chapter(
    path: Path,
    out_dir: Path,
    *,
    execute: bool = True,
    mathjax_url: str | None = None,
    config: str | None = None,
) -> tuple[str, str]:
    """Execute one notebook (in memory) and export it as HTML; return (file name, title).

    With ``config`` (a TOML path) the chapter runs through papermill with that value for its
    ``parameters`` cell (``config = None``), so it computes for that hand.
    """
    import nbformat
    from nbconvert import HTMLExporter
    from nbconvert.preprocessors import ExecutePreprocessor

    nb = nbformat.read(path, as_version=4)
    if execute and config is not None:
        import papermill

        nb = papermill.execute_notebook(
            str(path),
            None,
            parameters={"config": str(Path(config).resolve())},
            cwd=str(path.parent),
            progress_bar=False,
            kernel_name="python3",
        )
    elif execute:
        ExecutePreprocessor(timeout=900, kernel_name="python3").preprocess(
            nb, {"metadata": {"path": str(path.parent)}}
        )
    exporter = HTMLExporter(mathjax_url=mathjax_url) if mathjax_url else HTMLExporter()
    body, _ = exporter.from_notebook_node(nb)
    body = re.sub(r'href="([\w.-]+)\.ipynb"', r'href="\1.html"', body)  # chapter cross-links
    name = f"{path.stem}.html"
    atomic_write_text(out_dir / name, body)
    return name, _title(nb)


def build_index(
    chapters,
    out_dir: Path,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
    *,
    claims_markdown: str | None = None,
    config_name: str = "paper",
) -> Path:
    """Write ``index.html`` linking the chapters and showing the tables and figures.

    ``claims_markdown`` is the claims table for the report's configuration (default: computed
    here, for the paper's).
    """
    import mistune

    md = mistune.create_markdown(plugins=["table"])
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>tactstiff report</title>",
        f"<style>{_CSS}</style></head><body>",
        "<h1>tactstiff: executable reproduction</h1>",
        "<p class='sub'>Son, Monteverde &amp; Howe (1996), <i>Tactile Sensing and Stiffness "
        "Control with Multifingered Hands</i>. Every number below is computed by the package; "
        "the chapters were executed for this report.</p>",
        *(
            []
            if config_name == "paper"
            else [
                f"<p class='sub'>Configuration <b>{html.escape(config_name)}</b>: the chapters, "
                "the claims, the budget and the figures are computed for that hand.</p>"
            ]
        ),
        "<h2>Chapters</h2><ul>",
    ]
    parts += [f"<li><a href='{html.escape(f)}'>{html.escape(t)}</a></li>" for f, t in chapters]
    parts.append("</ul>")
    from . import claims

    parts += [
        "<h2>Paper value vs reproduced value</h2>",
        "<p>The claims registry (<code>tactstiff/claims.py</code>), computed for this report.</p>",
        md(claims.markdown() if claims_markdown is None else claims_markdown),
    ]
    budget = Path(data_dir) / "insertion_budget.md"
    if budget.exists():
        parts += [
            "<h2>Sec. 5.2: peg-insertion tolerance budget</h2>",
            "<p>Lengths in mm, tilts in degrees (<code>data/insertion_budget.csv</code>; "
            "chapter 05 explains every row).</p>",
            md(budget.read_text(encoding="utf-8")),
        ]
    parts.append("<h2>Figures</h2>")
    fig_out = out_dir / "figures"
    for png in sorted(Path(figures_dir).glob("*.png")):
        atomic_write_bytes(fig_out / png.name, png.read_bytes())
        parts.append(
            f"<figure><img src='figures/{html.escape(png.name)}' alt='{png.stem}'>"
            f"<figcaption>{html.escape(png.stem)}</figcaption></figure>"
        )
    parts.append("</body></html>\n")
    return atomic_write_text(out_dir / "index.html", "\n".join(parts))


def build_report(
    out_dir=REPORT_DIR,
    notebooks_dir=NOTEBOOKS_DIR,
    *,
    execute: bool = True,
    progress: bool = True,
    config: str | None = None,
) -> Path:
    """Execute and export every notebook, then write the index; return its path.

    With ``config`` the chapters run for that configuration into ``out_dir/<config name>/``.
    """
    out_dir = Path(out_dir)
    index_args: dict = {}
    if config is not None:
        from . import claims, pipeline
        from .setup import Setup, using

        if not execute:
            raise ValueError("--config needs the chapters executed (not --no-execute)")
        hand = Setup.load(config)
        cfg = hand.configuration
        out_dir = out_dir / cfg.name
        generated = out_dir / "generated"  # this hand's figures and data (the index shows them)
        pipeline.run(
            setup=hand,
            figures_dir=generated / "figures",
            data_dir=generated / "data",
            progress=progress,
        )
        with using(hand):
            table = claims.markdown(None)
        index_args = {
            "figures_dir": generated / "figures",
            "data_dir": generated / "data",
            "claims_markdown": table,
            "config_name": cfg.name,
        }
    out_dir.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("MPLBACKEND", "Agg")
    paths = sorted(Path(notebooks_dir).glob("*.ipynb"))
    mathjax = local_mathjax(out_dir)
    chapters = []
    for i, path in enumerate(paths, start=1):
        if progress:
            print(f"[{i}/{len(paths)}] {path.name} ...", flush=True)
        chapters.append(
            build_chapter(path, out_dir, execute=execute, mathjax_url=mathjax, config=config)
        )
    return build_index(chapters, out_dir, **index_args)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tactstiff.report", description=__doc__, allow_abbrev=False
    )
    parser.add_argument("--out", default=str(REPORT_DIR), help="output folder (default report/)")
    parser.add_argument("--no-execute", action="store_true", help="export stored outputs only")
    parser.add_argument("--config", help="execute the chapters for this configuration (TOML)")
    args = parser.parse_args(argv)
    try:
        if args.config is not None:
            from .pipeline import refuse_committed

            refuse_committed("--out", args.out)
        index = build_report(args.out, execute=not args.no_execute, config=args.config)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The only writer of ``figures/`` and ``data/``: study -> result -> CSV/JSON + PNG/SVG.

:data:`OUTPUTS` names every output of ``make figures`` (the file stem) with the study that
computes it. Results flow in memory: a study that needs another's result (the insertion
budget needs the simulated Figure 5 run, the measured touch error and the hold error; the
design trade-off the Sec. 5.2 stiffness limits) names it in ``needs``, and :func:`run`
computes it once and passes it on; nothing is read back from disk. Every file is written
atomically (:mod:`tactstiff.io`), so an interrupted run leaves the old file or the new one,
and a rerun gives byte-identical files.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterable
from pathlib import Path

from .graph import (
    DEFAULT_OUTPUTS,
    NODES,
    OUTPUTS,
    SENSITIVITY_CACHE,
    Output,
    compute,
    node,
    results,
    sensitivity,
)
from .io import (
    DATA_DIR,
    FIGURES_DIR,
    ROOT,
    atomic_write_text,
    save_figure,
    writable_folder,
    write_csv,
)
from .setup import current

__all__ = [
    "DEFAULT_OUTPUTS",
    "NODES",
    "OUTPUTS",
    "SENSITIVITY_CACHE",
    "Output",
    "check_destinations",
    "compute",
    "node",
    "readme_table",
    "refuse_committed",
    "results",
    "run",
    "sensitivity",
    "write_claims_table",
    "write_readme_table",
    "write_result",
    "write_table",
]


def write_result(
    result, figures_dir: str | os.PathLike = FIGURES_DIR, data_dir: str | os.PathLike = DATA_DIR
) -> list[Path]:
    """Draw ``result`` and write ``<stem>.png|svg`` and ``<stem>.csv|json`` atomically."""
    import matplotlib.pyplot as plt

    from .plots.style import style

    fig = result.plot()
    try:
        with style():  # savefig.* and svg.hashsalt are read at save time
            paths = save_figure(fig, result.stem, figures_dir)
    finally:
        plt.close(fig)
    paths.append(
        write_csv(
            Path(data_dir) / f"{result.stem}.csv", result.columns(), parameters=_sidecar(result)
        )
    )
    return paths


def _sidecar(result) -> dict:
    """The result's parameters, and the configuration when it is not the paper's."""

    cfg = current().configuration
    if cfg.is_paper:
        return result.parameters
    values = {s: dict(k) for s, k in cfg.values.items()}
    return {**result.parameters, "config": {"name": cfg.name, "values": values}}


def write_table(result, data_dir: str | os.PathLike = DATA_DIR) -> list[Path]:
    """Write a table result as ``<stem>.csv|json`` and its Markdown ``<stem>.md``."""
    data_dir = Path(data_dir)
    csv = write_csv(data_dir / f"{result.stem}.csv", result.columns(), parameters=_sidecar(result))
    md = atomic_write_text(data_dir / f"{result.stem}.md", result.markdown())
    return [csv, md]


def _simulated(name: str) -> bool:
    """Whether an output belongs to Sec. 5 (the simulations and what consumes them)."""
    return node(name).section.startswith("Sec. 5")


def _write(
    names: list[str], index: dict[str, int], total: int, figures_dir, data_dir, progress, stream
) -> None:
    cache = results()
    for name in names:
        start = time.perf_counter()
        result = compute(name, cache)
        if OUTPUTS[name].files == "table":
            write_table(result, data_dir)
        else:
            write_result(result, figures_dir, data_dir)
        if progress:
            took = time.perf_counter() - start
            print(f"[{index[name]}/{total}] {name}: {took:.1f} s", file=stream, flush=True)


def _write_in_child(setup, names, index, total, figures_dir, data_dir, progress) -> None:
    from .setup import using

    _end_with_parent()
    with using(setup):
        _write(names, index, total, figures_dir, data_dir, progress, sys.stderr)


def _end_with_parent(poll_s: float = 0.5) -> None:
    """In a child process: exit as soon as the parent is gone (killed, even by SIGKILL), so no
    orphan goes on writing files after the command has ended."""
    import threading
    import time

    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(poll_s)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True, name="end-with-parent").start()


def refuse_committed(name: str, path: str | os.PathLike) -> None:
    """Refuse ``path`` if it is the committed ``figures/`` or ``data/`` or lies inside one:
    they hold the paper's set, so another configuration's outputs go elsewhere.

    Raises
    ------
    ValueError
        One line naming ``name``, the path as given and the committed folder.
    """
    target = Path(path).resolve()
    for folder in (FIGURES_DIR.resolve(), DATA_DIR.resolve()):
        if target == folder or target.is_relative_to(folder):
            where = "is" if target == folder else "is inside"
            raise ValueError(
                f"{name} {str(path)!r} {where} the committed {folder.name}/, which holds the "
                "paper's set: write another configuration's outputs elsewhere"
            )


def check_destinations(figures_dir, data_dir, paper: bool) -> tuple[Path, Path]:
    """The output folders, checked before any computing: each an existing folder or
    creatable, never an empty path, and never the committed ``figures/`` or ``data/`` for a
    configuration other than the paper's.

    Raises
    ------
    ValueError
        One line naming the folder and the reason.
    """
    out = []
    for name, folder in (("figures_dir", figures_dir), ("data_dir", data_dir)):
        if str(folder).strip() == "":
            raise ValueError(f"{name}: an empty path (would write into the current folder)")
        if not paper:
            refuse_committed(name, folder)
        out.append(writable_folder(name, folder))
    return out[0], out[1]


def run(
    only: Iterable[str] | None = None,
    *,
    figures_dir: str | os.PathLike = FIGURES_DIR,
    data_dir: str | os.PathLike = DATA_DIR,
    progress: bool = True,
    stream=None,
    jobs: int = 1,
    setup=None,
) -> list[str]:
    """Compute and write the outputs (:data:`DEFAULT_OUTPUTS`, or those named in ``only``).

    Prints one progress line per output with the time it took (to ``stream``, default
    stderr). With ``jobs=2`` the outputs that do not need the Sec. 5.1 simulation batch
    (Secs 2-4) are computed and written by a second process (``spawn``) while this one runs
    the simulation; the files are the same either way. Returns the names written, in paper
    order.

    ``setup`` (a :class:`tactstiff.setup.Setup`, a :class:`tactstiff.config.Config` or a
    TOML path; default the setup in force) computes the outputs for that hand, in this
    process; its sidecars record it.
    """
    from .setup import as_setup, using

    stream = sys.stderr if stream is None else stream
    if jobs not in (1, 2):
        raise ValueError(f"jobs must be 1 or 2 (got {jobs!r})")
    chosen = as_setup(setup)
    check_destinations(figures_dir, data_dir, chosen.configuration.is_paper)
    with using(chosen):
        return _run(only, figures_dir, data_dir, progress, stream, jobs, chosen)


def _run(only, figures_dir, data_dir, progress, stream, jobs, setup) -> list[str]:
    import multiprocessing

    wanted = list(DEFAULT_OUTPUTS) if only is None else list(dict.fromkeys(only))
    for name in wanted:
        if name not in OUTPUTS:
            raise ValueError(f"unknown output {name!r}; choose from {', '.join(OUTPUTS)}")
    names = [n for n in OUTPUTS if n in wanted]
    index = {n: i for i, n in enumerate(names, start=1)}
    side = [n for n in names if not _simulated(n)] if jobs == 2 else []
    main = [n for n in names if n not in side]
    child = None
    if side and main:
        args = (setup, side, index, len(names), str(figures_dir), str(data_dir), progress)
        child = multiprocessing.get_context("spawn").Process(target=_write_in_child, args=args)
        child.start()
    else:
        main = names
    threads = None
    if child is not None:  # one core each: the compiled kernel's threads would oversubscribe
        import numba

        threads = numba.get_num_threads()
        numba.set_num_threads(1)
    try:
        _write(main, index, len(names), figures_dir, data_dir, progress, stream)
    finally:
        if child is not None:
            child.join()
        if threads is not None:
            numba.set_num_threads(threads)
    if child is not None and child.exitcode != 0:
        raise RuntimeError(f"the second pipeline process failed (exit code {child.exitcode})")
    return names


README_START = "<!-- claims table: generated by `make readme` from tactstiff.claims -->"
README_END = "<!-- end of claims table -->"


def readme_table(text: str) -> str:
    """The generated claims table inside README ``text`` (between the two markers)."""
    start, end = text.find(README_START), text.find(README_END)
    if start < 0 or end < start:
        raise ValueError("README.md has no claims-table markers")
    return text[start + len(README_START) : end].strip("\n") + "\n"


def write_claims_table(path: str | os.PathLike, evaluations=None) -> Path:
    """Write the claims table (:func:`tactstiff.claims.markdown`) for this process's
    configuration into ``path``, atomically."""
    from . import claims

    head = f"# Claims for the {current().configuration.name} configuration\n\n"
    return atomic_write_text(path, head + claims.markdown(evaluations))


def write_readme_table(readme: str | os.PathLike | None = None, evaluations=None) -> Path:
    """Replace the README's claims table with :func:`tactstiff.claims.markdown` (atomically)."""
    from . import claims

    path = Path(ROOT / "README.md" if readme is None else readme)
    text = path.read_text(encoding="utf-8")
    readme_table(text)  # the markers must be there
    start = text.find(README_START) + len(README_START)
    end = text.find(README_END)
    table = claims.markdown(evaluations)
    new = text[:start] + "\n" + table + text[end:]
    if new != text:
        atomic_write_text(path, new)
    return path

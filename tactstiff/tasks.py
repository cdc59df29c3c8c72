"""Sweep tasks that carry their setup, so every worker computes for the caller's hand.

A Dask worker is another process: the setup in force in the caller
(:func:`tactstiff.setup.using`) does not reach it. So a point of a configured sweep carries the
configuration's overrides as canonical JSON under :data:`CONFIG_KEY` (and with it the cache
key, which is the points' identity), and the task computes with that configuration's setup in
force (:meth:`tactstiff.setup.Setup.from_config`), in the worker's own process; a point that
carries none computes for the paper's setup. A setup built in code, which no configuration
describes (:func:`carried`), travels with the function instead (:func:`evaluate_in`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from functools import cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .setup import Setup

CONFIG_KEY = "config"
"""The point key holding a non-paper configuration's overrides (canonical JSON)."""


def with_config(points: list[dict], cfg) -> list[dict]:
    """``points`` with ``cfg``'s overrides under :data:`CONFIG_KEY` (unchanged for the
    paper's configuration, whose points and cache stay as they were)."""
    if cfg.is_paper:
        return points
    text = json.dumps(
        {s: dict(k) for s, k in cfg.overrides.items() if k}, sort_keys=True, separators=(",", ":")
    )
    return [{**p, CONFIG_KEY: text} for p in points]


def carried(setup: Setup) -> bool:
    """True when ``setup`` is what its configuration describes, so that points can carry it
    (:func:`with_config`): the paper's, or one read from a configuration and not changed in
    code since."""
    from .setup import Setup

    return setup == Setup.from_config(setup.configuration)


@cache
def _setup_of(text: str | None) -> Setup:
    """The setup of a point's :data:`CONFIG_KEY` text (None: the paper's)."""
    from . import config
    from .setup import Setup

    cfg = config.paper() if text is None else config.from_mapping(json.loads(text), "sweep task")
    return Setup.from_config(cfg)


def _setup(point: Mapping) -> Setup:
    """The setup the point asks for (the paper's when it carries no configuration)."""
    return _setup_of(point.get(CONFIG_KEY))


def design_point(point: Mapping) -> dict:
    """:func:`tactstiff.design.evaluate` of ``point`` with the setup of the configuration it
    carries in force (the paper's when it carries none)."""
    from .design import evaluate
    from .setup import using

    with using(_setup(point)):
        return evaluate({k: v for k, v in point.items() if k != CONFIG_KEY})


def evaluate_in(setup: Setup, point: Mapping, *, limits: Mapping | None = None) -> dict:
    """:func:`tactstiff.design.evaluate` of ``point`` (and ``limits``) with ``setup`` in
    force: the sweep function of a setup the points cannot carry, or of known stiffness
    limits (``functools.partial(evaluate_in, setup, limits=...)``, which pickles to a
    worker with the setup)."""
    from .design import evaluate
    from .setup import using

    with using(setup):
        return evaluate(point, limits=limits)


def prepare_design(point: Mapping) -> str:
    """Load the compiled simulation loop once (compiling it into numba's on-disk cache on a
    new machine, about a minute), so that the design sweep's workers load it rather than
    all compiling at once: the first step of a sweep with ``hold``
    (:func:`tactstiff.sweep.run_sweep`'s ``prepare``), with the setup ``point`` carries in
    force, as :func:`design_point` would."""
    import time

    from .setup import using

    with using(_setup(point)):
        begin = time.perf_counter()
        from .simulation import make_trials, simulate

        simulate(make_trials("tactile_filtered", noise=False), duration=0.01)
        took = time.perf_counter() - begin
    state = "compiled (now cached on disk)" if took > 5 else "loaded from the on-disk cache"
    return f"the simulation loop {state} in {took:.1f} s; the other workers load it"

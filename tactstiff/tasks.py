"""Sweep tasks that carry their configuration, so every worker computes for the caller's hand.

A Dask worker is another process: the configuration in force in the caller
(:func:`tactstiff.config.use`) does not reach it. So a point of a configured sweep carries the
configuration's overrides as canonical JSON under :data:`CONFIG_KEY` (and with it the cache
key, which is the points' identity), and the task configures its process before it imports
anything that binds the parameters. A worker already bound to another configuration runs
the point in a fresh process configured for it (:func:`tactstiff.config.run_configured`).
This module imports no parameters itself (it is one of :mod:`tactstiff.config`'s
bound-free modules).
"""

from __future__ import annotations

import json
from collections.abc import Mapping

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


def _configure(point: Mapping):
    """The configuration the point asks for (the paper's when it carries none)."""
    from . import config

    text = point.get(CONFIG_KEY)
    return config.paper() if text is None else config.from_mapping(json.loads(text), "sweep task")


def design_point(point: Mapping) -> dict:
    """:func:`tactstiff.design.evaluate` of ``point`` under the configuration it carries."""
    from . import config

    cfg = _configure(point)
    if not config.same(cfg, config.active()):
        if config.modules_bound():
            return config.run_configured(cfg, "tactstiff.tasks", "design_point", (dict(point),))
        config.use(cfg)
    from .design import evaluate

    return evaluate({k: v for k, v in point.items() if k != CONFIG_KEY})


def prepare_design(point: Mapping) -> str:
    """Load the compiled simulation loop once (compiling it into numba's on-disk cache on a
    new machine, about a minute), so that the design sweep's workers load it rather than
    all compiling at once: the first step of a sweep with ``hold``
    (:func:`tactstiff.sweep.run_sweep`'s ``prepare``). The worker is configured as for
    ``point`` first, as :func:`design_point` would."""
    import time

    from . import config

    cfg = _configure(point)
    if not config.same(cfg, config.active()) and not config.modules_bound():
        config.use(cfg)
    begin = time.perf_counter()
    from .simulation import make_trials, simulate

    simulate(make_trials("tactile_filtered", noise=False), duration=0.01)
    took = time.perf_counter() - begin
    state = "compiled (now cached on disk)" if took > 5 else "loaded from the on-disk cache"
    return f"the simulation loop {state} in {took:.1f} s; the other workers load it"

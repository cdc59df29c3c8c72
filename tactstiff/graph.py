"""The study graph: every result the toolkit computes, by name, with what it needs.

Each :class:`Output` node names a study (the function that returns a frozen result) and the
nodes whose results it takes. :func:`compute` computes a node once per setup and process
(memoised per :func:`tactstiff.setup.current`), so the pipeline writing ``figures/`` and
``data/`` and the claims registry judging the paper's numbers read the same results: a
claim about the budget is the budget the pipeline wrote.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from .io import ROOT
from .setup import per_setup


@dataclass(frozen=True)
class Output:
    """One node of the pipeline.

    Attributes
    ----------
    name : str
        File stem of the output (or the name of an in-memory intermediate).
    study : str or callable
        ``"module:function"`` under :mod:`tactstiff` computing the result (imported lazily),
        or the function itself.
    needs : mapping of str to str
        Study keyword -> name of the node whose result it takes.
    files : {"figure", "table", "none"}
        ``figure``: ``<name>.png|svg`` and ``<name>.csv|json``; ``table``: ``<name>.csv|json``
        and ``<name>.md``; ``none``: an intermediate kept in memory.
    section : str
        The paper's section or figure.
    on_demand : bool
        Written only when named (``make sensitivity``: minutes of simulation), not by
        ``make figures``; the data check verifies its committed file another way
        (:mod:`tactstiff.reproducibility`).
    """

    name: str
    study: str | Callable[..., Any]
    needs: Mapping[str, str] = field(default_factory=dict)
    files: str = "figure"
    section: str = ""
    on_demand: bool = False

    def function(self) -> Callable[..., Any]:
        """The study function."""
        if callable(self.study):
            return self.study
        module, _, func = self.study.partition(":")
        return getattr(importlib.import_module(f"tactstiff.{module}"), func)


_NODES = (
    Output(
        "fig2_orientation_uncertainty",
        "studies.friction:orientation_uncertainty",
        section="Sec. 2, Fig. 2",
    ),
    Output(
        "sec3_stiffness_error_entries",
        "studies.stiffness:stiffness_error_entries",
        section="Sec. 3.2",
    ),
    Output("sec3_stiffness_coupling", "studies.stiffness:stiffness_coupling", section="Sec. 3.2"),
    Output(
        "sec3_serial_finger_coupling",
        "studies.stiffness:serial_finger_coupling",
        section="Sec. 3.2",
    ),
    Output("sec42_tactile_geometry", "studies.tactile:tactile_geometry", section="Sec. 4.2"),
    Output("sec42_tactile_frames", "studies.tactile:tactile_frames", section="Sec. 4.2"),
    Output("sec42_tactile_bias", "studies.tactile:tactile_bias", section="Sec. 4.2"),
    Output(
        "sec42_tactile_error_position", "studies.tactile:tactile_error_position", section="Sec. 4.2"
    ),
    Output(
        "sec42_tactile_error_sweeps", "studies.tactile:tactile_error_sweeps", section="Sec. 4.2"
    ),
    Output("sec42_tactile_schemes", "studies.tactile:tactile_schemes", section="Sec. 4.2"),
    Output("paper_runs", "simulation:paper_runs", files="none", section="Sec. 5.1"),
    Output(
        "fig5_grasp_no_tactile",
        "studies.simulation:grasp_no_tactile",
        needs={"run": "paper_runs"},
        section="Sec. 5.1, Fig. 5",
    ),
    Output(
        "fig6_grasp_tactile",
        "studies.simulation:grasp_tactile",
        needs={"run": "paper_runs"},
        section="Sec. 5.1, Fig. 6",
    ),
    Output("sec52_stiffness_vs_rate", "studies.stability:stiffness_vs_rate", section="Sec. 5.2"),
    Output(
        "touch_error", "tactile:orientation_error_from_touch", files="none", section="Sec. 3.3, 4.2"
    ),
    Output("hold_error", "studies.insertion:hold_errors", files="none", section="Sec. 5.1-5.2"),
    Output(
        "insertion_budget",
        "studies.insertion:insertion_budget",
        files="table",
        needs={"no_tactile": "fig5_grasp_no_tactile", "touch": "touch_error", "hold": "hold_error"},
        section="Sec. 5.2",
    ),
    Output(
        "sec52_tip_error",
        "studies.insertion:tip_error",
        needs={"budget": "insertion_budget"},
        section="Sec. 5.2",
    ),
    Output(
        "sec52_insertion_success",
        "studies.insertion:insertion_success",
        needs={"touch": "touch_error", "hold": "hold_error"},
        section="Sec. 5.2",
    ),
    Output(
        "sec5_sensitivity",
        lambda: sensitivity(),
        section="Sec. 5.1-5.2",
        on_demand=True,
    ),
    Output("readout_model", "studies.readout:readout_model", section="Sec. 5.2, 6"),
    Output(
        "design_robustness",
        "studies.design_robustness:design_robustness",
        section="Sec. 5.2, 6",
        on_demand=True,
    ),
    Output(
        "stiffness_limits",
        "simulation.stability:paper_stiffness_limits",
        files="none",
        section="Sec. 5.2",
    ),
    Output(
        "design_tradeoff",
        "studies.design:design_tradeoff_figure",
        needs={"limits": "stiffness_limits"},
        section="Sec. 5.2, 6",
    ),
)

SENSITIVITY_CACHE = ROOT / ".sweep" / "sensitivity"
"""The sensitivity study's resumable sweep cache (``make sensitivity``)."""


def sensitivity(**kwargs) -> Any:
    """The Sec. 5 sensitivity study (:func:`tactstiff.studies.sensitivity.sensitivity_study`)
    with its sweeps cached in :data:`SENSITIVITY_CACHE`."""
    from .studies.sensitivity import sensitivity_study

    return sensitivity_study(**{"cache_dir": SENSITIVITY_CACHE, **kwargs})


NODES: dict[str, Output] = {node.name: node for node in _NODES}
"""Every node of the pipeline, in paper order, by name."""

OUTPUTS: dict[str, Output] = {n: node for n, node in NODES.items() if node.files != "none"}
"""Every output, in paper order, by file stem."""

DEFAULT_OUTPUTS: dict[str, Output] = {n: o for n, o in OUTPUTS.items() if not o.on_demand}
"""The outputs ``make figures`` writes (all but the on-demand ones)."""


@per_setup
def results() -> dict[str, Any]:
    """This process's results of the nodes for the setup in force (filled by :func:`compute`)."""
    return {}


def compute(name: str, cache: dict[str, Any] | None = None) -> Any:
    """The result of node ``name``, computing what it needs first (memoised in ``cache``,
    default :func:`results`: once per setup and process)."""
    cache = results() if cache is None else cache
    if name not in cache:
        wanted = node(name)
        inputs = {kw: compute(dep, cache) for kw, dep in wanted.needs.items()}
        cache[name] = wanted.function()(**inputs)
    return cache[name]


def node(name: str) -> Output:
    """The node called ``name`` (``ValueError`` naming the outputs for an unknown name)."""
    try:
        return NODES[name]
    except KeyError:
        raise ValueError(f"unknown output {name!r}; choose from {', '.join(OUTPUTS)}") from None

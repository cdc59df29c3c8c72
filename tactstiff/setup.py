"""The setup a computation runs for: hand, object, sensor, contact, simulation and task.

A :class:`Setup` is immutable: the paper's by default (:data:`PAPER_SETUP`), built from a
TOML configuration (:meth:`Setup.load`, :meth:`Setup.from_config`) or in code
(:meth:`Setup.replace`). Every computation reads the setup in force at call time through one
accessor, :func:`current`; nothing binds a parameter at import. A setup is put in force for a
block with :func:`using` (a context variable, so two setups in one process, one after the
other or in two threads, each give their own answers), or as the process default with
:func:`set_default` (a notebook's parameters cell). Results computed once per setup are cached
per setup (:func:`per_setup`).

>>> from tactstiff import setup
>>> hand = setup.Setup.from_mapping({"hand": {"tip_radius_mm": 10.0}})
>>> with setup.using(hand):
...     round(setup.current().fingertip.contact_radius * 1e3, 3)
10.0
>>> round(setup.current().fingertip.contact_radius * 1e3, 3)
15.7
"""

from __future__ import annotations

import contextvars
import functools
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field, fields
from dataclasses import replace as _replace
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from . import params
from .params import (
    Contact,
    FingerLinkage,
    Fingertip,
    Hand,
    Insertion,
    Peg,
    SimulationModel,
    TactileArray,
    TactileModel,
)

if TYPE_CHECKING:
    from .config import Config

T = TypeVar("T")

_KINDS = {
    "fingertip": Fingertip,
    "tactile_array": TactileArray,
    "hand": Hand,
    "peg": Peg,
    "finger_linkage": FingerLinkage,
    "tactile_model": TactileModel,
    "simulation": SimulationModel,
    "insertion": Insertion,
    "contact": Contact,
}
"""Each part's class, by field name."""


@dataclass(frozen=True)
class Setup:
    """Every parameter a computation reads, SI (the paper's by default; Sec. 2-5).

    Attributes
    ----------
    fingertip : Fingertip
        The semi-cylindrical tips and their cover (Sec. 4.2).
    tactile_array : TactileArray
        The array's size, pitch and rates (Sec. 4.2, 5.2).
    hand : Hand
        The planar two-fingered hand (Sec. 5).
    peg : Peg
        The grasped peg and the slot (Sec. 5.2).
    finger_linkage : FingerLinkage
        The serial finger of the Sec. 3.2 comparison.
    tactile_model : TactileModel
        The sensor's read-out model (Sec. 4.2).
    simulation : SimulationModel
        The grasp-lift-rotate simulation (Sec. 5.1).
    insertion : Insertion
        The insertion task (Sec. 5.2).
    contact : Contact
        The fingertip-object contact.
    config : tactstiff.config.Config or None
        The configuration it was built from (None: the paper's); not part of equality.
    """

    fingertip: Fingertip = params.FINGERTIP
    tactile_array: TactileArray = params.TACTILE_ARRAY
    hand: Hand = params.HAND
    peg: Peg = params.PEG
    finger_linkage: FingerLinkage = params.FINGER_LINKAGE
    tactile_model: TactileModel = params.TACTILE_MODEL
    simulation: SimulationModel = params.SIMULATION
    insertion: Insertion = params.INSERTION
    contact: Contact = params.CONTACT
    config: Config | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name == "config":
                continue
            value = getattr(self, f.name)
            kind = _KINDS[f.name]
            if not isinstance(value, kind):
                raise TypeError(
                    f"Setup.{f.name} must be a tactstiff.params.{kind.__name__} "
                    f"(got {type(value).__name__})"
                )
        paper_parts = tuple(f.default for f in fields(self) if f.name != "config")
        if self.config is None and self.parameters() != paper_parts:
            _described(self)  # the ranges and cross-key rules of a configuration, once

    @property
    def configuration(self) -> Config:
        """The configuration it was built from; for a setup built in code, the one that
        describes it (:func:`tactstiff.config.from_setup`; the paper's for the paper's)."""
        from . import config

        if self.config is not None:
            return self.config
        return config.paper() if self.is_paper else _described(self)

    @property
    def is_paper(self) -> bool:
        """True when every parameter is the paper's."""
        return self == PAPER_SETUP

    def replace(self, **changes: object) -> Setup:
        """A copy with some parts replaced (``Setup.replace(peg=Peg(chamfer=1e-3))``)."""
        out = _replace(self, **changes)
        return out if self.config is None else _replace(out, config=None)

    def parameters(self) -> tuple[object, ...]:
        """The parameter objects, in field order (a disk cache's key)."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name != "config")

    @classmethod
    def from_config(cls, cfg: Config) -> Setup:
        """The setup of a loaded configuration (:func:`tactstiff.config.load`)."""
        from . import config

        objects = params.configured(config.parameter_targets(cfg))
        return cls(**{name.lower(): obj for name, obj in objects.items()}, config=cfg)

    @classmethod
    def load(cls, path: str | Path) -> Setup:
        """The setup of a TOML configuration file (:func:`tactstiff.config.load`)."""
        from . import config

        return cls.from_config(config.load(path))

    @classmethod
    def from_mapping(cls, data: Mapping, source: str = "<mapping>") -> Setup:
        """The setup of a configuration given as ``{section: {key: value}}``."""
        from . import config

        return cls.from_config(config.from_mapping(data, source))


PAPER_SETUP = Setup()
"""The paper's setup."""


@functools.cache
def _described(setup: Setup) -> Config:
    from . import config

    return config.from_setup(setup)


_CURRENT: contextvars.ContextVar[Setup] = contextvars.ContextVar("tactstiff_setup")
_DEFAULT = [PAPER_SETUP]  # the process default: one slot, set by set_default


def current() -> Setup:
    """The setup in force: the innermost :func:`using`, else the process default."""
    return _CURRENT.get(_DEFAULT[0])


def reference_name() -> str:
    """How labels name the hand and array in force: "the paper's", or "the configured" under
    any other setup (no paper label on another hand's figures)."""
    return "the paper's" if current().is_paper else "the configured"


def as_setup(value: Setup | Config | str | Path | None) -> Setup:
    """``value`` as a setup: a Setup, a loaded configuration, a TOML path, or None (the
    setup in force)."""
    from .config import Config

    if value is None:
        return current()
    if isinstance(value, Setup):
        return value
    if isinstance(value, Config):
        return Setup.from_config(value)
    if isinstance(value, (str, Path)):
        return Setup.load(value)
    raise TypeError(f"setup must be a Setup, a Config or a TOML path (got {type(value).__name__})")


@contextmanager
def using(value: Setup | Config | str | Path | None) -> Iterator[Setup]:
    """Put a setup in force for the block (None: keep the one in force)."""
    chosen = as_setup(value)
    token = _CURRENT.set(chosen)
    try:
        yield chosen
    finally:
        _CURRENT.reset(token)


def set_default(value: Setup | Config | str | Path | None) -> Setup:
    """Make a setup the process default (None: the paper's), as a notebook's parameters cell
    does; every later computation outside :func:`using` reads it."""
    chosen = PAPER_SETUP if value is None else as_setup(value)
    _DEFAULT[0] = chosen
    return chosen


def per_setup(function: Callable[..., T]) -> Callable[..., T]:
    """:func:`functools.cache` keyed by the setup in force as well as the arguments."""

    @functools.cache
    def cached(setup: Setup, *args, **kwargs):
        return function(*args, **kwargs)

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        return cached(current(), *args, **kwargs)

    wrapper.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
    wrapper.cache_info = cached.cache_info  # type: ignore[attr-defined]
    return wrapper

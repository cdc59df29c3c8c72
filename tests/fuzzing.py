"""The property-based fuzz harness shared by the ``test_fuzz_*`` modules.

Each public function (or CLI command) is described by a :class:`Spec`: a Hypothesis strategy
of valid values for each argument. A generated call corrupts none, some or all arguments with
values drawn from :func:`bad_values` (NaN, +-inf, huge, tiny, negative, zero, wrong types,
wrong shapes, empty arrays). The property:

* the call returns a finite result (every float in it, recursively through tuples, dataclasses
  and arrays), passing the spec's own ``check`` of the documented shape; or
* it raises ``ValueError`` or ``TypeError`` with a one-line message that names one of the
  function's arguments;

and in both cases no warning is emitted. Profiles (``tests/conftest.py``): ``ci`` is small and
derandomised (``make test``), ``fuzz`` is long and random (``make fuzz``).
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

CALLS = {"accepted": 0, "refused": 0}
"""How many generated inputs each outcome had in this session (printed by conftest)."""

BAD_SCALARS = (
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1e308,
    1e-308,
    -1e-308,
    0.0,
    -0.0,
    -1.0,
    2.5,
    2**63,
    -(2**63),
    10**12,
    "x",
    "1",
    None,
    True,
    1 + 1j,
)


def bad_values() -> st.SearchStrategy:
    """Values that are wrong for most arguments: non-finite, extreme, wrong type or shape."""
    return st.one_of(
        st.sampled_from(BAD_SCALARS),
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(-(2**70), 2**70),
        st.sampled_from(
            [
                np.empty(0),
                np.empty((0, 8, 8)),
                np.full(3, np.nan),
                np.ones((2, 3)),
                np.ones((3, 8)),
                [1.0, 2.0, 3.0],
                [],
                (),
                {},
                np.array(["a", "b"]),
            ]
        ),
    )


@dataclass(frozen=True)
class Spec:
    """One public callable and how to draw its arguments.

    Parameters
    ----------
    func : callable
        The function (or a lambda wrapping it; then give ``name`` and ``names``).
    valid : mapping of str to strategy
        A strategy of valid values for each keyword argument that is fuzzed.
    fixed : mapping of str to object
        Keyword arguments passed unchanged (e.g. a short duration for a slow simulation).
    check : callable, optional
        ``check(result, kwargs)`` asserting the documented shape or type of a result.
    weight : float
        Multiplier on the profile's ``max_examples`` (below 1 for slow functions).
    names : tuple of str
        Extra words an error message may use to name an argument (e.g. a CLI flag).
    finite : bool
        Whether every float in an accepted result must be finite.
    """

    func: Callable
    valid: Mapping[str, st.SearchStrategy]
    fixed: Mapping[str, object] = field(default_factory=dict)
    check: Callable | None = None
    weight: float = 1.0
    names: tuple[str, ...] = ()
    finite: bool = True
    name: str = ""

    @property
    def id(self) -> str:
        return self.name or getattr(self.func, "__qualname__", repr(self.func))

    def argument_names(self) -> set[str]:
        names = set(self.valid) | set(self.fixed) | set(self.names)
        try:
            names |= set(inspect.signature(self.func).parameters)
        except (TypeError, ValueError):
            pass
        return names

    def run(self) -> None:
        """Fuzz the function with the current profile's budget times ``weight``."""
        budget = max(1, round(settings.default.max_examples * self.weight))

        @settings(
            max_examples=budget,
            deadline=None,
            suppress_health_check=[
                HealthCheck.too_slow,
                HealthCheck.data_too_large,
                HealthCheck.filter_too_much,
            ],
        )
        @given(data=st.data())
        def fuzz(data):
            kwargs = draw_arguments(data, self.valid)
            call_and_check(self, {**self.fixed, **kwargs})

        fuzz()


def draw_arguments(data, valid: Mapping[str, st.SearchStrategy]) -> dict:
    """Draw every argument valid, then replace a drawn number of them by bad values."""
    names = list(valid)
    kwargs = {n: data.draw(valid[n], label=n) for n in names}
    n_bad = data.draw(st.integers(0, len(names)), label="how many bad")
    if n_bad:
        for n in data.draw(st.permutations(names), label="which bad")[:n_bad]:
            kwargs[n] = data.draw(bad_values(), label=f"bad {n}")
    return kwargs


def call_and_check(spec: Spec, kwargs: dict) -> None:
    """Call ``spec.func(**kwargs)`` and assert the property (see the module docstring)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            result = spec.func(**kwargs)
        except (ValueError, TypeError) as exc:
            message = str(exc)
            assert "\n" not in message.strip(), f"{spec.id}({kwargs!r}): multi-line: {message!r}"
            named = [n for n in spec.argument_names() if n in message]
            assert named, f"{spec.id}({kwargs!r}) raised a message naming no argument: {message!r}"
            CALLS["refused"] += 1
            return
    if spec.finite:
        assert_finite(result, f"{spec.id}({kwargs!r})")
    if spec.check is not None:
        spec.check(result, kwargs)
    CALLS["accepted"] += 1


def assert_finite(value, where: str, path: str = "result") -> None:
    """Assert every float inside ``value`` (recursively) is finite."""
    if isinstance(value, (bool, np.bool_, str, bytes, Enum)) or value is None:
        return
    if isinstance(value, (int, np.integer)):
        return
    if isinstance(value, (float, np.floating, complex, np.complexfloating)):
        assert np.isfinite(value), f"{where}: {path} = {value!r} is not finite"
        return
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            assert np.isfinite(value).all(), f"{where}: {path} has non-finite entries"
        elif value.dtype == object:
            for i, item in enumerate(value.flat):
                assert_finite(item, where, f"{path}[{i}]")
        return
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            assert_finite(getattr(value, f.name), where, f"{path}.{f.name}")
        return
    if isinstance(value, Mapping):
        for k, item in value.items():
            assert_finite(item, where, f"{path}[{k!r}]")
        return
    if isinstance(value, (tuple, list)):
        for i, item in enumerate(value):
            assert_finite(item, where, f"{path}[{i}]")
        return
    # Other objects (sympy expressions, callables) are not numeric results.


def reals(low: float, high: float) -> st.SearchStrategy:
    """Finite floats in ``[low, high]``."""
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


def arrays_of(
    elements: st.SearchStrategy, max_size: int = 4, min_size: int = 1
) -> st.SearchStrategy:
    """A scalar or a short 1-d array of ``elements``."""
    return st.one_of(
        elements, st.lists(elements, min_size=min_size, max_size=max_size).map(np.array)
    )


def fuzz_ids(specs) -> list[str]:
    return [s.id for s in specs]


# --- the command line ---------------------------------------------------------------------

BAD_TEXT = (
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e999",
    "1e-308",
    "0",
    "-0",
    "-1",
    "2.5",
    "abc",
    "",
    " ",
    "0x10",
    "1_000",
    "9223372036854775808",
    "99999999999999",
    "--",
    "--bogus",
    "é",
)


def bad_text() -> st.SearchStrategy:
    """Flag values a user might mistype: non-finite, extreme, not a number, another flag."""
    return st.one_of(
        st.sampled_from(BAD_TEXT),
        st.floats(allow_nan=True, allow_infinity=True).map(repr),
        st.integers(-(10**30), 10**30).map(str),
        st.text(max_size=6),
    )


def number_text(low: float, high: float) -> st.SearchStrategy:
    """A valid number flag value, as a user would type it."""
    return reals(low, high).map(lambda x: f"{x:.6g}")


@dataclass(frozen=True)
class Command:
    """One CLI command and how to draw its flags.

    ``flags`` maps each flag to a strategy of valid values (text); ``required`` flags are
    always given, the others sometimes; ``switches`` are boolean flags; ``min_bad`` forces
    that many flags to take bad values (for commands too slow to run on every draw).
    """

    name: str
    flags: Mapping[str, st.SearchStrategy]
    required: tuple[str, ...] = ()
    switches: tuple[str, ...] = ()
    fixed: tuple[str, ...] = ()
    min_bad: int = 0
    weight: float = 1.0

    @property
    def id(self) -> str:
        return self.name

    def run(self) -> None:
        budget = max(1, round(settings.default.max_examples * self.weight))

        @settings(
            max_examples=budget,
            deadline=None,
            suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        )
        @given(data=st.data())
        def fuzz(data):
            check_cli(self, self.draw(data))

        fuzz()

    def draw(self, data) -> list[str]:
        names = list(self.flags)
        given_ = [n for n in names if n in self.required or data.draw(st.booleans(), label=n)]
        n_bad = data.draw(st.integers(min(self.min_bad, len(given_)), len(given_)), label="bad")
        bad = set(data.draw(st.permutations(given_), label="which bad")[:n_bad])
        argv = [*self.name.split(), *self.fixed]
        for n in given_:
            strategy = bad_text() if n in bad else self.flags[n]
            argv += [n, data.draw(strategy, label=n)]
        for s in self.switches:
            if data.draw(st.booleans(), label=s):
                argv.append(s)
        return argv


def check_cli(command: Command, argv: list[str]) -> None:
    """Run ``tactstiff <argv>`` in-process; assert an answer or one line naming a flag."""
    import contextlib
    import io
    import re

    from tactstiff.__main__ import main

    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = main(argv)
    out, err = out.getvalue(), err.getvalue()
    where = f"tactstiff {' '.join(map(repr, argv))}"
    if status == 0:
        assert err == "", f"{where}: exit 0 with stderr {err!r}"
        assert out.strip(), f"{where}: exit 0 with no answer"
        assert not re.search(r"\b(nan|inf)\b", out, re.IGNORECASE), f"{where}: {out!r}"
        CALLS["accepted"] += 1
        return
    assert status == 2, f"{where}: exit {status}"
    assert out == "", f"{where}: exit 2 with stdout {out!r}"
    assert err.startswith("error: ") and err.count("\n") == 1, f"{where}: stderr {err!r}"
    flags = [*command.flags, *command.switches]
    assert any(f in err for f in flags), f"{where}: the error names no flag: {err!r}"
    CALLS["refused"] += 1

"""A hand, object, sensor and task configuration: the paper's analysis for another gripper.

A configuration is a TOML file (read with the standard library's :mod:`tomllib`) with the
sections ``[hand]``, ``[object]``, ``[sensor]``, ``[task]`` and ``[contact]``. Every key carries
its unit in its name (``tip_radius_mm``, ``scan_rate_hz``); a missing key takes the paper's
value, and an unknown key, a wrong type or an out-of-range value is refused with one line
naming the file, the key and the allowed range. ``python -m tactstiff config --write FILE``
writes the paper's configuration with a comment on every key (unit, section, *assumed*).

A loaded configuration becomes a :class:`tactstiff.setup.Setup` (:meth:`Setup.from_config`),
which a computation reads at call time (``with tactstiff.setup.using(cfg): ...``); nothing
here changes :mod:`tactstiff.params`, whose instances stay the paper's.

A key equal to the paper's value (as written by :func:`write`) leaves the paper's parameter
object untouched, so the paper's configuration reproduces the committed figures and data
byte for byte.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

KEY_DIGITS = 12
"""Significant digits of a written value (and of the comparison with the paper's)."""


@dataclass(frozen=True)
class Key:
    """One configuration key: its paper value, unit, range and the parameters it sets.

    ``targets`` are ``(constant, field, si_per_unit)`` of :mod:`tactstiff.params`
    (``si_per_unit`` 1e-3 for a ``_mm`` or ``_ms`` key, 1 otherwise); ``paper`` reads the paper's
    value, in the key's unit, from the paper's parameter objects.
    """

    section: str
    name: str
    kind: type
    low: float | None
    high: float | None
    unit: str
    doc: str
    paper: Callable[[], object]
    targets: tuple[tuple[str, str, float], ...]
    choices: tuple[str, ...] = ()
    open_low: bool = False

    def range_text(self) -> str:
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        kind = "an integer" if self.kind is int else "a number"
        lo = "(" if self.open_low else "["
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        return f"{kind} in {lo}{self.low:g}, {self.high:g}]{unit}"


def _p(const: str, attr: str, scale: float = 1.0):
    def paper():
        from . import params

        value = getattr(getattr(params, const), attr)
        return _display(value / scale) if isinstance(value, float) else value

    return paper


def _display(x: float) -> float:
    return float(f"{x:.{KEY_DIGITS}g}")


MM = 1e-3
MS = 1e-3

KEYS: tuple[Key, ...] = (
    # [hand]
    Key(
        "hand",
        "tip_radius_mm",
        float,
        3.0,
        200.0,
        "mm",
        "fingertip contact radius r_f (core + array + cover); Sec. 4.2",
        _p("FINGERTIP", "contact_radius", MM),
        (("FINGERTIP", "contact_radius", MM), ("SIMULATION", "tip_radius", MM)),
    ),
    Key(
        "hand",
        "finger_type",
        str,
        None,
        None,
        "",
        "finger kinematics of the Sec. 3 analysis: parallel-link (tip keeps its orientation) "
        "or serial 2R; Sec. 3.2, 4.1",
        _p("HAND", "finger_type"),
        (("HAND", "finger_type", 1.0),),
        choices=("parallel", "serial"),
    ),
    Key(
        "hand",
        "proximal_link_mm",
        float,
        10.0,
        500.0,
        "mm",
        "proximal link length; assumed (the paper gives the 10 cm workspace, Sec. 4.1)",
        _p("FINGER_LINKAGE", "proximal_length", MM),
        (("FINGER_LINKAGE", "proximal_length", MM),),
    ),
    Key(
        "hand",
        "distal_link_mm",
        float,
        10.0,
        500.0,
        "mm",
        "distal link length; assumed (as the proximal link)",
        _p("FINGER_LINKAGE", "distal_length", MM),
        (("FINGER_LINKAGE", "distal_length", MM),),
    ),
    Key(
        "hand",
        "servo_rate_hz",
        float,
        100.0,
        2000.0,
        "Hz",
        "hand controller servo rate; Sec. 5.2",
        _p("HAND", "servo_rate"),
        (("HAND", "servo_rate", 1.0),),
    ),
    Key(
        "hand",
        "stiffness_xy_n_per_m",
        float,
        1.0,
        1e5,
        "N/m",
        "Cartesian stiffness of each tip in x and y; assumed (the paper does not print it)",
        _p("SIMULATION", "k_xy"),
        (("SIMULATION", "k_xy", 1.0),),
    ),
    Key(
        "hand",
        "stiffness_theta_nm_per_rad",
        float,
        1e-3,
        100.0,
        "N m/rad",
        "commanded rotational stiffness of the object without touch; assumed (Sec. 5.1)",
        _p("SIMULATION", "k_theta"),
        (("SIMULATION", "k_theta", 1.0),),
    ),
    Key(
        "hand",
        "grasp_force_n",
        float,
        0.3,
        50.0,
        "N",
        "internal grasp force; assumed (the tactile array's nominal 2 N, Sec. 4.2): the "
        "simulated grasp and the force the tactile sensor model reads",
        _p("SIMULATION", "grasp_force"),
        (("SIMULATION", "grasp_force", 1.0), ("TACTILE_MODEL", "nominal_force", 1.0)),
    ),
    Key(
        "hand",
        "grasp_rise_time_s",
        float,
        1e-3,
        2.0,
        "s",
        "rise time of the grasp force ramp; assumed (its sensitivity is shown in chapter 04)",
        _p("SIMULATION", "grasp_rise_time"),
        (("SIMULATION", "grasp_rise_time", 1.0),),
    ),
    # [object]
    Key(
        "object",
        "width_mm",
        float,
        1.0,
        200.0,
        "mm",
        "width d of the flat parallel-sided handle the fingers hold; Sec. 4.1",
        _p("PEG", "handle_width", MM),
        (("PEG", "handle_width", MM), ("SIMULATION", "handle_width", MM)),
    ),
    Key(
        "object",
        "mass_kg",
        float,
        1e-3,
        10.0,
        "kg",
        "object mass; assumed (steel pin and aluminium handle, tipping force below 0.2 N)",
        _p("SIMULATION", "peg_mass"),
        (("SIMULATION", "peg_mass", 1.0),),
    ),
    Key(
        "object",
        "grasp_height_mm",
        float,
        5.0,
        500.0,
        "mm",
        "height of the grasp above the table; assumed (the 45 mm lever of Sec. 5.2)",
        _p("SIMULATION", "grasp_height", MM),
        (("SIMULATION", "grasp_height", MM),),
    ),
    Key(
        "object",
        "base_width_mm",
        float,
        1.0,
        200.0,
        "mm",
        "width of the base the object stands on; the 12.70 mm pin, Sec. 4.1",
        lambda: _display(2 * _p("SIMULATION", "base_half_width", MM)()),
        (("SIMULATION", "base_half_width", MM / 2),),
    ),
    # [sensor]
    Key(
        "sensor",
        "rows",
        int,
        2,
        64,
        "",
        "array elements around the circumference; Sec. 4.2",
        _p("TACTILE_ARRAY", "rows"),
        (("TACTILE_ARRAY", "rows", 1.0),),
    ),
    Key(
        "sensor",
        "cols",
        int,
        2,
        64,
        "",
        "array elements along the cylinder axis; Sec. 4.2",
        _p("TACTILE_ARRAY", "cols"),
        (("TACTILE_ARRAY", "cols", 1.0),),
    ),
    Key(
        "sensor",
        "pitch_mm",
        float,
        0.2,
        10.0,
        "mm",
        "element spacing; Sec. 4.2",
        _p("TACTILE_ARRAY", "pitch", MM),
        (("TACTILE_ARRAY", "pitch", MM), ("TACTILE_MODEL", "element_width", MM)),
    ),
    Key(
        "sensor",
        "cover_thickness_mm",
        float,
        0.1,
        20.0,
        "mm",
        "silicone cover over the array; Sec. 4.2 (the core shrinks to keep tip_radius_mm)",
        _p("FINGERTIP", "cover_thickness", MM),
        (("FINGERTIP", "cover_thickness", MM),),
    ),
    Key(
        "sensor",
        "scan_rate_hz",
        float,
        1.0,
        500.0,
        "Hz",
        "whole-array update rate; Sec. 4.2, 5.2",
        _p("TACTILE_ARRAY", "scan_rate"),
        (("TACTILE_ARRAY", "scan_rate", 1.0),),
    ),
    Key(
        "sensor",
        "improved_scan_rate_hz",
        float,
        1.0,
        500.0,
        "Hz",
        "the rate of the improved sensor system; Sec. 5.2",
        _p("TACTILE_ARRAY", "improved_scan_rate"),
        (("TACTILE_ARRAY", "improved_scan_rate", 1.0),),
    ),
    Key(
        "sensor",
        "processing_time_ms",
        float,
        0.0,
        100.0,
        "ms",
        "per-frame time outside the element scan of the paper's electronics; assumed (the "
        "paper gives only the rates; tactile.readout calibrates the element time on it)",
        _p("TACTILE_ARRAY", "processing_time", MS),
        (("TACTILE_ARRAY", "processing_time", MS),),
    ),
    Key(
        "sensor",
        "improved_processing_time_ms",
        float,
        0.0,
        100.0,
        "ms",
        "the same for the improved electronics (200 Hz); assumed",
        _p("TACTILE_ARRAY", "improved_processing_time", MS),
        (("TACTILE_ARRAY", "improved_processing_time", MS),),
    ),
    Key(
        "sensor",
        "adc_bits",
        int,
        6,
        16,
        "bits",
        "resolution of the element converter; assumed (typical of 1990s array scanners)",
        _p("TACTILE_MODEL", "adc_bits"),
        (("TACTILE_MODEL", "adc_bits", 1.0),),
    ),
    Key(
        "sensor",
        "full_scale_force_n",
        float,
        0.01,
        100.0,
        "N",
        "element force that reaches the converter's full scale; assumed (1 N per 2 mm "
        "element: the array's full-scale pressure)",
        _p("TACTILE_MODEL", "full_scale_force"),
        (("TACTILE_MODEL", "full_scale_force", 1.0),),
    ),
    Key(
        "sensor",
        "noise_counts",
        float,
        0.0,
        50.0,
        "ADC counts",
        "RMS read-out noise per element; assumed (1 count of the 8-bit converter). Or give "
        "it as a force, noise_mn = ... (mN rms per element; 1 count = full_scale_force_n / "
        "(2^adc_bits - 1 - the 25-count offset), 4.35 mN for the paper's array), not both",
        _p("TACTILE_MODEL", "noise_counts"),
        (("TACTILE_MODEL", "noise_counts", 1.0),),
    ),
    Key(
        "sensor",
        "threshold",
        float,
        0.0,
        0.95,
        "of the peak",
        "thresholded-centroid threshold; assumed (chosen in chapter 03)",
        _p("TACTILE_MODEL", "threshold"),
        (("TACTILE_MODEL", "threshold", 1.0),),
    ),
    # [task]
    Key(
        "task",
        "peg_diameter_mm",
        float,
        1.0,
        100.0,
        "mm",
        "peg diameter; Sec. 4.1",
        _p("PEG", "diameter", MM),
        (("PEG", "diameter", MM),),
    ),
    Key(
        "task",
        "clearance_mm",
        float,
        0.0,
        5.0,
        "mm",
        "diametral slot clearance; Sec. 4.1 (less than 0.01 mm)",
        _p("PEG", "clearance", MM),
        (("PEG", "clearance", MM),),
    ),
    Key(
        "task",
        "chamfer_mm",
        float,
        0.0,
        20.0,
        "mm",
        "chamfer width; Sec. 5.2",
        _p("PEG", "chamfer", MM),
        (("PEG", "chamfer", MM),),
    ),
    Key(
        "task",
        "lever_arm_mm",
        float,
        1.0,
        1000.0,
        "mm",
        "grasp-to-peg-tip distance; inferred from 6 deg -> 4.7 mm, Sec. 5.2",
        _p("INSERTION", "lever_arm", MM),
        (("INSERTION", "lever_arm", MM),),
    ),
    Key(
        "task",
        "positioning_error_mm",
        float,
        0.0,
        10.0,
        "mm",
        "bound on the tips' lateral position error; assumed (direct drive, Sec. 4.1)",
        _p("INSERTION", "positioning_error", MM),
        (("INSERTION", "positioning_error", MM),),
    ),
    Key(
        "task",
        "slot_friction",
        float,
        0.01,
        2.0,
        "",
        "peg-slot friction of the wedging check; assumed (oiled steel)",
        _p("INSERTION", "slot_friction"),
        (("INSERTION", "slot_friction", 1.0),),
    ),
    Key(
        "task",
        "success_target",
        float,
        0.5,
        0.9999,
        "",
        "first-attempt P(inserted) the task needs, by the lower end of its 95 % interval; "
        "assumed (the paper says the insertion succeeded): one target for every answer",
        _p("INSERTION", "success_target"),
        (("INSERTION", "success_target", 1.0),),
    ),
    # [contact]
    Key(
        "contact",
        "friction_coefficient",
        float,
        0.0,
        5.0,
        "",
        "fingertip-object friction mu; assumed: the value at which eqs 1-2 give Figure 2's "
        "10 deg bound for the handle and tips (Sec. 5.1)",
        lambda: _display(_paper_friction()),
        (("CONTACT", "friction", 1.0),),
        open_low=True,
    ),
)
"""Every configuration key, in the order :func:`write` writes them."""

SECTIONS = ("hand", "object", "sensor", "task", "contact")


def _paper_friction() -> float:
    """``mu`` at which eqs 1-2 give the paper's 10 deg for its handle and tips (the closed
    form of :func:`tactstiff.friction.paper_bound_friction`, without importing the models)."""
    from . import params

    d, r_f = params.PEG.handle_width, params.FINGERTIP.contact_radius
    return (1 + 2 * r_f / d) * math.tan(math.radians(params.PAPER.predicted_max_tilt_deg))


@dataclass(frozen=True)
class Config:
    """A validated configuration.

    Attributes
    ----------
    values : dict
        ``{section: {key: value}}`` of every key, in the keys' units (the paper's where the file
        is silent).
    overrides : dict
        The keys whose value differs from the paper's: ``{section: {key: value}}``.
    source : str
        The file it was read from (``"paper"`` for :func:`paper`).
    """

    values: Mapping[str, Mapping[str, object]]
    overrides: Mapping[str, Mapping[str, object]]
    source: str
    exact: bool = True

    @property
    def is_paper(self) -> bool:
        """True when every key has the paper's value (and, for the description of a setup
        built in code, every parameter the keys do not reach is the paper's too)."""
        return not any(self.overrides.values()) and self.exact

    @property
    def name(self) -> str:
        """A short name: the file's stem, or ``paper``."""
        return "paper" if self.source == "paper" else Path(self.source).stem

    def value(self, section: str, key: str) -> object:
        return self.values[section][key]


def _keys_of(section: str) -> list[Key]:
    return [k for k in KEYS if k.section == section]


def _check(key: Key, value, where: str) -> object:
    """The value of ``key`` from a file, checked; ``where`` names the file."""
    label = f"{where}: [{key.section}] {key.name}"
    if key.choices:
        if not isinstance(value, str) or value not in key.choices:
            raise ValueError(f"{label} must be {key.range_text()} (got {value!r})")
        return value
    if key.kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{label} must be {key.range_text()} (got {value!r})")
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{label} must be {key.range_text()} (got {_shown(value)})")
    try:
        x = float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise ValueError(f"{label} must be {key.range_text()} (got {_shown(value)})") from None
    bad = not math.isfinite(x) or x > key.high or (x <= key.low if key.open_low else x < key.low)
    if bad:
        raise ValueError(f"{label} must be {key.range_text()} (got {_shown(value)})")
    return int(value) if key.kind is int else x


def _shown(value: object, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters (a 400-digit number or a deep list)."""
    try:
        text = repr(value)
    except (RecursionError, ValueError):  # too deep, or an int too long for str()
        text = f"a {type(value).__name__}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def from_mapping(data: Mapping, source: str = "<mapping>") -> Config:
    """Validate a parsed configuration (``{section: {key: value}}``)."""
    where = source
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: a configuration is a table of sections (got {_shown(data)})")
    unknown = [s for s in data if s not in SECTIONS]
    if unknown:
        raise ValueError(
            f"{where}: unknown section [{unknown[0]}]; the sections are "
            + ", ".join(f"[{s}]" for s in SECTIONS)
        )
    data = _noise_as_counts(data, where)
    values: dict[str, dict[str, object]] = {}
    overrides: dict[str, dict[str, object]] = {}
    for section in SECTIONS:
        given = data.get(section, {})
        if not isinstance(given, Mapping):
            raise ValueError(f"{where}: [{section}] must be a table of keys (got {given!r})")
        keys = {k.name: k for k in _keys_of(section)}
        for name in given:
            if name not in keys:
                raise ValueError(
                    f"{where}: unknown key [{section}] {name}; the keys of [{section}] are "
                    + ", ".join(keys)
                )
        values[section], overrides[section] = {}, {}
        for name, key in keys.items():
            paper = key.paper()
            value = _check(key, given[name], where) if name in given else paper
            values[section][name] = value
            same = value == paper or (isinstance(value, float) and _display(value) == paper)
            if not same:
                overrides[section][name] = value
    _check_consistent(values, where)
    return Config(values, overrides, source)


NOISE_FORCE_KEY = "noise_mn"
"""The ``[sensor]`` key that gives the read-out noise as a force per element, mN rms."""


def _noise_as_counts(data: Mapping, where: str) -> Mapping:
    """``data`` with ``[sensor] noise_mn`` (a force per element) turned into ``noise_counts``
    at the converter's scale: full scale over the counts above the mean offset,
    ``full_scale_force_n / (2^adc_bits - 1 - offset_mean_counts)`` per count (the sensor
    model's :attr:`~tactstiff.params.TactileModel.counts_per_newton`)."""
    sensor = data.get("sensor")
    if not isinstance(sensor, Mapping) or NOISE_FORCE_KEY not in sensor:
        return data
    if "noise_counts" in sensor:
        raise ValueError(
            f"{where}: [sensor] gives both noise_counts and {NOISE_FORCE_KEY}: give the "
            "read-out noise one way"
        )
    keys = {k.name: k for k in _keys_of("sensor")}
    noise = sensor[NOISE_FORCE_KEY]
    if isinstance(noise, bool) or not isinstance(noise, (int, float)) or not noise >= 0:
        raise ValueError(
            f"{where}: [sensor] {NOISE_FORCE_KEY} must be a number >= 0 (mN rms per element; "
            f"got {noise!r})"
        )
    bits = _check(keys["adc_bits"], sensor.get("adc_bits", keys["adc_bits"].paper()), where)
    full = _check(
        keys["full_scale_force_n"],
        sensor.get("full_scale_force_n", keys["full_scale_force_n"].paper()),
        where,
    )
    from . import params

    offset = params.TACTILE_MODEL.offset_mean_counts
    counts = float(noise) * 1e-3 * (2 ** int(bits) - 1 - offset) / float(full)
    limit = keys["noise_counts"].high
    if counts > limit:
        raise ValueError(
            f"{where}: [sensor] {NOISE_FORCE_KEY} = {noise:g} mN is {counts:.3g} counts of the "
            f"{bits}-bit converter at {full:g} N full scale; at most {limit:g} counts"
        )
    rest = {k: v for k, v in sensor.items() if k != NOISE_FORCE_KEY}
    return {**data, "sensor": {**rest, "noise_counts": counts}}


def _check_consistent(values: Mapping[str, Mapping[str, object]], where: str) -> None:
    """Relations between keys: the tip must hold the array and its cover."""
    from . import params

    tip = values["hand"]["tip_radius_mm"]
    layers = values["sensor"]["cover_thickness_mm"] + params.FINGERTIP.sensor_thickness / MM
    if tip <= layers + 1.0:
        raise ValueError(
            f"{where}: [hand] tip_radius_mm must exceed the cover and array thickness plus a "
            f"1 mm core radius ({layers + 1.0:g} mm; got {tip:g})"
        )
    _check_sensor_fits(values, where)
    mass = float(values["object"]["mass_kg"])
    force = float(values["hand"]["grasp_force_n"])
    mu = float(values["contact"]["friction_coefficient"])
    gravity = params.SIMULATION.gravity
    if mass * gravity >= 2 * mu * force:
        raise ValueError(
            f"{where}: the grasp cannot lift the object: its weight [object] mass_kg x g = "
            f"{mass * gravity:.3g} N is not below 2 x [contact] friction_coefficient x [hand] "
            f"grasp_force_n = {2 * mu * force:.3g} N (both fingertips' friction at the grasp "
            "force); lower the mass or raise the grasp force or the friction"
        )


def _check_sensor_fits(values: Mapping[str, Mapping[str, object]], where: str) -> None:
    """The sensor's cross-key rules: the array fits on the tip, a contact shows through the
    cover, the grasp force is in the Hertz model's range on the tip, frames come no faster than
    the servo uses them, and a frame leaves time to scan."""
    from . import params

    hand, sensor = values["hand"], values["sensor"]
    sensing = float(hand["tip_radius_mm"]) - float(sensor["cover_thickness_mm"])
    arc = int(sensor["rows"]) * float(sensor["pitch_mm"])
    if arc > math.pi * sensing:
        raise ValueError(
            f"{where}: the array does not fit on the tip: [sensor] rows x pitch_mm = {arc:g} mm "
            f"of arc, more than half the sensing circumference, pi x ([hand] tip_radius_mm - "
            f"[sensor] cover_thickness_mm) = {math.pi * sensing:.3g} mm"
        )
    model = params.TACTILE_MODEL
    force, z = float(hand["grasp_force_n"]), float(sensor["cover_thickness_mm"]) * MM
    pitch, length = float(sensor["pitch_mm"]) * MM, model.contact_length
    # a line contact's largest element force through the cover: its whole width on one
    # element (F p / L), or the Flamant spread 2 F / (pi z L) over the element (p^2) when the
    # cover is thick beside the pitch
    peak = min(force * pitch / length, 2 * force * pitch**2 / (math.pi * z * length))
    if peak < model.detection_force:
        raise ValueError(
            f"{where}: no contact shows through the cover: at [hand] grasp_force_n = {force:g} N "
            f"the largest element force under [sensor] cover_thickness_mm = {z / MM:g} at "
            f"pitch_mm = {pitch / MM:g} is {peak:.3g} N, below the {model.detection_force:g} N "
            "detection force (a thinner cover, a coarser pitch or more force)"
        )
    radius = float(hand["tip_radius_mm"]) * MM
    top = model.max_contact_force(radius)
    if force > top:
        raise ValueError(
            f"{where}: [hand] grasp_force_n = {force:g} N spreads the Hertz contact on a "
            f"[hand] tip_radius_mm = {radius / MM:g} tip wider than half its radius (at most "
            f"{top:.3g} N for this tip and cover; the line-contact model holds no further)"
        )
    servo = float(hand["servo_rate_hz"])
    for key, time_key in (
        ("scan_rate_hz", "processing_time_ms"),
        ("improved_scan_rate_hz", "improved_processing_time_ms"),
    ):
        rate, processing = float(sensor[key]), float(sensor[time_key])
        if rate > servo:
            raise ValueError(
                f"{where}: [sensor] {key} = {rate:g} Hz is above [hand] servo_rate_hz = "
                f"{servo:g} Hz: the controller cannot use frames faster than it runs"
            )
        if processing >= 1000.0 / rate:
            raise ValueError(
                f"{where}: [sensor] {time_key} = {processing:g} ms leaves no time to scan at "
                f"{key} = {rate:g} Hz (a frame every {1000.0 / rate:.3g} ms)"
            )


MAX_CONFIG_BYTES = 64 * 1024
"""Largest configuration file read, bytes (the paper's file is about 5 kB; a larger one is
refused at once instead of parsed for a minute)."""


def load(path: str | Path) -> Config:
    """Read and validate a configuration file; one ``ValueError`` line on any problem."""
    path = Path(path)
    try:
        if path.is_file() and path.stat().st_size > MAX_CONFIG_BYTES:
            raise ValueError(
                f"{path}: {path.stat().st_size} bytes, more than a configuration's "
                f"{MAX_CONFIG_BYTES // 1024} kB"
            )
        text = path.read_bytes()
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the configuration ({exc.strerror})") from None
    try:
        data = tomllib.loads(text.decode("utf-8"))
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not UTF-8 text") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{path}: not a configuration (values nested too deep)") from None
    return from_mapping(data, str(path))


def paper() -> Config:
    """The paper's configuration (every key at the paper's value)."""
    return from_mapping({}, "paper")


def from_setup(setup) -> Config:
    """The configuration that describes a setup built in code (:class:`tactstiff.setup.Setup`):
    each key read back from the parameter it sets, checked by the rules of a file (ranges and
    cross-key rules: ``ValueError`` naming the key). Its ``exact`` is False when the setup
    differs from the paper's only in parameters no key reaches, so it is never taken for the
    paper's."""
    base = paper()
    values = {section: dict(keys) for section, keys in base.values.items()}
    for key in KEYS:
        const, attr, scale = key.targets[0]
        value = getattr(getattr(setup, const.lower()), attr)
        if value is None:  # the key's paper default (the friction of Figure 2's bound)
            continue
        values[key.section][key.name] = (
            _display(value / scale) if isinstance(value, float) else value
        )
    overrides = {
        section: {k: v for k, v in keys.items() if v != base.values[section][k]}
        for section, keys in values.items()
    }
    # the same range and cross-key rules as a file: a setup built in code is checked once, here
    checked = from_mapping(overrides, "Setup")
    exact = any(checked.overrides.values()) or setup.is_paper
    return Config(checked.values, checked.overrides, "<setup built in code>", exact=exact)


def _toml_value(value) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, int):
        return str(value)
    text = f"{value:.{KEY_DIGITS}g}"
    return text if any(c in text for c in ".en") else text + ".0"


def toml_text(config: Config | None = None) -> str:
    """The configuration as TOML, a comment on every key (unit, section, *assumed*)."""
    config = paper() if config is None else config
    lines = [
        "# tactstiff configuration: a hand, object, sensor and task for the analysis of",
        "# Son, Monteverde & Howe (1996). Keys carry their unit in the name; a missing key takes",
        "# the paper's value. Regenerate everything for it with",
        "#   python -m tactstiff figures --config THIS_FILE --out DIR",
    ]
    for section in SECTIONS:
        lines += ["", f"[{section}]"]
        for key in _keys_of(section):
            value = _toml_value(config.values[section][key.name])
            text = f"{key.doc}; {key.range_text()}{_plausible(key)}"
            lines += [*_wrap(text), f"{key.name} = {value}"]
    return "\n".join(lines) + "\n"


def _plausible(key: Key) -> str:
    """The plausible range and its source of an assumed parameter (``params.ASSUMED``)."""
    from . import params

    const, attr, scale = key.targets[0]  # the key's own parameter, not what follows from it
    try:
        a = params.assumption(const, attr)
    except KeyError:
        return ""
    unit = f" {key.unit}" if key.unit and key.unit != "1" else ""
    return f"; plausible {a.low / scale:g} to {a.high / scale:g}{unit} ({a.source})"


def _wrap(text: str, width: int = 94) -> list[str]:
    import textwrap

    return ["# " + line for line in textwrap.wrap(text, width)]


def write(path: str | Path, config: Config | None = None) -> Path:
    """Write a configuration file (default the paper's), atomically."""
    from .io import atomic_write_text

    return atomic_write_text(path, toml_text(config))


def same(a: Config, b: Config) -> bool:
    """True when two configurations set the same parameters."""
    return dict(a.overrides) == dict(b.overrides)


def parameter_targets(cfg: Config) -> dict[str, dict[str, float | int | str]]:
    """``{constant: {field: value in SI}}`` of the configuration's overrides."""
    out: dict[str, dict[str, float | int | str]] = {}
    for section, keys in cfg.overrides.items():
        for name, value in keys.items():
            key = next(k for k in KEYS if k.section == section and k.name == name)
            for const, attr, scale in key.targets:
                si = value * scale if isinstance(value, float) else value
                out.setdefault(const, {})[attr] = si
    return out

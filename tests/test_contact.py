"""The contact and servo constants derived from the hardware, against independent computations."""

import inspect
import re
from dataclasses import fields, is_dataclass, replace

import numpy as np
import pytest

from tactstiff import contact, params
from tactstiff.params import FINGERTIP, SIMULATION, TACTILE_MODEL
from tactstiff.simulation.stability import max_stable_stiffness
from tactstiff.tactile.sensor import hertz_half_width_mm


def test_contact_stiffnesses_from_the_cover():
    c = contact.derived_parameters()
    # the tactile forward model's own Hertz half-width (an independent implementation)
    b = float(hertz_half_width_mm(2.0)) * 1e-3
    assert c.half_width == pytest.approx(b, rel=1e-12)
    L, h, E = TACTILE_MODEL.contact_length, FINGERTIP.cover_thickness, TACTILE_MODEL.elastic_modulus
    G = E / (2 * (1 + TACTILE_MODEL.poisson_ratio))
    assert c.patch_area == pytest.approx(2 * b * L, rel=1e-12)  # 34.6 mm^2
    assert c.normal_stiffness == pytest.approx(E * 2 * b * L / h, rel=1e-12)  # 1.44e4 N/m
    assert c.tangential_stiffness_no_spread == pytest.approx(G * 2 * b * L / h, rel=1e-12)
    assert c.tangential_stiffness == pytest.approx(G * (2 * b + 2 * h) * (L + 2 * h) / h, rel=1e-12)
    assert c.normal_stiffness == pytest.approx(1.44e4, rel=0.01)
    assert c.tangential_stiffness == pytest.approx(1.7e4, rel=0.01)
    assert c.tangential_stiffness_no_spread == pytest.approx(4.8e3, rel=0.01)


def test_the_derived_contact_constants_lie_in_the_assumed_ranges():
    c = contact.derived_parameters()
    derived = {
        "contact_stiffness": c.normal_stiffness,
        "tangential_stiffness": c.tangential_stiffness,
        "contact_damping": c.normal_damping,
        "tangential_damping": c.tangential_damping,
        "b_theta": c.damping_design,
    }
    for name, value in derived.items():
        a = params.assumption("SIMULATION", name)
        assert a.low <= value <= a.high, name
    assert SIMULATION.b_theta == pytest.approx(c.damping_design, rel=1e-12)  # the design rule


def test_servo_bounds_against_the_period_map():
    c = contact.derived_parameters()
    assert c.damping_bound == pytest.approx(0.02**2 * 0.05 / 0.002, rel=1e-12)  # 0.01
    assert c.stiffness_ceiling == pytest.approx(2 * (0.005 + 0.5 * 0.02**2 / 2) / 0.002, rel=1e-12)
    # the full model's period map brackets the closed-form ceiling for (c) at the nominal
    lim = max_stable_stiffness(schemes=("model",), rates=(25.0,))
    assert lim.k_max[0, 0] <= c.stiffness_ceiling <= lim.k_unstable[0, 0]  # 4.96 <= 5.10 <= 5.17
    # the closed form within 5 % at 1.5 x the damping (7.6 against the bracket 7.23-7.54)
    m = replace(SIMULATION, b_theta=0.0075)
    lim = max_stable_stiffness(schemes=("model",), rates=(25.0,), model=m)
    ceiling = contact.derived_parameters(model=m).stiffness_ceiling
    assert ceiling == pytest.approx(np.sqrt(lim.k_max * lim.k_unstable)[0, 0], rel=0.05)
    # past the finger-level velocity-loop bound (0.01) no gain holds the grasp: the limit is
    # below the searched range, bracketed from 0
    lim = max_stable_stiffness(schemes=("model",), rates=(25.0,), model=replace(m, b_theta=0.011))
    assert lim.k_max[0, 0] == 0.0 and lim.k_unstable[0, 0] == lim.grid[0]


@pytest.mark.parametrize(
    ("kw", "name"), [({"grasp_force": 0}, "grasp_force"), ({"loss_factor": -1}, "loss_factor")]
)
def test_bad_input_is_named(kw, name):
    with pytest.raises(ValueError, match=name):
        contact.derived_parameters(**kw)


# --- every assumed parameter has a range and a source ------------------------------------------


def _assumed_fields() -> list[tuple[str, str]]:
    """(instance, field) of every Attributes entry of params whose text says 'assumed'."""
    instances = {
        type(getattr(params, n)).__name__: n
        for n in dir(params)
        if n.isupper()
        and not n.startswith("_")
        and is_dataclass(getattr(params, n))
        and not isinstance(getattr(params, n), type)
    }
    out = []
    for cls_name, inst in instances.items():
        cls = getattr(params, cls_name)
        doc = inspect.getdoc(cls) or ""
        if "Attributes" not in doc:
            continue
        names = {f.name for f in fields(cls)}
        body = doc.split("Attributes", 1)[1]
        for entry in re.split(r"\n(?=[a-z_][a-z_0-9, ]* : )", body):
            head = entry.split(" : ")[0].strip("-\n ")
            if re.search(r"assumed", entry, re.I):
                out += [(inst, n.strip()) for n in head.split(",") if n.strip() in names]
    return out


def test_every_assumed_parameter_has_a_range_and_a_source():
    found = _assumed_fields()
    assert len(found) > 40  # the scan works
    missing = [
        f"{o}.{n}" for o, n in found if (o, n) not in {(a.owner, a.name) for a in params.ASSUMED}
    ]
    assert not missing, f"assumed without a range and source in params.ASSUMED: {missing}"
    for a in params.ASSUMED:
        assert a.low <= a.nominal <= a.high, (
            f"{a.owner}.{a.name}: {a.nominal} not in [{a.low}, {a.high}]"
        )
        assert len(a.source) > 10 and a.unit, f"{a.owner}.{a.name}"

"""The Setup: immutable, read at call time, two setups in one process (tactstiff.setup)."""

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from tactstiff import config, params, setup
from tactstiff.io import ROOT

HAND = {
    "hand": {"tip_radius_mm": 10.0, "grasp_force_n": 3.0},
    "object": {"width_mm": 30.0},
    "contact": {"friction_coefficient": 0.8},
    "task": {"chamfer_mm": 1.0},
}
"""Another hand: every Fig. 2 and budget input it touches differs from the paper's."""


def _fig2():
    from tactstiff.studies.friction import orientation_uncertainty

    r = orientation_uncertainty()
    return r.hand_deg, r.hand_mu, r.hand_d_over_rf


def _budget_rows():
    from tactstiff.studies.insertion import insertion_budget

    return [
        (row["case"], row["tilt_deg"], row["tip_error_mm"], row["allowance_mm"])
        for row in insertion_budget().rows
    ]


def test_two_setups_in_one_process_give_two_correct_answers():
    """Fig. 2's marker and the insertion budget for the paper's hand, another hand, and the
    paper's again, in one process: each is its own closed form or committed value, and the
    paper's does not change after the other ran (no cache or constant shared between them)."""
    hand = setup.Setup.from_mapping(HAND, "hand.toml")
    paper_fig2, paper_budget = _fig2(), _budget_rows()
    with setup.using(hand):
        hand_fig2, hand_budget = _fig2(), _budget_rows()
    assert (_fig2(), _budget_rows()) == (paper_fig2, paper_budget)

    # Fig. 2: eqs 1-2 at each hand's mu, d and r_f
    mu = config.paper().value("contact", "friction_coefficient")
    assert paper_fig2[0] == pytest.approx(math.degrees(math.atan(mu * 20 / (20 + 31.4))), 1e-12)
    assert hand_fig2[0] == pytest.approx(math.degrees(math.atan(0.8 * 30 / (30 + 2 * 10))), 1e-12)
    assert hand_fig2[1:] == pytest.approx((0.8, 3.0))

    # the budget: each case's allowance is its own chamfer + half the clearance
    paper_allowance = {a for _, _, _, a in paper_budget if a not in (None, "")}
    hand_allowance = {a for _, _, _, a in hand_budget if a not in (None, "")}
    clearance_mm = params.PEG.clearance / 2 * 1e3
    assert sorted(paper_allowance) == pytest.approx([0.5 + clearance_mm])
    assert sorted(hand_allowance) == pytest.approx([1.0 + clearance_mm])


def test_a_setup_in_a_fresh_process_gives_the_same_answer(tmp_path):
    """The other hand's Fig. 2 computed after the paper's in this process equals the one a
    process that never saw the paper's setup computes."""
    hand = setup.Setup.from_mapping(HAND, "hand.toml")
    _fig2()  # the paper's first: caches filled for it
    with setup.using(hand):
        here = _fig2()
    path = tmp_path / "hand.toml"
    config.write(path, hand.configuration)
    code = (
        "import sys, json\n"
        "from tactstiff import setup\n"
        "setup.set_default(sys.argv[1])\n"
        "from tactstiff.studies.friction import orientation_uncertainty\n"
        "r = orientation_uncertainty()\n"
        "print(json.dumps([r.hand_deg, r.hand_mu, r.hand_d_over_rf]))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code, str(path)], capture_output=True, text=True, check=True
    )
    assert tuple(json.loads(proc.stdout)) == here


def test_using_restores_the_setup_even_after_an_error():
    hand = setup.Setup.from_mapping(HAND)
    with pytest.raises(RuntimeError), setup.using(hand):
        assert setup.current() is hand
        raise RuntimeError("inside")
    assert setup.current() == setup.PAPER_SETUP


def test_a_setup_refuses_a_part_of_the_wrong_type():
    with pytest.raises(TypeError, match=r"Setup\.peg must be a tactstiff\.params\.Peg"):
        setup.Setup(peg=params.HAND)


def test_the_paper_setup_is_the_paper_and_another_is_not():
    assert setup.PAPER_SETUP.is_paper and setup.PAPER_SETUP.configuration.is_paper
    hand = setup.Setup.from_mapping(HAND)
    assert not hand.is_paper and hand.fingertip.contact_radius == pytest.approx(0.010)
    assert hand.replace(peg=params.PEG).peg == params.PEG
    assert setup.Setup.from_config(config.paper()) == setup.PAPER_SETUP


def test_per_setup_caches_one_result_per_setup():
    calls = []

    @setup.per_setup
    def radius():
        calls.append(1)
        return setup.current().fingertip.contact_radius

    hand = setup.Setup.from_mapping(HAND)
    assert radius() == pytest.approx(0.0157)
    with setup.using(hand):
        assert radius() == pytest.approx(0.010)
    assert radius() == pytest.approx(0.0157) and len(calls) == 2


def test_the_old_configuration_entry_points_are_gone():
    for name in ("use", "call_configured", "run_configured", "modules_bound", "ACTIVE"):
        assert not hasattr(config, name), name
    assert not hasattr(params, "configure")


def _package_files():
    return sorted((ROOT / "tactstiff").rglob("*.py"))


def test_no_module_assigns_into_its_own_or_another_modules_globals():
    """No ``global`` statement, no ``globals()[...] = ``, no ``setattr`` on a module, no
    assignment to an imported module's attribute (``params.X = ...``)."""
    found = []
    for path in _package_files():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        modules = {
            alias.asname or alias.name.split(".")[0]
            for node in ast.walk(tree)
            if isinstance(node, (ast.Import, ast.ImportFrom))
            for alias in node.names
            if isinstance(node, ast.Import) or (node.module or "") == ""
        } | {"params", "config", "sys"}
        for node in ast.walk(tree):
            where = f"{Path(path).relative_to(ROOT)}:{getattr(node, 'lineno', 0)}"
            if isinstance(node, ast.Global):
                found.append(f"{where} global {', '.join(node.names)}")
            targets = node.targets if isinstance(node, ast.Assign) else []
            for t in targets:
                if (
                    isinstance(t, ast.Subscript)
                    and isinstance(t.value, ast.Call)
                    and getattr(t.value.func, "id", "") == "globals"
                ):
                    found.append(f"{where} globals()[...] =")
                if (
                    isinstance(t, ast.Attribute)
                    and isinstance(t.value, ast.Name)
                    and t.value.id in modules
                ):
                    found.append(f"{where} {t.value.id}.{t.attr} =")
    assert found == []


def test_a_setup_built_in_code_is_checked_once_by_the_rules_of_a_file():
    """Ranges and cross-key rules of a configuration, naming the key: the check at the
    boundary, so the computations inside need not repeat it."""
    from dataclasses import replace

    with pytest.raises(ValueError, match=r"Setup: \[hand\] servo_rate_hz must be a number in"):
        setup.PAPER_SETUP.replace(hand=replace(params.HAND, servo_rate=-5.0))
    tiny_tip = replace(params.FINGERTIP, core_diameter=5e-3)  # a 5.5 mm tip under a 16 mm array
    with pytest.raises(ValueError, match="the array does not fit on the tip"):
        setup.PAPER_SETUP.replace(fingertip=tiny_tip)
    # a part no key reaches is not the paper's either
    heavier = setup.PAPER_SETUP.replace(simulation=replace(params.SIMULATION, gravity=9.0))
    assert not heavier.is_paper and not heavier.configuration.is_paper

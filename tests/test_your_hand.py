"""Your own hand, end to end: `make report CONFIG=` (the pipeline of `figures --config`, the
claims and every chapter executed for the hand) for a hand that differs from the paper in
every section, a 100 Hz scan rate included, writes every output; no figure text or task/model
claim carries a paper label whose value is not this hand's; the claims are grouped."""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

HAND = """\
[hand]
tip_radius_mm = 10.0
finger_type = "serial"
proximal_link_mm = 80.0
distal_link_mm = 60.0
servo_rate_hz = 400.0
stiffness_xy_n_per_m = 400.0
stiffness_theta_nm_per_rad = 0.4
grasp_force_n = 3.0
grasp_rise_time_s = 0.005
[object]
width_mm = 30.0
mass_kg = 0.05
grasp_height_mm = 50.0
base_width_mm = 15.0
[sensor]
rows = 16
cols = 16
pitch_mm = 1.0
cover_thickness_mm = 2.0
scan_rate_hz = 100.0
improved_scan_rate_hz = 400.0
processing_time_ms = 1.5
improved_processing_time_ms = 0.5
adc_bits = 10
full_scale_force_n = 0.5
noise_mn = 1.5
threshold = 0.25
[task]
peg_diameter_mm = 10.0
clearance_mm = 0.02
chamfer_mm = 1.0
lever_arm_mm = 60.0
positioning_error_mm = 0.15
slot_friction = 0.15
success_target = 0.9
[contact]
friction_coefficient = 0.8
"""
"""Every configuration key away from the paper's value (the noise given as a force)."""

PAPER_LABELS = (
    "8 x 8",
    "2 mm elements",
    "2.00 mm",
    "15.7 mm",
    "0.5 mm chamfer",
    "44.96",
    "(a) at 25 Hz",
    "the paper's",
)
"""Phrases that name the paper's hand, array or task: none may label this hand's results."""

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.hand_flow  # about 2 minutes: `make test-hand`, not `make test`


@pytest.fixture(scope="module")
def hand_outputs(tmp_path_factory):
    """``make report CONFIG=hand.toml`` into a temporary folder, and ``claims --markdown``."""
    folder = tmp_path_factory.mktemp("your_hand")
    config = folder / "hand.toml"
    config.write_text(HAND)
    # one numba thread: the test shares the 2-core machine with the other test worker
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    report = subprocess.run(
        [
            *(sys.executable, "-m", "tactstiff.report"),
            *("--config", str(config), "--out", str(folder / "report")),
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
        env=env,
    )
    claims = subprocess.run(
        [sys.executable, "-m", "tactstiff", "claims", "--config", str(config), "--markdown"],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
        env=env,
    )
    return report, folder / "report" / "hand", claims


def _figure_texts(svg: Path) -> list[str]:
    """The text of a figure (titles, labels, legends, notes): the SVG's text comments."""
    return re.findall(r"<!-- (.*?) -->", svg.read_text(encoding="utf-8"))


def _claim_rows(claims_md: str) -> dict[str, list[list[str]]]:
    """The claims table's rows, by group heading."""
    groups: dict[str, list[list[str]]] = {}
    current = ""
    for line in claims_md.splitlines():
        if line.startswith("**"):
            current = line.strip("*")
            groups[current] = []
        elif line.startswith("| ") and not line.startswith("| Sec."):
            groups[current].append([c.strip() for c in line.strip("|").split(" | ")])
    return groups


def test_the_whole_flow_writes_every_output(hand_outputs):
    from tactstiff import pipeline

    report, out, claims = hand_outputs
    assert report.returncode == 0, report.stdout[-3000:] + report.stderr[-3000:]
    assert claims.returncode == 0, claims.stderr[-2000:]
    generated = out / "generated"
    for stem in pipeline.DEFAULT_OUTPUTS:
        assert (generated / "data" / f"{stem}.csv").is_file(), stem
        if pipeline.OUTPUTS[stem].files == "figure":
            assert (generated / "figures" / f"{stem}.png").is_file(), stem
    chapters = sorted(p.name for p in out.glob("0*.html"))
    assert len(chapters) == len(list((ROOT / "notebooks").glob("*.ipynb"))), chapters
    assert "paper's setup only" in (out / "index.html").read_text(encoding="utf-8")


def test_no_figure_carries_a_paper_label(hand_outputs):
    _, out, _ = hand_outputs
    figures = out / "generated" / "figures"
    found = [
        f"{svg.name}: {text!r}"
        for svg in sorted(figures.glob("*.svg"))
        for text in _figure_texts(svg)
        if any(label in text for label in PAPER_LABELS)
    ]
    assert not found, "\n".join(found)
    fig6 = " ".join(_figure_texts(figures / "fig6_grasp_tactile.svg"))
    assert "scheme (a) at 100 Hz" in fig6


def test_claims_separate_reproduction_model_checks_and_task_verdicts(hand_outputs):
    _, _, claims = hand_outputs
    groups = _claim_rows(claims.stdout)
    reproduction, model, task = (
        next(rows for heading, rows in groups.items() if heading.startswith(word))
        for word in ("Reproduction", "Model checks", "Task verdicts")
    )
    # the paper's numbers are not judged for another hand
    assert reproduction and all(row[5] == "paper's setup only" for row in reproduction)
    # every model check holds for this hand too (absolute floors where a relative test
    # degenerates: the 1 mm pitch under a 2.4 mm cover leaves a bias of nanometres)
    assert model and all(row[5] == "agrees" for row in model), [r[1] for r in model]
    # task verdicts are judged, with this hand's values (none recorded as a departure)
    assert task and all(row[5] in ("passes", "FAILS") for row in task)
    labelled = [
        f"{row[1]} | {row[3]} | {row[4]}"
        for row in model + task
        if any(label in " ".join((row[1], row[3], row[4])) for label in PAPER_LABELS)
    ]
    assert not labelled, "\n".join(labelled)
    # the limiting tilt of this hand, eqs 1-2: atan(0.8 * 30 / (30 + 2 * 10)) = 25.64 deg
    tilt = math.degrees(math.atan(0.8 * 30 / 50))
    assert round(tilt, 2) == 25.64
    marker = next(row for row in model if "limiting tilt" in row[1] and "marker" in row[1])
    assert f"{tilt:.4f} deg" in marker[3]
    inserts = next(row for row in task if "brings the peg in" in row[1])
    assert "tactile at 100 Hz" in inserts[1] and "> 0.9" in inserts[4]

"""The hand configuration: the paper's file, refusals, and another hand end to end."""

import filecmp
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from tactstiff import config, params, setup
from tactstiff.__main__ import main
from tactstiff.io import ROOT

HAND_EDITS = {"tip_radius_mm": "10.0", "width_mm": "30.0", "friction_coefficient": "0.8"}


def _written(tmp_path, edits=None, name="hand.toml") -> Path:
    path = tmp_path / name
    assert main(["config", "--write", str(path)]) == 0
    if edits:
        lines = []
        for line in path.read_text().splitlines():
            key = line.split(" = ")[0]
            lines.append(f"{key} = {edits[key]}" if key in edits else line)
        path.write_text("\n".join(lines) + "\n")
    return path


def test_the_written_paper_configuration_is_the_paper(tmp_path, capsys):
    cfg = config.load(_written(tmp_path, name="paper.toml"))
    assert cfg.is_paper and cfg.values == config.paper().values
    assert math.isclose(cfg.value("contact", "friction_coefficient"), 0.4531603404, rel_tol=1e-9)
    text = (tmp_path / "paper.toml").read_text()
    assert "assumed" in text and "Sec. 4.2" in text and "[contact]" in text


def test_the_paper_configuration_is_the_paper_setup():
    # so `figures --config paper.toml` runs exactly the code and numbers of `make figures`
    chosen = setup.Setup.from_config(config.paper())
    assert chosen == setup.PAPER_SETUP and chosen.is_paper
    for part in chosen.parameters():
        assert part in vars(params).values()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[hand]\ntip_radus_mm = 10\n", r"unknown key \[hand\] tip_radus_mm; the keys of"),
        ("[hand]\ntip_radius_mm = -1\n", r"\[hand\] tip_radius_mm must be a number in \[3, 200\]"),
        ('[object]\nwidth_mm = "wide"\n', r"\[object\] width_mm must be a number in"),
        ("[sensor]\nrows = 8.5\n", r"\[sensor\] rows must be an integer in \[2, 64\]"),
        ("[gripper]\nx = 1\n", r"unknown section \[gripper\]"),
        ("[hand\n", r"not valid TOML"),
        ("[hand]\ntip_radius_mm = 3.5\n", r"must exceed the cover and array thickness"),
    ],
)
def test_a_bad_configuration_is_one_line_naming_the_key(tmp_path, capsys, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    argv = ["limit", "--mu", "1", "--width", "20", "--tip-radius", "20", "--config", str(path)]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith(f"error: tactstiff: --config: {path}: ")
    assert __import__("re").search(message, captured.err)


def test_another_hand_moves_the_figure_2_marker_to_its_closed_form(tmp_path):
    cfg = config.load(_written(tmp_path, HAND_EDITS))
    assert set(cfg.overrides["hand"]) == {"tip_radius_mm"}
    from tactstiff.studies.friction import orientation_uncertainty

    with setup.using(cfg):
        result = orientation_uncertainty()
    mu, d, r_f = 0.8, 30.0, 10.0
    assert result.hand_deg == pytest.approx(
        math.degrees(math.atan(mu * d / (d + 2 * r_f))), abs=1e-9
    )
    assert (result.hand_mu, result.hand_d_over_rf) == pytest.approx((0.8, 3.0))


def test_figures_for_another_hand_go_to_out_and_record_it(tmp_path):
    path = _written(tmp_path, HAND_EDITS)
    out = tmp_path / "out"
    before = _tracked_outputs_status()
    argv = ["figures", "--config", str(path), "--out", str(out), "--only"]
    assert main([*argv, "fig2_orientation_uncertainty", "--quiet"]) == 0
    sidecar = json.loads((out / "data" / "fig2_orientation_uncertainty.json").read_text())
    values = sidecar["parameters"]["config"]["values"] if "parameters" in sidecar else None
    values = values or sidecar["config"]["values"]
    assert (
        values["hand"]["tip_radius_mm"] == 10.0 and values["contact"]["friction_coefficient"] == 0.8
    )
    assert _tracked_outputs_status() == before  # figures/ and data/ untouched


def test_figures_for_another_hand_without_out_is_refused(tmp_path, capfd):
    path = _written(tmp_path, HAND_EDITS)
    assert main(["figures", "--config", str(path), "--only", "fig2_orientation_uncertainty"]) == 2
    assert "needs --out DIR" in capfd.readouterr().err


def test_the_paper_configuration_reproduces_committed_files(tmp_path):
    path = _written(tmp_path, name="paper.toml")
    stems = ["fig2_orientation_uncertainty", "sec3_stiffness_error_entries", "sec42_tactile_frames"]
    out = tmp_path / "out"
    argv = ["figures", "--config", str(path), "--out", str(out), "--quiet", "--only", *stems]
    assert main(argv) == 0
    for stem in stems:
        for sub, suffixes in (("figures", (".png", ".svg")), ("data", (".csv", ".json"))):
            for suffix in suffixes:
                name = f"{stem}{suffix}"
                assert filecmp.cmp(out / sub / name, ROOT / sub / name, shallow=False), name


def _tracked_outputs_status() -> str:
    proc = subprocess.run(
        ["git", "status", "--porcelain", "--", "figures", "data"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    return proc.stdout if proc.returncode == 0 else sys.platform


def test_the_configured_finger_type_is_the_stiffness_error_default(tmp_path, capfd):
    path = tmp_path / "serial.toml"
    path.write_text('[hand]\nfinger_type = "serial"\n')
    argv = ["stiffness-error", "--tilt", "5", "--tip-radius", "15", "--width", "20"]
    assert main([*argv, "--config", str(path)]) == 0
    assert "serial finger" in capfd.readouterr().out.splitlines()[0]
    assert main(argv) == 0
    assert "parallel finger" in capfd.readouterr().out.splitlines()[0]


def test_the_noise_can_be_given_as_a_force_per_element():
    # 1 count = full scale over the counts above the 25-count offset: 1 N / 230 = 4.35 mN for
    # the paper's converter, the sensor model's counts_per_newton
    c = config.from_mapping(
        {"sensor": {"noise_mn": 1000 / params.TACTILE_MODEL.counts_per_newton}}, "t"
    )
    assert c.values["sensor"]["noise_counts"] == pytest.approx(1.0, rel=1e-12)
    c = config.from_mapping(
        {"sensor": {"noise_mn": 1.5, "adc_bits": 10, "full_scale_force_n": 0.5}}, "t"
    )
    assert c.values["sensor"]["noise_counts"] == pytest.approx(
        1.5e-3 * (1023 - 25) / 0.5, rel=1e-12
    )
    with pytest.raises(ValueError, match="both noise_counts and noise_mn"):
        config.from_mapping({"sensor": {"noise_mn": 1.0, "noise_counts": 1.0}}, "t")
    with pytest.raises(ValueError, match=r"noise_mn = 1000 mN is 230 counts .* at most 50"):
        config.from_mapping({"sensor": {"noise_mn": 1000}}, "t")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        # 64 x 64 at 10 mm on a 10 mm tip: 640 mm of array on a 23 mm half circumference
        (
            {"hand": {"tip_radius_mm": 10.0}, "sensor": {"rows": 64, "pitch_mm": 10.0}},
            "the array does not fit on the tip",
        ),
        # a 14 mm cover on the 15.7 mm tip: 1.7 mm of sensing radius, 5.3 mm of half circumference
        (
            {"hand": {"tip_radius_mm": 15.7}, "sensor": {"cover_thickness_mm": 14.0}},
            "the array does not fit on the tip",
        ),
        # a 14 mm cover on a 40 mm tip: 2 F p^2 / (pi z L) = 0.036 N per element, below 0.04 N
        (
            {"hand": {"tip_radius_mm": 40.0}, "sensor": {"cover_thickness_mm": 14.0}},
            "no contact shows through the cover",
        ),
        ({"sensor": {"scan_rate_hz": 500.0}, "hand": {"servo_rate_hz": 100.0}}, "servo_rate_hz"),
        # 45 N on the paper's tip: Hertz half-width 8.2 mm, more than half the 15.7 mm radius
        ({"hand": {"grasp_force_n": 45.0}}, "spreads the Hertz contact"),
        # 30 N on a 10 mm tip: the limit scales with the radius, 41.1 x 10 / 15.7 = 26.2 N
        (
            {"hand": {"tip_radius_mm": 10.0, "grasp_force_n": 30.0}, "sensor": {"pitch_mm": 1.0}},
            r"at most 26.2 N",
        ),
        (
            {"sensor": {"improved_scan_rate_hz": 500.0, "improved_processing_time_ms": 2.0}},
            "leaves no time to scan",
        ),
    ],
)
def test_physically_impossible_sensors_are_refused_at_load(data, message):
    with pytest.raises(ValueError, match=message) as err:
        config.from_mapping(data, "hand.toml")
    assert str(err.value).startswith("hand.toml: ") and "\n" not in str(err.value)


def test_the_paper_and_the_test_hand_pass_the_cross_key_rules():
    # the paper: 16 mm of arc on a 41.8 mm half circumference; 0.21 N per element >= 0.04 N
    config.paper()
    config.from_mapping(
        {
            "hand": {"tip_radius_mm": 10.0, "grasp_force_n": 3.0},
            "sensor": {"rows": 16, "cols": 16, "pitch_mm": 1.0, "scan_rate_hz": 100.0},
        },
        "hand.toml",
    )

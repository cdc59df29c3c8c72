"""Fuzz every CLI command: an answer with no NaN, or one stderr line naming the flag, exit 2.

The simulation command runs a full Figure 5 trial (seconds), so it is drawn with at least one
bad flag; its valid runs are covered by ``tests/test_cli.py``.
"""

import pytest
from fuzzing import Command, fuzz_ids, number_text
from hypothesis import strategies as st

from tactstiff.simulation import SENSING
from tactstiff.tactile import SCHEMES

UNITS = st.sampled_from(["mm", "cm", "m", "in"])
SEED = st.integers(0, 2**63 - 1).map(str)

COMMANDS = [
    Command(
        "limit",
        {
            "--mu": number_text(0, 5),
            "--width": number_text(1, 100),
            "--tip-radius": number_text(0, 100),
            "--units": UNITS,
        },
        required=("--mu", "--width", "--tip-radius"),
        weight=3,
    ),
    Command(
        "stiffness-error",
        {
            "--tilt": number_text(-30, 30),
            "--tip-radius": number_text(1, 50),
            "--width": number_text(1, 50),
            "--assumed-tilt": number_text(-30, 30),
            "--convention": st.sampled_from(["rigid", "paper"]),
            "--finger": st.sampled_from(["parallel", "serial"]),
            "--decimals": st.integers(0, 12).map(str),
            "--units": UNITS,
        },
        required=("--tilt", "--tip-radius", "--width"),
        weight=4,
    ),
    Command(
        "locate",
        {
            "--arc": number_text(-10, 10),
            "--axial": number_text(-10, 10),
            "--force": number_text(0, 20),
            "--scheme": st.sampled_from(list(SCHEMES)),
            "--threshold": number_text(0, 0.95),
            "--seed": SEED,
        },
        required=("--arc", "--axial", "--force"),
        switches=("--no-noise",),
        weight=4,
    ),
    Command(
        "touch-error",
        {
            "--scheme": st.sampled_from(list(SCHEMES)),
            "--n": st.integers(1, 200).map(str),
            "--seed": SEED,
        },
        switches=("--no-noise",),
        weight=2,
    ),
    Command(
        "stiffness-limit",
        {
            "--scheme": st.sampled_from(["tactile_filtered", "tactile_interpolated", "model"]),
            "--rate": st.sampled_from(["25", "100", "200", "500"]),
        },
        weight=1,
    ),
    Command(
        "budget",
        {
            "--tilt": number_text(-30, 30),
            "--diameter": number_text(5, 20),
            "--clearance": number_text(0, 0.1),
            "--chamfer": number_text(0, 1),
            "--lever-arm": number_text(10, 100),
            "--slot-friction": number_text(0.05, 1),
            "--positioning-error": number_text(0, 1),
            "--units": UNITS,
        },
        required=("--tilt",),
        weight=4,
    ),
    Command(
        "simulate",
        {
            "--sensing": st.sampled_from(list(SENSING)),
            "--gain": number_text(0.05, 2),
            "--rate": st.sampled_from(["25", "200"]),
            "--seed": SEED,
        },
        fixed=("--quiet",),
        switches=("--no-noise",),
        min_bad=1,
        weight=2,
    ),
    Command(
        "figures",
        {
            "--only": st.sampled_from(["no_such_output", "fig2", "*"]),
            "--jobs": st.sampled_from(["1", "2"]),
            "--out": st.just("/nonexistent/dir"),
        },
        required=("--only",),
        fixed=("--quiet",),
        min_bad=0,
    ),
]


@pytest.mark.parametrize("command", COMMANDS, ids=fuzz_ids(COMMANDS))
def test_fuzz(command):
    command.run()

"""Seeds from identities that survive rounding, and tests that assert physics, not ulps."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest

from tactstiff import budget, friction, seeds
from tactstiff.sweep import point_seed

ROOT = Path(__file__).resolve().parents[1]


def _ulp_neighbours(x: float) -> list[float]:
    return [np.nextafter(x, np.inf), np.nextafter(x, -np.inf)]


def test_rounded_keeps_ten_digits_and_folds_negative_zero():
    assert seeds.rounded(0.1 + 0.2) == 0.3  # exact: the rounding's documented result
    assert str(seeds.rounded(-0.0)) == "0.0"
    assert repr(seeds.rounded(1.23456789012345)) == "1.23456789"


def test_identity_seed_is_the_same_one_ulp_away_and_differs_at_the_tenth_digit():
    mu = float(friction.friction_for_orientation(10, 20, 15.7))
    base = seeds.identity_seed("insertion", mu, 1.27)
    for m in _ulp_neighbours(mu):
        assert seeds.identity_seed("insertion", m, 1.27) == base
    assert seeds.identity_seed("insertion", mu * (1 + 1e-8), 1.27) != base
    # 1, 1.0 and True stay different identities
    assert len({seeds.identity_seed(1), seeds.identity_seed(1.0), seeds.identity_seed(True)}) == 3


def test_a_one_ulp_change_of_mu_gives_the_identical_success_rate():
    mu = float(friction.friction_for_orientation(10, 20, 15.7))
    for tactile in (False, True):
        ref = budget.success_rate(mu, tactile=tactile, trials=20_000, seed=3)
        for m in _ulp_neighbours(mu):
            got = budget.success_rate(m, tactile=tactile, trials=20_000, seed=3)
            assert int(got.successes) == int(ref.successes)
            np.testing.assert_array_equal(got.low, ref.low)
            np.testing.assert_array_equal(got.high, ref.high)


def test_a_one_ulp_change_of_a_sweep_point_gives_the_same_seed():
    point = {"rows": 8, "cols": 8, "chamfer_mm": 0.5, "lever_arm_mm": 44.96383}
    base = point_seed(point, salt=2)
    for x in _ulp_neighbours(44.96383):
        assert point_seed({**point, "lever_arm_mm": x}, salt=2) == base


# --- no seed from float bits, no == on computed floats ----------------------------------------

_FLOAT_BITS = re.compile(r"\.view\(\s*np\.u?int(32|64)\s*\)|\.tobytes\(\)|struct\.pack")


def test_no_seed_in_the_package_is_built_from_float_bits():
    offenders = []
    for path in sorted((ROOT / "tactstiff").rglob("*.py")):
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            if _FLOAT_BITS.search(line):
                offenders.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not offenders, "float bits reinterpreted (seed or hash from a float's bits):\n" + (
        "\n".join(offenders)
    )


def _float_literal(node: ast.AST) -> float | None:
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        node = node.operand
    if isinstance(node, ast.Constant) and isinstance(node.value, float):
        return node.value
    return None


def _significant_digits(x: float) -> int:
    mantissa = repr(abs(x)).split("e")[0].replace(".", "").lstrip("0").rstrip("0")
    return max(1, len(mantissa))


MAX_TYPED_DIGITS = 6
"""A float literal of at most this many significant digits is a value a person types (an
input passed through, a grid point, a documented round number): ``==`` on it is exact by
construction. A longer one is a computed result and is compared with a stated tolerance."""


def test_no_test_compares_a_computed_float_with_equality():
    offenders = []
    for path in sorted((ROOT / "tests").glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if not isinstance(node, ast.Compare):
                continue
            if not any(isinstance(op, (ast.Eq, ast.NotEq)) for op in node.ops):
                continue
            for side in (node.left, *node.comparators):
                x = _float_literal(side)
                if x is not None and _significant_digits(x) > MAX_TYPED_DIGITS:
                    offenders.append(f"{path.name}:{node.lineno}: {ast.unparse(node)[:100]}")
    assert not offenders, "computed floats compared with ==:\n" + "\n".join(offenders)


@pytest.mark.parametrize(("x", "digits"), [(0.3, 1), (25.0, 2), (0.9190574991058399, 16)])
def test_the_digit_count_of_the_scan(x, digits):
    assert _significant_digits(x) == digits

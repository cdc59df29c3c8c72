"""The code-generation layer: named numeric functions from sympy expressions."""

import numpy as np
import pytest
import sympy as sp

from tactstiff.codegen import lambdify_named, lambdify_one


@pytest.fixture
def funcs():
    x, y = sp.symbols("x y", real=True)
    return lambdify_named(
        {"f": sp.sin(x) * y + sp.sin(x) ** 2, "m": sp.Matrix([[x, y], [x * y, 1]])},
        {"x": x, "y": y},
        docs={"f": "eq 1 of nothing"},
    )


def test_keyword_and_positional_calls_agree(funcs):
    assert funcs.f(0.3, 2.0) == funcs.f(x=0.3, y=2.0) == funcs["f"](0.3, y=2.0)
    assert funcs.f(0.3, 2.0) == pytest.approx(np.sin(0.3) * 2 + np.sin(0.3) ** 2, rel=1e-15)


def test_matrix_broadcasts_to_rows_cols(funcs):
    out = funcs.m(np.array([1.0, 2.0, 3.0]), 4.0)
    assert out.shape == (3, 2, 2)
    np.testing.assert_array_equal(out[:, 1, 1], 1.0)  # constant entries broadcast too
    np.testing.assert_array_equal(out[:, 1, 0], [4.0, 8.0, 12.0])


def test_names_docs_and_errors(funcs):
    assert sorted(funcs) == ["f", "m"] and len(funcs) == 2
    assert funcs.f.__name__ == "f" and "eq 1 of nothing" in funcs.f.__doc__
    assert funcs.f.arg_names == ("x", "y")
    with pytest.raises(TypeError, match="unexpected argument 'z'"):
        funcs.f(x=1.0, y=1.0, z=2.0)
    with pytest.raises(TypeError, match="missing y"):
        funcs.f(1.0)
    with pytest.raises(AttributeError):
        _ = funcs.nope


def test_lambdify_one():
    t = sp.Symbol("t")
    g = lambdify_one("g", sp.cos(t), {"t": t}, "cosine")
    assert g(t=0.0) == 1.0 and g.__name__ == "g"


def test_cached_derivations_equal_fresh_ones():
    """The disk cache returns exactly what the derivation gives."""
    from tactstiff import friction, grasp
    from tactstiff.tactile import sensor

    for derivation in (grasp.derivation, friction.derivation, sensor.kernel_derivation):
        assert derivation() == derivation.derive()


def test_unreadable_cache_file_is_derived_again(tmp_path, monkeypatch):
    from tactstiff import codegen

    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path))
    calls = []

    def derive():
        calls.append(1)
        return sp.Symbol("x") ** 2

    derive.__module__, derive.__qualname__ = "tactstiff.tests", "derive"
    first = codegen.cached_derivation(derive)
    assert first() == sp.Symbol("x") ** 2 and len(calls) == 1
    (file,) = tmp_path.glob("tactstiff.tests.derive-*.pickle")
    again = codegen.cached_derivation(derive)
    assert again() == sp.Symbol("x") ** 2 and len(calls) == 1  # read back from the file
    file.write_bytes(b"not a pickle")
    third = codegen.cached_derivation(derive)
    assert third() == sp.Symbol("x") ** 2 and len(calls) == 2  # derived again, rewritten
    assert file.read_bytes() != b"not a pickle"
    monkeypatch.setenv(codegen.CACHE_ENV, "off")
    assert codegen.cached_derivation(derive)() == sp.Symbol("x") ** 2 and len(calls) == 3


class _Payload:
    """A pickle that runs code when loaded: it writes a marker file."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _toy(calls):
    def derive():
        calls.append(1)
        return sp.Symbol("y") + 1

    derive.__module__, derive.__qualname__ = "tactstiff.tests", "toy"
    return derive


def test_a_planted_pickle_never_runs_and_is_derived_again(tmp_path, monkeypatch):
    import pickle

    from tactstiff import codegen

    cache = tmp_path / "cache"
    monkeypatch.setenv(codegen.CACHE_ENV, str(cache))
    calls = []
    assert codegen.cached_derivation(_toy(calls))() == sp.Symbol("y") + 1
    (file,) = cache.glob("tactstiff.tests.toy-*.pickle")
    # an attacker (or another program) replaces the file under the predictable key
    marker = tmp_path / "payload-ran"
    file.write_bytes(pickle.dumps(_Payload(marker)))
    file.chmod(0o600)
    assert codegen.cached_derivation(_toy(calls))() == sp.Symbol("y") + 1
    assert not marker.exists() and len(calls) == 2  # refused unsigned, derived, rewritten
    assert codegen._signed_payload(file, codegen._cache_key(cache)) is not None
    # signed with the right key but a flipped byte: refused too
    data = bytearray(file.read_bytes())
    data[-1] ^= 1
    file.write_bytes(bytes(data))
    assert codegen.cached_derivation(_toy(calls))() == sp.Symbol("y") + 1 and len(calls) == 3


def test_a_cache_folder_others_can_write_is_not_used(tmp_path, monkeypatch):
    from tactstiff import codegen

    cache = tmp_path / "shared"
    cache.mkdir()
    cache.chmod(0o777)
    monkeypatch.setenv(codegen.CACHE_ENV, str(cache))
    calls = []
    assert codegen.cached_derivation(_toy(calls))() == sp.Symbol("y") + 1
    assert codegen.cached_derivation(_toy(calls))() == sp.Symbol("y") + 1
    assert len(calls) == 2 and not list(cache.glob("*.pickle"))  # derived each time


def test_two_checkouts_sharing_the_cache_keep_each_others_files(tmp_path, monkeypatch):
    from tactstiff import codegen

    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path))
    calls = []
    codegen.cached_derivation(_toy(calls))()
    (mine,) = tmp_path.glob("tactstiff.tests.toy-*.pickle")
    other = mine.with_name("tactstiff.tests.toy-0123456789abcdef0123.pickle")
    other.write_bytes(mine.read_bytes())  # another checkout's key
    mine.unlink()
    codegen.cached_derivation(_toy(calls))()  # derives and writes its own
    assert other.exists() and mine.exists() and len(calls) == 2

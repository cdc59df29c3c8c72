"""The Dask sweep runner: serial-equal rows, worker-independent cache bytes, resume, progress."""

import hashlib
import io
import logging
import os
import re
from pathlib import Path

import numpy as np
import pytest
from distributed import LocalCluster

from tactstiff.sweep import SweepResult, canonical_json, point_seed, run_sweep

POINTS = [{"i": i, "scale": 0.5 + 0.25 * (i % 3), "flag": i % 2 == 0} for i in range(40)]
CHUNK = 4  # 10 chunks


def toy(point):
    """A seeded numpy computation: its result depends on the point alone."""
    rng = np.random.default_rng(point_seed(point))
    x = rng.normal(size=64) * point["scale"]
    return {
        "mean": float(x.mean()),
        "peak": np.float64(np.abs(x).max()),  # a numpy scalar, converted by the runner
        "above": bool((x > 1.5).any()),
        "count": np.int64((x > 0).sum()),
        "label": f"p{point['i']}",
    }


def fail_once(point):
    """Raises at the point marked ``fail`` until its marker file exists (a killed run)."""
    if point.get("fail") and not os.path.exists(point["marker"]):
        Path(point["marker"]).touch()
        raise RuntimeError("simulated crash")
    return toy({k: point[k] for k in ("i", "scale", "flag")})


def worker_threads(point):
    import numba

    env = {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")}
    return {"numba": numba.get_num_threads(), **{k: str(x) for k, x in env.items()}}


def nonfinite(point):
    return {"nan": float("nan"), "inf": -np.inf, "tiny": 5e-324, "third": 1 / 3}


def not_a_dict(point):
    return [point["i"]]


def clashing(point):
    return {"i": 1.0}


SERIAL = [toy(p) for p in POINTS]


def _plain(rows):
    return [{k: v.item() if isinstance(v, np.generic) else v for k, v in r.items()} for r in rows]


def _cache(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("*.json"))}


@pytest.fixture(scope="module")
def address():
    """An existing two-worker cluster, started without the runner's worker environment."""
    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
        silence_logs=logging.ERROR,
    ) as cluster:
        yield cluster.scheduler_address


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """The default run (a two-worker LocalCluster started and closed by the call), cached."""
    folder = tmp_path_factory.mktemp("two_workers")
    return run_sweep(toy, POINTS, chunk_size=CHUNK, cache_dir=folder, progress=False), folder


def test_rows_equal_a_serial_loop_and_not_the_number_of_workers(default_run, tmp_path):
    two, two_cache = default_run
    one = run_sweep(toy, POINTS, chunk_size=CHUNK, cache_dir=tmp_path, workers=1, progress=False)
    assert isinstance(two, SweepResult)
    assert two.rows == _plain(SERIAL)
    assert canonical_json(one.rows) == canonical_json(two.rows)  # bit-identical floats
    assert one.points == two.points == POINTS
    assert (one.n_chunks, one.computed, one.reused) == (10, 10, 0)
    assert (one.scheduler, two.scheduler) == ("LocalCluster(1 worker)", "LocalCluster(2 workers)")
    assert len(_cache(tmp_path)) == 10
    assert _cache(tmp_path) == _cache(two_cache)
    assert all(type(r["peak"]) is float and type(r["count"]) is int for r in one.rows)


def test_an_existing_scheduler_gives_the_default_runs_result(address, default_run):
    result = run_sweep(toy, POINTS, chunk_size=CHUNK, scheduler=address, progress=False)
    default, _ = default_run
    assert result.scheduler == address
    assert (result.points, result.rows) == (default.points, default.rows)
    assert (result.n_chunks, result.computed, result.reused) == (10, 10, 0)


def test_workers_run_one_numba_and_one_blas_thread(address):
    for scheduler in (None, address):
        rows = run_sweep(
            worker_threads, POINTS[:2], chunk_size=1, scheduler=scheduler, workers=1, progress=False
        ).rows
        assert rows == [{"numba": 1, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}] * 2


def test_a_rerun_computes_only_the_deleted_chunks(address, tmp_path):
    kw = dict(chunk_size=CHUNK, cache_dir=tmp_path, scheduler=address, progress=False)
    first = run_sweep(toy, POINTS, **kw)
    before = _cache(tmp_path)
    for name in sorted(before)[:3]:  # a killed run: three chunks never written
        (tmp_path / name).unlink()
    second = run_sweep(toy, POINTS, **kw)
    assert (second.n_chunks, second.reused, second.computed) == (10, 7, 3)
    assert second.rows == first.rows
    assert _cache(tmp_path) == before
    (tmp_path / sorted(before)[5]).write_bytes(b'{"format": "tactstiff.sweep ch')  # corrupt
    repaired = run_sweep(toy, POINTS, **kw)
    assert (repaired.reused, repaired.computed, repaired.rows) == (9, 1, first.rows)
    assert _cache(tmp_path) == before
    complete = run_sweep(toy, POINTS, **kw)  # nothing left to compute: no cluster needed
    assert (complete.reused, complete.computed, complete.scheduler) == (10, 0, "none (all cached)")
    assert complete.rows == first.rows
    other = run_sweep(toy, POINTS, **{**kw, "key": "v2"})  # another version: not reused
    assert (other.reused, other.computed) == (0, 10)


def test_a_failed_chunk_leaves_the_others_cached(address, tmp_path):
    points = [{**p, "fail": p["i"] == 13, "marker": str(tmp_path / "crashed")} for p in POINTS]
    cache = tmp_path / "cache"
    kw = dict(chunk_size=CHUNK, cache_dir=cache, scheduler=address, progress=False)
    out = io.StringIO()
    with pytest.raises(RuntimeError, match="simulated crash") as info:
        run_sweep(fail_once, points, **{**kw, "progress": True, "stream": out})
    assert "chunk 4/10 failed: RuntimeError: simulated crash" in out.getvalue().splitlines()
    assert "chunk 4/10 (points 12-15) failed; 9 chunks finished" in "".join(info.value.__notes__)
    assert len(_cache(cache)) == 9
    rerun = run_sweep(fail_once, points, **kw)
    assert (rerun.reused, rerun.computed) == (9, 1)
    assert rerun.rows == _plain(SERIAL)


def test_progress_lines_count_the_chunks(address, tmp_path):
    kw = dict(chunk_size=CHUNK, cache_dir=tmp_path, scheduler=address)
    out = io.StringIO()
    run_sweep(toy, POINTS, stream=out, **kw)
    lines = out.getvalue().splitlines()
    line = re.compile(r"\[(\d+)/10\] \d+\.\d s, about \d+ s left \((\d+) reused\)")
    assert [line.fullmatch(x).groups() for x in lines[:-1]] == [(str(n), "0") for n in range(1, 11)]
    assert re.fullmatch(
        rf"sweep: 40 points in 10 chunks, 10 computed and 0 reused, \d+\.\d s on {address}",
        lines[-1],
    )
    for name in sorted(_cache(tmp_path))[:2]:
        (tmp_path / name).unlink()
    out = io.StringIO()
    run_sweep(toy, POINTS, stream=out, **kw)
    lines = out.getvalue().splitlines()
    assert [line.fullmatch(x).groups() for x in lines[:-1]] == [("9", "8"), ("10", "8")]
    assert "2 computed and 8 reused" in lines[-1]
    quiet = io.StringIO()
    run_sweep(toy, POINTS, stream=quiet, progress=False, **kw)
    assert quiet.getvalue() == ""


def test_inline_gives_the_clusters_rows_and_cache_bytes(default_run, tmp_path):
    two, two_cache = default_run
    out = io.StringIO()
    inline = run_sweep(
        toy, POINTS, chunk_size=CHUNK, cache_dir=tmp_path, scheduler="inline", stream=out
    )
    assert inline.scheduler == "inline (this process)"
    assert canonical_json(inline.rows) == canonical_json(two.rows)  # bit-identical floats
    assert inline.points == two.points
    assert (inline.n_chunks, inline.computed, inline.reused) == (10, 10, 0)
    assert _cache(tmp_path) == _cache(two_cache)  # the same files as the cluster wrote
    lines = out.getvalue().splitlines()
    assert len(lines) == 11 and lines[-1].endswith("s on inline (this process)")
    for name in sorted(_cache(tmp_path))[:2]:  # resumes like a cluster run
        (tmp_path / name).unlink()
    again = run_sweep(toy, POINTS, chunk_size=CHUNK, cache_dir=tmp_path, scheduler="inline")
    assert (again.reused, again.computed, again.rows) == (8, 2, two.rows)


def test_inline_runs_numba_on_one_thread_and_restores_the_callers():
    import numba

    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)  # all of them (2 here)
    before = numba.get_num_threads()
    rows = run_sweep(worker_threads, POINTS[:2], chunk_size=1, scheduler="inline").rows
    assert [r["numba"] for r in rows] == [1, 1]
    assert numba.get_num_threads() == before


def test_inline_takes_a_local_function_and_keeps_the_others_after_a_failure(tmp_path):
    def local(point):  # not picklable: fine in this process
        return {"twice": 2 * point["i"]}

    assert run_sweep(local, POINTS[:3], scheduler="inline", progress=False).rows == [
        {"twice": 0},
        {"twice": 2},
        {"twice": 4},
    ]
    points = [{**p, "fail": p["i"] == 13, "marker": str(tmp_path / "crashed")} for p in POINTS]
    kw = dict(chunk_size=CHUNK, cache_dir=tmp_path / "cache", scheduler="inline", progress=False)
    with pytest.raises(RuntimeError, match="simulated crash") as info:
        run_sweep(fail_once, points, **kw)
    assert "chunk 4/10 (points 12-15) failed; 9 chunks finished" in "".join(info.value.__notes__)
    rerun = run_sweep(fail_once, points, **kw)
    assert (rerun.reused, rerun.computed, rerun.rows) == (9, 1, _plain(SERIAL))


def test_results_must_be_dicts_of_plain_values_without_the_points_keys(address):
    with pytest.raises(ValueError, match=r"the result at point .* must be a dict"):
        run_sweep(not_a_dict, POINTS[:2], scheduler=address, progress=False)
    with pytest.raises(ValueError, match="repeats the point's key 'i'"):
        run_sweep(clashing, POINTS[:2], scheduler=address, progress=False)


def test_nonfinite_results_survive_the_cache_bit_for_bit(address, tmp_path):
    kw = dict(cache_dir=tmp_path, scheduler=address, progress=False)
    fresh = run_sweep(nonfinite, POINTS[:1], **kw).rows
    cached = run_sweep(nonfinite, POINTS[:1], **kw)
    assert cached.reused == 1
    for rows in (fresh, cached.rows):
        (row,) = rows
        assert np.isnan(row["nan"]) and row["inf"] == -np.inf
        assert (row["tiny"], row["third"]) == (5e-324, 1 / 3)


@pytest.mark.parametrize(
    ("changes", "name"),
    [
        ({"function": 3}, "function"),
        ({"points": []}, "points"),
        ({"points": "ab"}, "points"),
        ({"points": {"i": 1}}, "points"),
        ({"points": [1, 2]}, r"points\[0\]"),
        ({"points": [{"i": [1]}]}, r"points\[0\]\['i'\]"),
        ({"points": [{"i": 1}, {"i": float("nan")}]}, r"points\[1\]\['i'\] must be finite"),
        ({"points": [{1: 2}]}, r"points\[0\] keys"),
        ({"chunk_size": 0}, "chunk_size"),
        ({"chunk_size": 1.5}, "chunk_size"),
        ({"chunk_size": 10**6 + 1}, "chunk_size"),
        ({"workers": 0}, "workers"),
        ({"workers": 65}, "workers"),
        ({"threads_per_worker": 0}, "threads_per_worker"),
        ({"scheduler": 5}, "scheduler"),
        ({"scheduler": "localhost"}, "scheduler.*'inline'"),
        ({"scheduler": "Inline"}, "scheduler"),
        ({"progress": "yes"}, "progress"),
        ({"stream": 3}, "stream"),
        ({"key": 3}, "key"),
        ({"cache_dir": 3}, "cache_dir"),
        ({"function": lambda p: {}, "cache_dir": "x"}, "function must be a top-level"),
    ],
)
def test_invalid_arguments_are_named(changes, name):
    kw = {"function": toy, "points": POINTS, **changes}
    with pytest.raises(ValueError, match=name):
        run_sweep(kw.pop("function"), kw.pop("points"), **kw)


def test_point_seed_is_the_points_identity():
    seed = point_seed({"mu": 0.3, "width": 2, "name": "a", "on": True})
    assert seed == point_seed({"on": True, "name": "a", "width": 2, "mu": np.float64(0.3)})
    # the same in every process and session: the sha256 of the canonical JSON of the point
    # (floats at 10 significant digits) and the salt, built here independently
    text = '[{"mu":0.3,"name":"a","on":true,"width":2},0]'
    assert seed == int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big") >> 1
    assert 0 <= seed < 2**63
    assert seed != point_seed({"mu": 0.3, "width": 2, "name": "a", "on": True}, salt=1)
    assert point_seed({"w": 1}) != point_seed({"w": 1.0}) != point_seed({"w": True})
    with pytest.raises(ValueError, match="salt"):
        point_seed({"w": 1}, salt=-1)


def test_columns_are_the_point_keys_then_the_result_keys():
    result = SweepResult(
        points=[{"a": 1}, {"a": 2}],
        rows=[{"x": 0.5}, {"x": 1.5, "y": "z"}],
        n_chunks=1,
        reused=0,
        computed=1,
        elapsed_s=0.0,
        scheduler="LocalCluster(1 worker)",
    )
    assert result.columns() == {"a": [1, 2], "x": [0.5, 1.5], "y": [None, "z"]}


def test_an_edited_cached_row_that_fails_validation_is_recomputed(tmp_path):
    import json

    def plausible(row):
        return row["peak"] >= abs(row["mean"])  # the largest |x| bounds the mean's size

    kw = {"chunk_size": CHUNK, "cache_dir": tmp_path, "scheduler": "inline", "progress": False}
    first = run_sweep(toy, POINTS, **kw, validate=plausible)
    path = sorted(tmp_path.glob("*.json"))[0]
    doc = json.loads(path.read_text())
    doc["rows"][0]["peak"] = -1.0  # impossible: fails the check
    path.write_text(json.dumps(doc))
    again = run_sweep(toy, POINTS, **kw, validate=plausible)
    assert again.computed == 1 and again.reused == len(POINTS) // CHUNK - 1
    assert again.rows == first.rows
    doc["rows"][0]["peak"] = "text"  # a string where a number was: not plausible either
    path.write_text(json.dumps(doc))
    assert run_sweep(toy, POINTS, **kw, validate=plausible).computed == 1


def prepared() -> str:
    return "ready"


@pytest.mark.parametrize("on", ["inline", "cluster"])
def test_prepare_runs_once_before_the_chunks_and_says_so(on, address):
    import io as _io

    out = _io.StringIO()
    scheduler = "inline" if on == "inline" else address
    r = run_sweep(toy, POINTS, scheduler=scheduler, chunk_size=CHUNK, stream=out, prepare=prepared)
    lines = out.getvalue().splitlines()
    where = "this process" if on == "inline" else "one worker"
    assert lines[0] == f"preparing on {where} before the chunks ..."
    assert lines[1].startswith("prepared in") and lines[1].endswith(": ready")
    assert sum(line.startswith("prepared") for line in lines) == 1
    assert _plain(r.rows) == _plain(run_sweep(toy, POINTS, scheduler="inline", progress=False).rows)


def test_a_cache_under_a_file_is_refused_before_computing(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(ValueError, match=r"cache_dir .*cannot create the folder"):
        run_sweep(toy, POINTS, scheduler="inline", cache_dir=blocker / "sub", progress=False)


def test_a_folder_in_place_of_a_chunk_is_recomputed_and_reported(tmp_path):
    import io as _io

    first = run_sweep(toy, POINTS, scheduler="inline", chunk_size=CHUNK, cache_dir=tmp_path)
    victim = sorted(tmp_path.glob("*.json"))[0]
    victim.unlink()
    victim.mkdir()
    out = _io.StringIO()
    again = run_sweep(
        toy, POINTS, scheduler="inline", chunk_size=CHUNK, cache_dir=tmp_path, stream=out
    )
    assert _plain(again.rows) == _plain(first.rows) and again.computed == 1
    assert "not cached" in out.getvalue() and str(victim) in out.getvalue()

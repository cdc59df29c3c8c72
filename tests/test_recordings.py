"""Recorded tactile frames in (Sec. 4.2): formats, exact agreement with ``tactile.locate``,
tracking of a known trajectory, calibration, refusals of bad files, the estimates CSV."""

import csv
import json
import os
import zipfile

import numpy as np
import pytest

from tactstiff import io, recordings, tactile
from tactstiff.params import TACTILE_ARRAY, TACTILE_MODEL

CSV_RTOL = 5e-10
"""``io.write_csv`` writes 10 significant digits (``%.10g``): a value comes back within half a
unit of the 10th digit, a relative error of at most 5e-10."""

ARC_RMS_BOUND_MM = 0.15
"""Bound on the thresholded centroid's arc RMS error on the example. The package measures
0.052 mm RMS at 2 N with read-out noise over random contacts (README, Sec. 4.2 row), and
0.049-0.059 mm on this trajectory for seeds 0-9; 0.15 mm is the chamfer's tilt as arc, the
package's own requirement (about three times the measured error)."""

AXIAL_RMS_BOUND_MM = 0.2
"""Bound on the axial RMS error: measured 0.050-0.080 mm on this trajectory for seeds 0-9
(the 10 mm strip's ends fall inside the 16 mm array); 0.2 mm is a tenth of the pitch."""


def _contacts(n=50):
    return recordings.example_contacts(n)


def _render(seed=0, n=50):
    t = _contacts(n)
    return tactile.render_frame(t["arc_mm"], t["axial_mm"], t["force_n"], rng=seed)


def _write_npy(path, arr, **kwargs):
    np.save(path, arr, **kwargs)
    return path


def _write_text(path, text):
    path.write_text(text, encoding="utf-8")
    return path


def _header(time=True, shape=(TACTILE_ARRAY.rows, TACTILE_ARRAY.cols)):
    names = [f"e_{r}_{c}" for r in range(shape[0]) for c in range(shape[1])]
    return (["time_s"] if time else []) + names


def _frames_csv(path, frames, times=None, header=None):
    """A frames CSV written by hand (repr floats: exact)."""
    frames = np.asarray(frames, dtype=float).reshape(len(frames), -1)
    names = header or _header(time=times is not None)
    lines = [",".join(names)]
    for k, row in enumerate(frames):
        cells = ([repr(float(times[k]))] if times is not None else []) + [
            repr(float(x)) for x in row
        ]
        lines.append(",".join(cells))
    return _write_text(path, "\n".join(lines) + "\n")


# --- formats and round trips ---------------------------------------------------------------


def test_example_npy_holds_the_rendered_frames_exactly(tmp_path):
    path = recordings.write_example(tmp_path / "rec.npy", n_frames=50, seed=0)
    rec = recordings.read_frames(path)
    np.testing.assert_array_equal(rec.frames, _render(seed=0))
    assert rec.frames.shape == (50, 8, 8)
    assert rec.time_s is None
    assert rec.source == path
    assert not rec.frames.flags.writeable


def test_example_npy_and_csv_give_the_same_frames(tmp_path):
    npy = recordings.read_frames(recordings.write_example(tmp_path / "rec.npy"))
    csv_rec = recordings.read_frames(recordings.write_example(tmp_path / "rec.csv"))
    # the CSV is written by io.write_csv at 10 significant digits: compare to that precision
    np.testing.assert_allclose(csv_rec.frames, npy.frames, rtol=CSV_RTOL, atol=0)
    assert not np.array_equal(csv_rec.frames, npy.frames)  # it does round
    np.testing.assert_allclose(csv_rec.time_s, np.arange(50) / 25.0, rtol=CSV_RTOL, atol=0)
    header = (tmp_path / "rec.csv").read_text().splitlines()[0].split(",")
    assert header == _header(time=True)
    sidecar = json.loads((tmp_path / "rec.json").read_text())
    assert sidecar["parameters"]["seed"] == 0
    assert sidecar["parameters"]["arc_mm"] == [-4.0, 4.0]


def test_raw_example_counts_are_integers_and_identical_in_both_formats(tmp_path):
    npy = recordings.write_example(tmp_path / "raw.npy", raw=True)
    csv_path = recordings.write_example(tmp_path / "raw.csv", raw=True)
    assert np.load(npy).dtype == np.int64
    a, b = recordings.read_frames(npy), recordings.read_frames(csv_path)
    np.testing.assert_array_equal(a.frames, b.frames)  # integer counts: exact in CSV
    assert np.all(a.frames == np.rint(a.frames))
    assert a.frames.min() >= 0 and a.frames.max() <= TACTILE_MODEL.adc_max
    for p in (npy, csv_path):
        assert recordings.example_calibration_path(p).exists()
    assert recordings.example_calibration_path(npy).name == "raw.calibration.npz"


@pytest.mark.parametrize("name", ["e.npy", "e.csv"])
@pytest.mark.parametrize("raw", [False, True])
def test_example_is_byte_identical_for_the_same_arguments(tmp_path, name, raw):
    files = {}
    for sub in ("a", "b", "c"):
        folder = tmp_path / sub
        seed = 1 if sub == "c" else 0
        path = recordings.write_example(folder / name, n_frames=20, seed=seed, raw=raw)
        files[sub] = {p.name: p.read_bytes() for p in sorted(folder.iterdir())}
        assert path.exists()
    assert files["a"] == files["b"]
    assert files["a"][name] != files["c"][name]  # another noise seed, another recording


def test_a_single_frame_npy_is_one_frame(tmp_path):
    frame = _render()[10]
    rec = recordings.read_frames(_write_npy(tmp_path / "one.npy", frame))
    assert rec.frames.shape == (1, 8, 8)
    np.testing.assert_array_equal(rec.frames[0], frame)


@pytest.mark.parametrize("dtype", [np.float32, np.float16, ">f8", np.int16, np.uint8, np.int64])
def test_real_dtypes_are_read_as_floats(tmp_path, dtype):
    frames = (np.arange(2 * 64).reshape(2, 8, 8) % 100).astype(dtype)
    rec = recordings.read_frames(_write_npy(tmp_path / "d.npy", frames))
    assert rec.frames.dtype == np.float64
    np.testing.assert_array_equal(rec.frames, frames.astype(float))


def test_fortran_order_npy_reads_the_same_frames(tmp_path):
    frames = _render()[:5]
    rec = recordings.read_frames(_write_npy(tmp_path / "f.npy", np.asfortranarray(frames)))
    np.testing.assert_array_equal(rec.frames, frames)


def test_csv_without_time_and_with_spaces_bom_and_blank_lines(tmp_path):
    frames = _render()[:3]
    rows = [", ".join(_header(time=False))]
    rows += [", ".join(repr(float(x)) for x in f.ravel()) for f in frames]
    path = _write_text(
        tmp_path / "s.csv", "\ufeff" + "\n".join(rows[:2]) + "\n\n" + "\n".join(rows[2:]) + "\n\n"
    )
    rec = recordings.read_frames(path)
    np.testing.assert_array_equal(rec.frames, frames)
    assert rec.time_s is None


def test_separate_timestamps_npy_and_csv(tmp_path):
    frames = _render()[:4]
    times = np.array([0.0, 0.05, 0.09, 0.2])
    fpath = _write_npy(tmp_path / "f.npy", frames)
    t_npy = _write_npy(tmp_path / "t.npy", times)
    t_csv = _write_text(
        tmp_path / "t.csv", "time_s\n" + "\n".join(repr(float(t)) for t in times) + "\n"
    )
    for tpath in (t_npy, t_csv):
        rec = recordings.read_frames(fpath, timestamps=tpath)
        np.testing.assert_array_equal(rec.time_s, times)
        assert rec.timestamps_source == tpath
        est = recordings.locate_recording(rec)
        np.testing.assert_array_equal(est.time_s, times)
        assert est.parameters["timestamps"] == str(tpath)
        assert est.parameters["time_source"] == f"timestamps file {tpath}"


def test_in_memory_recording_is_checked_and_copied():
    frames = _render()[:3].copy()
    rec = recordings.Recording(frames)
    frames[0, 0, 0] = 99.0
    assert rec.frames[0, 0, 0] != 99.0
    assert rec.source is None and rec.n_frames == 3
    with pytest.raises(ValueError, match="frames: frames are 4 x 4 elements"):
        recordings.Recording(np.zeros((2, 4, 4)))
    with pytest.raises(ValueError, match="time_s: 2 timestamps for 3 frames"):
        recordings.Recording(frames, time_s=[0.0, 1.0])
    with pytest.raises(ValueError, match="time_s: entry 2: times must increase strictly"):
        recordings.Recording(frames, time_s=[0.0, 1.0, 1.0])


# --- localisation ---------------------------------------------------------------------------


@pytest.mark.parametrize("scheme", tactile.SCHEMES)
def test_locate_recording_equals_locate_frame_by_frame_exactly(tmp_path, scheme):
    rec = recordings.read_frames(recordings.write_example(tmp_path / "rec.npy"))
    est = recordings.locate_recording(rec, scheme=scheme)
    assert est.scheme == scheme and est.parameters["scheme"] == scheme
    for k, frame in enumerate(rec.frames):
        one = tactile.locate(frame, scheme)
        for name in ("arc_mm", "axial_mm", "angle_deg", "force_n", "found"):
            got, want = getattr(est, name)[k], getattr(one, name)
            assert got == want or (np.isnan(got) and np.isnan(want)), (k, name)


def test_threshold_passes_through_exactly(tmp_path):
    rec = recordings.read_frames(recordings.write_example(tmp_path / "rec.npy", n_frames=10))
    est = recordings.locate_recording(rec, threshold=0.5)
    assert est.parameters["threshold"] == 0.5
    for k, frame in enumerate(rec.frames):
        assert est.arc_mm[k] == tactile.locate(frame, threshold=0.5).arc_mm
    default = recordings.locate_recording(rec)
    assert default.parameters["threshold"] == TACTILE_MODEL.threshold == 0.3
    assert recordings.locate_recording(rec, scheme="peak").parameters["threshold"] is None


def test_estimates_track_the_known_trajectory(tmp_path):
    truth = _contacts(50)
    est = recordings.locate_file(recordings.write_example(tmp_path / "rec.csv", seed=0))
    assert est.found.all()
    arc_rms = np.sqrt(np.mean((est.arc_mm - truth["arc_mm"]) ** 2))
    axial_rms = np.sqrt(np.mean((est.axial_mm - truth["axial_mm"]) ** 2))
    assert arc_rms < ARC_RMS_BOUND_MM  # 0.052 mm measured
    assert axial_rms < AXIAL_RMS_BOUND_MM  # 0.079 mm measured
    # the angle is the arc on the 13.3 mm sensing layer, in degrees
    np.testing.assert_allclose(est.angle_deg, np.degrees(est.arc_mm / 13.3), rtol=1e-12)
    # the CSV's time_s column (10 digits) is the 25 Hz scan
    np.testing.assert_allclose(est.time_s, truth["time_s"], rtol=CSV_RTOL, atol=0)
    assert est.parameters["time_source"] == "the recording's time_s column"


def test_without_timestamps_time_is_the_25_hz_scan(tmp_path):
    est = recordings.locate_file(recordings.write_example(tmp_path / "rec.npy", n_frames=5))
    np.testing.assert_array_equal(est.time_s, np.arange(5) / TACTILE_ARRAY.scan_rate)
    assert "25 Hz scan rate" in est.parameters["time_source"]
    assert "Sec. 4.2" in est.summary()


def test_threshold_is_refused_for_other_schemes_and_checked(tmp_path):
    rec = recordings.read_frames(recordings.write_example(tmp_path / "rec.npy", n_frames=3))
    with pytest.raises(ValueError, match="threshold applies only to scheme 'thresholded_centroid'"):
        recordings.locate_recording(rec, scheme="fit", threshold=0.3)
    with pytest.raises(ValueError, match="threshold must"):
        recordings.locate_recording(rec, threshold=1.0)
    with pytest.raises(ValueError, match="scheme must be one of"):
        recordings.locate_recording(rec, scheme="median")
    with pytest.raises(TypeError, match="recording must be a Recording"):
        recordings.locate_recording(rec.frames)


# --- calibration ----------------------------------------------------------------------------


def test_raw_counts_with_their_calibration_give_the_direct_forces(tmp_path):
    direct = recordings.read_frames(recordings.write_example(tmp_path / "n.npy", seed=3))
    raw_path = recordings.write_example(tmp_path / "r.npy", seed=3, raw=True)
    cal = recordings.read_calibration(recordings.example_calibration_path(raw_path))
    rec = recordings.read_frames(raw_path)
    # the example's calibration is the default sensor's own two-load calibration, the one
    # render_frame's correction applies: the same arithmetic, so equal to float rounding
    np.testing.assert_allclose(cal.forces(rec.frames), direct.frames, rtol=0, atol=1e-12)
    a = recordings.locate_recording(direct)
    b = recordings.locate_recording(rec, calibration=cal)
    np.testing.assert_allclose(b.arc_mm, a.arc_mm, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.force_n, a.force_n, rtol=0, atol=1e-9)
    assert b.parameters["calibration"] == str(cal.source)
    # against the noise-free element forces: read-out noise (1 count rms) and quantisation
    # (1/sqrt(12) count) at 230 counts per N are 0.0045 N rms; measured 0.0047 N, max 0.022 N
    t = _contacts()
    ideal = tactile.ideal_frame(t["arc_mm"], t["axial_mm"], t["force_n"])
    err = cal.forces(rec.frames) - ideal
    assert np.sqrt(np.mean(err**2)) < 0.0075
    assert np.abs(err).max() < 0.04


def test_an_independent_two_load_calibration_gives_close_forces(tmp_path):
    raw_path = recordings.write_example(tmp_path / "r.npy", raw=True)
    direct = recordings.read_frames(recordings.write_example(tmp_path / "n.npy"))
    sensor = tactile.default_sensor(1)
    gen = np.random.default_rng(1)
    f_hi = TACTILE_MODEL.calibration_force
    low = tactile.read_raw(np.zeros((32, 8, 8)), sensor, rng=gen)
    high = tactile.read_raw(np.full((32, 8, 8), f_hi), sensor, rng=gen)
    cal_path = recordings.write_calibration(
        tmp_path / "fresh.npz", *tactile.two_load_calibration(low, high, 0.0, f_hi)
    )
    est = recordings.locate_file(raw_path, calibration_path=cal_path)
    forces = recordings.read_calibration(cal_path).forces(recordings.read_frames(raw_path).frames)
    # two calibrations from 32 noisy frames per load differ by ~0.26 counts in offset
    # (0.0011 N) and ~1.5 % in gain (<= 0.0024 N on the 0.16 N peak element): measured
    # 0.0010 N rms, 0.0052 N max; bounds twice that
    diff = forces - direct.frames
    assert np.sqrt(np.mean(diff**2)) < 0.002
    assert np.abs(diff).max() < 0.01
    ref = recordings.locate_recording(direct)
    assert np.abs(est.arc_mm - ref.arc_mm).max() < 0.05  # mm, well under the 0.15 mm bound


def test_calibration_round_trip_is_exact_byte_identical_and_numpy_readable(tmp_path):
    rng = np.random.default_rng(5)
    sens = 200 + 30 * rng.random((8, 8))
    off = 25 + 5 * rng.standard_normal((8, 8))
    a = recordings.write_calibration(tmp_path / "a.npz", sens, off)
    b = recordings.write_calibration(tmp_path / "b.npz", sens, off)
    assert a.read_bytes() == b.read_bytes()
    cal = recordings.read_calibration(a)
    np.testing.assert_array_equal(cal.sensitivity, sens)
    np.testing.assert_array_equal(cal.offset, off)
    with np.load(a) as z:
        np.testing.assert_array_equal(z["sensitivity"], sens)
        np.testing.assert_array_equal(z["offset"], off)
    counts = np.full((2, 8, 8), 100.0)
    np.testing.assert_array_equal(cal.forces(counts), (counts - off) / sens)


def test_calibration_files_written_by_numpy_are_read(tmp_path):
    sens, off = np.full((8, 8), 230.0), np.full((8, 8), 25)
    np.savez_compressed(tmp_path / "c.npz", sensitivity=sens, offset=off, note=np.arange(3))
    cal = recordings.read_calibration(tmp_path / "c.npz")
    np.testing.assert_array_equal(cal.offset, off)


def test_calibration_pair_in_memory_and_bad_arguments(tmp_path):
    raw_path = recordings.write_example(tmp_path / "r.npy", raw=True, n_frames=5)
    cal = recordings.read_calibration(recordings.example_calibration_path(raw_path))
    rec = recordings.read_frames(raw_path)
    est = recordings.locate_recording(rec, calibration=(cal.sensitivity, cal.offset))
    ref = recordings.locate_recording(rec, calibration=cal)
    np.testing.assert_array_equal(est.arc_mm, ref.arc_mm)
    assert est.parameters["calibration"] == "in memory"
    with pytest.raises(TypeError, match="calibration must be a Calibration"):
        recordings.locate_recording(rec, calibration="cal.npz")
    with pytest.raises(ValueError, match="sensitivity must be > 0"):
        recordings.write_calibration(tmp_path / "x.npz", np.zeros((8, 8)), np.zeros((8, 8)))
    with pytest.raises(ValueError, match="offset must have the sensor's shape"):
        recordings.write_calibration(tmp_path / "x.npz", np.ones((8, 8)), np.zeros((4, 8)))
    with pytest.raises(ValueError, match=r"unsupported file type '\.npy'"):
        recordings.write_calibration(tmp_path / "x.npy", np.ones((8, 8)), np.zeros((8, 8)))
    assert not (tmp_path / "x.npz").exists()


def test_a_calibration_that_blows_up_the_forces_is_refused(tmp_path):
    rec = recordings.read_frames(recordings.write_example(tmp_path / "r.npy", n_frames=3))
    cal = recordings.Calibration(np.full((8, 8), 1e-300), np.zeros((8, 8)))
    with pytest.raises(ValueError, match=r"r\.npy: frame 0, element \(0, 0\) reads, after"):
        recordings.locate_recording(rec, calibration=cal)


# --- refusals -------------------------------------------------------------------------------


def _good_npy(tmp_path):
    return _write_npy(tmp_path / "good.npy", _render(n=4))


def _cut(path, keep):
    """Keep the first ``keep`` bytes (negative: drop that many from the end)."""
    path.write_bytes(path.read_bytes()[:keep])
    return path


def _write_binary(path, data):
    path.write_bytes(data)
    return path


def _npy_header_only(path, shape):
    """A .npy header promising ``shape`` float64 data, and no data (a memory bomb if trusted)."""
    with open(path, "wb") as fh:
        header = {"descr": "<f8", "fortran_order": False, "shape": shape}
        np.lib.format.write_array_header_1_0(fh, header)
    return path


def _folder(path):
    path.mkdir()
    return path


def _bad_cases():
    """name -> builder(tmp_path) -> (locate_file kwargs, the file to be named, fragment)."""
    frames = _render(n=4)
    times = np.arange(4) / 25.0

    def frames_only(make, fragment):
        def build(tmp):
            path = make(tmp)
            return {"frames_path": path}, path, fragment

        return build

    def npy(arr, fragment, name="bad.npy", **kw):
        return frames_only(lambda tmp: _write_npy(tmp / name, arr, **kw), fragment)

    def text(body, fragment, name="bad.csv"):
        return frames_only(lambda tmp: _write_text(tmp / name, body), fragment)

    def csv_rows(rows, fragment, header=None):
        body = ",".join(header or _header()) + "\n" + "".join(r + "\n" for r in rows)
        return text(body, fragment)

    good_row = ",".join(["0"] + ["0.01"] * 64)

    def _row(element, cell):
        """A frames row (time 0) whose element ``element`` (row-major) reads ``cell``."""
        cells = ["0", *["0.01"] * 64]
        cells[1 + element] = cell
        return ",".join(cells)

    def row_t(t):
        return ",".join([repr(t), *["0.01"] * 64])

    def with_timestamps(make_t, fragment, frames_csv_times=None):
        def build(tmp):
            if frames_csv_times is None:
                fpath = _write_npy(tmp / "frames.npy", frames)
            else:
                fpath = _frames_csv(tmp / "frames.csv", frames, frames_csv_times)
            tpath = make_t(tmp)
            return {"frames_path": fpath, "timestamps_path": tpath}, tpath, fragment

        return build

    def with_calibration(make_c, fragment):
        def build(tmp):
            fpath = _write_npy(tmp / "frames.npy", frames)
            cpath = make_c(tmp)
            return {"frames_path": fpath, "calibration_path": cpath}, cpath, fragment

        return build

    def npz(tmp, name="cal.npz", **arrays):
        np.savez(tmp / name, **arrays)
        return tmp / name

    ok = {"sensitivity": np.full((8, 8), 230.0), "offset": np.full((8, 8), 25.0)}

    return {
        # missing / wrong kind of file
        "missing npy": frames_only(lambda tmp: tmp / "nope.npy", "no such file"),
        "missing csv": frames_only(lambda tmp: tmp / "nope.csv", "no such file"),
        "directory": frames_only(lambda tmp: _folder(tmp / "dir.npy"), "not a regular file"),
        "suffix txt": text("1,2\n", "unsupported file type '.txt'", name="bad.txt"),
        "no suffix": text("1,2\n", "unsupported file type '(none)'", name="bad"),
        # .npy shape and dtype
        "1-d": npy(np.zeros(64), "1-d shape (64,)"),
        "4-d": npy(np.zeros((2, 2, 8, 8)), "4-d shape (2, 2, 8, 8)"),
        "frame 8x7": npy(np.zeros((3, 8, 7)), "frames are 8 x 7 elements"),
        "flat frames": npy(np.zeros((5, 64)), "frames are 5 x 64 elements"),
        "array 4x4": npy(np.zeros((3, 4, 4)), "the sensor's array is 8 x 8"),
        "object": npy(np.array([[None] * 8] * 8, dtype=object), "dtype object", allow_pickle=True),
        "complex": npy(np.zeros((2, 8, 8), complex), "dtype complex128"),
        "string": npy(np.full((8, 8), "a"), "dtype <U1"),
        "bool": npy(np.ones((8, 8), bool), "dtype bool"),
        "structured": npy(np.zeros((8, 8), dtype=[("f", "<f8")]), "not a real number type"),
        "datetime": npy(np.zeros((8, 8), dtype="datetime64[s]"), "not a real number type"),
        "nan npy": npy(
            np.where(np.arange(128).reshape(2, 8, 8) == 77, np.nan, 0.0),
            "frame 1, element (1, 5) is nan",
        ),
        "inf npy": npy(np.full((8, 8), np.inf), "frame 0, element (0, 0) is inf"),
        "huge header": frames_only(
            lambda tmp: _npy_header_only(tmp / "bad.npy", (10**7, 8, 8)), "(memory)"
        ),
        "empty npy": npy(np.zeros((0, 8, 8)), "no frames"),
        # the message named no file ("read length must be non-negative or -1")
        "negative shape": frames_only(
            lambda tmp: _npy_header_only(tmp / "bad.npy", (-2, 8, 8)), "negative dimension"
        ),
        "negative element shape": frames_only(
            lambda tmp: _npy_header_only(tmp / "bad.npy", (2, -8, 8)), "negative dimension"
        ),
        # truncated and corrupt .npy
        "cut data": frames_only(lambda tmp: _cut(_good_npy(tmp), -100), "truncated"),
        "cut header": frames_only(lambda tmp: _cut(_good_npy(tmp), 20), "not a readable .npy file"),
        "empty file npy": text("", "not a readable .npy file", name="bad.npy"),
        "not npy": text("time_s,e_0_0\n", "not a readable .npy file", name="bad.npy"),
        "extra bytes": frames_only(
            lambda tmp: _write_binary(tmp / "x.npy", _good_npy(tmp).read_bytes() + b"junk"),
            "extra bytes",
        ),
        # CSV header
        "empty csv": text("", "empty file (no header)"),
        "header only": csv_rows([], "no frames"),
        "bad name": csv_rows(
            [good_row],
            "line 1, field 3: 'pressure' is not e_<row>_<col>",
            header=["time_s", "e_0_0", "pressure"],
        ),
        "time not first": csv_rows(
            [good_row],
            "line 1, field 2: 'time_s' must be the first column",
            header=["e_0_0", "time_s"],
        ),
        "wrong order": csv_rows(
            [good_row],
            "line 1, field 3: expected 'e_0_1', got 'e_1_0'",
            header=["time_s", "e_0_0", "e_1_0", *_header()[3:]],
        ),
        "missing element": csv_rows(
            [good_row[:-5]], "line 1, field 65: expected 'e_7_7', missing", header=_header()[:-1]
        ),
        "header 4x4": csv_rows(
            [",".join(["0"] * 17)], "the header names 4 x 4 elements", header=_header(shape=(4, 4))
        ),
        "header 8x9": csv_rows(
            [good_row], "the header names 8 x 9 elements", header=_header(shape=(8, 9))
        ),
        # CSV rows
        "missing field": csv_rows([good_row, good_row[:-5]], "line 3 has 64 fields, the header 65"),
        "extra field": csv_rows([good_row + ",0.1"], "line 2 has 66 fields, the header 65"),
        "non-numeric": csv_rows(
            [good_row, _row(4, "abc")],
            "line 3, field e_0_4: not a number ('abc')",
        ),
        "empty cell": csv_rows([_row(0, "")], "line 2, field e_0_0: not a number ('')"),
        "nan cell": csv_rows(
            [_row(1, "nan"), _row(2, "nan")], "line 2, field e_0_1: nan is not finite"
        ),
        "inf time": csv_rows(
            [good_row, row_t(float("inf"))], "line 3, field time_s: inf is not finite"
        ),
        "not utf8": frames_only(
            lambda tmp: _write_binary(tmp / "bad.csv", b"time_s,e_0_0\n\xff\xfe,1\n"),
            "not UTF-8 text (undecodable byte b'\\xff')",
        ),
        "nul byte": text(",".join(_header()) + "\n" + "0\x00" + good_row[1:] + "\n", "line 2"),
        # timestamps
        "time repeats": csv_rows(
            [row_t(0.0), row_t(0.04), row_t(0.04)],
            "line 4, field time_s: times must increase strictly",
        ),
        "time decreases": csv_rows(
            [row_t(1.0), row_t(0.5)], "line 3, field time_s: times must increase strictly"
        ),
        "ts short npy": with_timestamps(
            lambda tmp: _write_npy(tmp / "t.npy", times[:3]), "3 timestamps for 4 frames"
        ),
        "ts long csv": with_timestamps(
            lambda tmp: _write_text(
                tmp / "t.csv", "time_s\n" + "\n".join(map(str, range(5))) + "\n"
            ),
            "5 timestamps for 4 frames",
        ),
        "ts decreasing": with_timestamps(
            lambda tmp: _write_npy(tmp / "t.npy", times[::-1]),
            "entry 1: times must increase strictly",
        ),
        "ts csv repeats": with_timestamps(
            lambda tmp: _write_text(tmp / "t.csv", "time_s\n0\n1\n1\n2\n"),
            "line 4, field time_s: times must increase",
        ),
        "ts nan": with_timestamps(
            lambda tmp: _write_npy(tmp / "t.npy", np.array([0, np.nan, 2, 3])),
            "entry 1: time nan is not finite",
        ),
        "ts 2-d": with_timestamps(
            lambda tmp: _write_npy(tmp / "t.npy", times[:, None]), "timestamps must have shape (N,)"
        ),
        "ts header": with_timestamps(
            lambda tmp: _write_text(tmp / "t.csv", "t\n0\n1\n2\n3\n"), "the one column 'time_s'"
        ),
        "ts two columns": with_timestamps(
            lambda tmp: _write_text(tmp / "t.csv", "time_s\n0\n1,2\n2\n3\n"),
            "line 3 has 2 fields, the header 1",
        ),
        "ts given twice": with_timestamps(
            lambda tmp: _write_npy(tmp / "t.npy", times),
            "has its own time_s column",
            frames_csv_times=times,
        ),
        "ts missing": with_timestamps(lambda tmp: tmp / "t.npy", "no such file"),
        "ts suffix": with_timestamps(
            lambda tmp: _write_text(tmp / "t.txt", "time_s\n"), "unsupported file type '.txt'"
        ),
        # calibration files
        "cal missing": with_calibration(lambda tmp: tmp / "cal.npz", "no such file"),
        "cal suffix": with_calibration(
            lambda tmp: _write_npy(tmp / "cal.npy", ok["offset"]), "unsupported file type '.npy'"
        ),
        "cal not zip": with_calibration(
            lambda tmp: _write_text(tmp / "cal.npz", "hello"), "not a readable .npz archive"
        ),
        "cal no offset": with_calibration(
            lambda tmp: npz(tmp, sensitivity=ok["sensitivity"]),
            "no array 'offset' (arrays: sensitivity)",
        ),
        "cal shape": with_calibration(
            lambda tmp: npz(tmp, sensitivity=np.ones((4, 4)), offset=ok["offset"]),
            "array 'sensitivity' has shape (4, 4)",
        ),
        "cal zero gain": with_calibration(
            lambda tmp: npz(
                tmp, sensitivity=np.where(np.eye(8) > 0, 0.0, 230.0), offset=ok["offset"]
            ),
            "sensitivity must be > 0 counts per N (element (0, 0) is 0)",
        ),
        "cal nan offset": with_calibration(
            lambda tmp: npz(tmp, sensitivity=ok["sensitivity"], offset=np.full((8, 8), np.nan)),
            "offset element (0, 0) is nan",
        ),
        "cal complex": with_calibration(
            lambda tmp: npz(
                tmp, sensitivity=ok["sensitivity"].astype(complex), offset=ok["offset"]
            ),
            "dtype complex128",
        ),
        "cal truncated": with_calibration(
            lambda tmp: _cut(npz(tmp, **ok), -300), "not a readable .npz archive"
        ),
    }


BAD = _bad_cases()


@pytest.mark.parametrize("case", sorted(BAD), ids=sorted(BAD))
def test_bad_files_give_one_value_error_naming_the_file_and_write_nothing(tmp_path, case):
    kwargs, bad, fragment = BAD[case](tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    out = tmp_path / "out" / "estimates.csv"
    with pytest.raises(ValueError) as info:
        recordings.locate_file(**kwargs, out_path=out)
    message = str(info.value)
    assert type(info.value) is ValueError
    assert message.startswith(f"{bad}: "), message
    assert fragment in message, message
    assert "\n" not in message
    assert not out.exists() and not out.with_suffix(".json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no output, no temporaries


def test_bad_frames_raise_from_read_frames_too(tmp_path):
    path = _write_npy(tmp_path / "b.npy", np.zeros((2, 4, 4)))
    with pytest.raises(ValueError, match=r"b\.npy: frames are 4 x 4 elements"):
        recordings.read_frames(path)


def test_paths_of_the_wrong_type_and_outputs_that_would_overwrite_inputs(tmp_path):
    path = recordings.write_example(tmp_path / "rec.csv", n_frames=3)
    text = path.read_text()
    with pytest.raises(TypeError, match="path must be a path"):
        recordings.read_frames(3)
    with pytest.raises(ValueError, match="would overwrite the input file"):
        recordings.locate_file(path, path)
    with pytest.raises(ValueError, match=r"unsupported file type '\.npy'"):
        recordings.locate_file(path, tmp_path / "est.npy")
    with pytest.raises(ValueError, match=r"unsupported file type '\.txt'"):
        recordings.write_example(tmp_path / "rec.txt")
    with pytest.raises(ValueError, match="n_frames must be an integer"):
        recordings.write_example(tmp_path / "rec.npy", n_frames=0)
    with pytest.raises(ValueError, match="seed must be an integer"):
        recordings.write_example(tmp_path / "rec.npy", seed=-1)
    with pytest.raises(ValueError, match="raw must be True or False"):
        recordings.write_example(tmp_path / "rec.npy", raw=1)
    with pytest.raises(ValueError, match="threshold applies only"):  # before reading anything
        recordings.locate_file(tmp_path / "absent.npy", scheme="peak", threshold=0.2)
    assert path.read_text() == text
    assert not (tmp_path / "rec.npy").exists()


# --- the estimates CSV ----------------------------------------------------------------------


def test_write_estimates_reads_back_with_dictreader_and_io_read_csv(tmp_path):
    frames = _render(n=6)
    frames[2] = 0.0  # an unloaded frame: nothing found, NaN position
    rec = recordings.read_frames(_write_npy(tmp_path / "rec.npy", frames))
    est = recordings.locate_recording(rec)
    assert not est.found[2] and np.isnan(est.arc_mm[2]) and est.found.sum() == 5
    path = recordings.write_estimates(tmp_path / "est.csv", est)
    assert path == tmp_path / "est.csv"
    cols = est.columns()
    assert list(cols) == list(recordings.ESTIMATE_COLUMNS)
    back = io.read_csv(path)
    assert list(back) == list(recordings.ESTIMATE_COLUMNS)
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6
    for name in recordings.ESTIMATE_COLUMNS:
        if name == "found":
            np.testing.assert_array_equal(back[name], est.found)
            assert [r[name] for r in rows] == ["false" if k == 2 else "true" for k in range(6)]
            continue
        from_dict = np.array([float(r[name]) for r in rows])
        np.testing.assert_array_equal(from_dict, back[name])  # the same text, the same value
        np.testing.assert_allclose(back[name], cols[name], rtol=CSV_RTOL, atol=0)  # 10 digits
    sidecar = json.loads(path.with_suffix(".json").read_text())
    assert sidecar["columns"] == list(recordings.ESTIMATE_COLUMNS)
    assert sidecar["parameters"] == est.parameters
    assert sidecar["parameters"]["source"] == str(tmp_path / "rec.npy")
    assert sidecar["parameters"]["n_frames"] == 6


def test_locate_file_writes_the_same_estimates_it_returns(tmp_path):
    raw = recordings.write_example(tmp_path / "r.csv", raw=True, n_frames=8)
    cal = recordings.example_calibration_path(raw)
    est = recordings.locate_file(raw, tmp_path / "o.csv", calibration_path=cal, scheme="fit")
    back = io.read_csv(tmp_path / "o.csv")
    np.testing.assert_allclose(back["arc_mm"], est.arc_mm, rtol=CSV_RTOL, atol=0)
    assert est.parameters["calibration"] == str(cal)
    assert est.parameters["threshold"] is None
    assert [p for p in os.listdir(tmp_path) if p.endswith(".tmp")] == []


def test_summary_reports_frames_found_fraction_ranges_and_units(tmp_path):
    est = recordings.locate_file(recordings.write_example(tmp_path / "rec.npy"))
    text = est.summary()
    lines = text.splitlines()
    assert 4 <= len(lines) <= 8
    assert "50 frames over 1.960 s" in lines[0]
    assert "contact found in 50 of 50 frames (100.0 %)" in text
    arc = est.arc_mm
    assert f"arc   mean {arc.mean():+.3f} mm, range [{arc.min():+.3f}, {arc.max():+.3f}] mm" in text
    assert "deg" in text and f"force mean {est.force_n.mean():.3f} N" in text
    none = recordings.locate_recording(recordings.Recording(np.zeros((3, 8, 8))))
    assert "contact found in 0 of 3 frames (0.0 %)" in none.summary()
    assert "no contact found" in none.summary()


def test_the_npz_is_a_plain_stored_zip_with_fixed_timestamps(tmp_path):
    path = recordings.write_calibration(tmp_path / "c.npz", np.ones((8, 8)), np.zeros((8, 8)))
    with zipfile.ZipFile(path) as z:
        infos = z.infolist()
    assert [i.filename for i in infos] == ["sensitivity.npy", "offset.npy"]
    assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}

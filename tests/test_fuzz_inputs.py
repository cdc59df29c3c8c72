"""Property-based fuzzing of what a user types around the analysis: configurations whose keys
fight each other, output paths, and cached sweep rows. Every input gives a correct answer or
one clear line naming what was typed; nothing else escapes (profiles: ``tests/conftest.py``).
"""

import math

from hypothesis import given
from hypothesis import strategies as st

from tactstiff import config, io
from tactstiff.studies.design import valid_row
from tactstiff.sweep import _load_chunk

KEYS = {(k.section, k.name): k for k in config.KEYS}


def _value(key):
    """Values of one key: inside its range, at and beyond its ends, and of the wrong type."""
    if key.choices:
        return st.sampled_from([*key.choices, "other", 1])
    low, high = float(key.low), float(key.high)
    inside = (
        st.integers(math.ceil(low), int(high))
        if key.kind is int
        else st.floats(low, high, allow_nan=False)
    )
    edges = st.sampled_from([low, high, low - 1, high * 10, -high, math.inf, math.nan, "1", None])
    return st.one_of(inside, inside, edges)


@st.composite
def configurations(draw):
    """A mapping of a few keys, each section's keys drawn together so that rules between keys
    (the array on the tip, the cover, the rates, the grasp and the weight) are exercised."""
    chosen = draw(st.lists(st.sampled_from(sorted(KEYS)), min_size=1, max_size=8, unique=True))
    data: dict = {}
    for section, name in chosen:
        data.setdefault(section, {})[name] = draw(_value(KEYS[(section, name)]))
    return data


@given(configurations())
def test_any_configuration_loads_or_is_refused_in_one_line(data):
    try:
        cfg = config.from_mapping(data, "fuzz.toml")
    except ValueError as exc:
        text = str(exc)
        assert text.startswith("fuzz.toml: ") and "\n" not in text and len(text) < 600
        return
    for section, given_keys in data.items():
        for name in given_keys:
            key = KEYS[(section, name)]
            got = cfg.values[section][name]
            if not key.choices:
                assert key.low <= float(got) <= key.high


NAMES = st.one_of(
    st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=40),
    st.sampled_from(["", ".", "..", "/", "/proc/x.csv", "a" * 300 + ".csv", "sub/../t.csv"]),
)


@given(NAMES)
def test_any_output_path_is_written_or_refused_naming_it(tmp_path_factory, name):
    folder = tmp_path_factory.mktemp("out")
    (folder / "file").write_text("x")
    target = name if name.startswith("/") or name == "" else str(folder / name)
    try:
        io.write_csv(target, {"x": [1.0, 2.0]}, parameters={})
    except ValueError as exc:
        assert "\n" not in str(exc)
    except OSError as exc:
        assert exc.filename is not None and ".tmp" not in str(exc.filename)
    else:
        assert io.read_csv(target)["x"].tolist() == [1.0, 2.0]


ROW_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10, 10),
    st.text(max_size=5),
    st.none(),
    st.booleans(),
)
ROW_KEYS = st.sampled_from(
    ["p_success", "p_hull_low", "p_hull_high", "found_fraction", "rate_hz", "pitch_mm", "x"]
)


@given(st.lists(st.dictionaries(ROW_KEYS, ROW_VALUES, max_size=7), min_size=1, max_size=3))
def test_any_cached_row_is_used_only_when_plausible(tmp_path_factory, rows):
    import json

    from tactstiff.sweep import CACHE_FORMAT

    folder = tmp_path_factory.mktemp("chunks")
    chunk = [{"i": k} for k in range(len(rows))]
    path = folder / "chunk.json"
    document = {
        "format": CACHE_FORMAT,
        "key": "k",
        "function": "f",
        "points": chunk,
        "rows": [{**c, **r} for c, r in zip(chunk, rows, strict=True)],
    }
    path.write_text(json.dumps(document, allow_nan=True))
    loaded = _load_chunk(path, "k", "f", chunk, valid_row)  # never raises
    if loaded is not None:
        for row in loaded:
            assert 0 <= row["p_hull_low"] <= row["p_success"] <= row["p_hull_high"] <= 1
            assert 0 <= row["found_fraction"] <= 1 and row["rate_hz"] > 0

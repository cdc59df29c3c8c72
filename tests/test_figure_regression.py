"""Figure regression (pytest-mpl, hash mode): an unintended change to any figure fails `make test`.

Each test returns a figure drawn exactly as `make figures` draws it; with ``--mpl`` pytest-mpl
renders it to PNG and compares its SHA-256 with ``tests/mpl_hashes.json``. The hashes depend
on the pinned matplotlib and freetype (requirements.lock). After an *intended* change,
regenerate them with ``make mpl-hashes``
(``pytest tests/test_figure_regression.py --mpl-generate-hash-library=tests/mpl_hashes.json``)
and commit the JSON with the change. Without ``--mpl`` the tests only check that the figures draw.
"""

from pathlib import Path

import pytest

from tactstiff import figures

HASHES = str(Path(__file__).with_name("mpl_hashes.json"))
compare = pytest.mark.mpl_image_compare(hash_library=HASHES, style="default", deterministic=True,
                                        savefig_kwargs={"dpi": 100})  # fmt: skip


@compare
def test_figure2():
    return figures.figure2(save=False)


@compare
def test_sec52_tip_error():
    return figures.figure_tip_error(save=False)


@compare
def test_sec52_insertion_success():
    return figures.figure_insertion_success(save=False)

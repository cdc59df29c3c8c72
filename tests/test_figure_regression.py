"""Figure regression (pytest-mpl, hash mode): an unintended change to any figure fails `make test`.

Every figure of ``figures.ALL_FIGURES`` is drawn exactly as `make figures` draws it; with
``--mpl`` pytest-mpl renders it to PNG and compares its SHA-256 with
``tests/mpl_hashes.json``. The hashes depend on the pinned matplotlib and freetype
(requirements.lock). After an *intended* change, regenerate them with ``make mpl-hashes``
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
@pytest.mark.parametrize("name", list(figures.ALL_FIGURES))
def test_figure(name):
    return figures.ALL_FIGURES[name](save=False)

"""Figure regression (pytest-mpl, hash mode): an unintended change to any figure fails `make test`.

Every figure output of :data:`tactstiff.pipeline.OUTPUTS` is computed by its study and drawn
by its plot function exactly as `make figures` draws it; with ``--mpl`` pytest-mpl renders it
to PNG and compares its SHA-256 with ``tests/mpl_hashes.json``. The hashes depend on the
pinned matplotlib and freetype (requirements.lock). After an *intended* change, regenerate
them with ``make mpl-hashes`` and commit the JSON with the change. Without ``--mpl`` the tests
only check that the figures draw.
"""

from pathlib import Path

import pytest

from tactstiff import pipeline

HASHES = str(Path(__file__).with_name("mpl_hashes.json"))
compare = pytest.mark.mpl_image_compare(
    hash_library=HASHES, style="default", deterministic=True, savefig_kwargs={"dpi": 100}
)
FIGURES = [name for name, out in pipeline.OUTPUTS.items() if out.files == "figure"]
_RESULTS: dict = {}  # one computation of each study for the whole module


@compare
@pytest.mark.parametrize("name", FIGURES)
def test_figure(name):
    return pipeline.compute(name, _RESULTS).plot()

# tactstiff: `make figures` regenerates every figure and data file; `make test` runs every test.
# Both build .venv from the pinned requirements.lock on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
export MPLBACKEND := Agg
export PYTHONHASHSEED := 0

.PHONY: figures test test-hand test-portable check-data sensitivity fuzz sweep lint format readme bench notebooks report \
	mpl-baseline clean venv

venv: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	touch $(STAMP)

# Every figure and data file (the pipeline), then the README's claims table.
figures: $(STAMP)
	$(PY) -m tactstiff figures

test: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .
	$(PY) -m pytest -n 2 --dist loadfile --nbval --nbval-current-env \
		--nbval-sanitize-with tests/nbval.cfg --mpl -m "not hand_flow"
	$(PY) -m tactstiff check-data --quiet

# The whole flow for a hand unlike the paper's in every configuration key (make report CONFIG=:
# the pipeline, the claims and every chapter executed for it), checked for paper labels and
# grouped claims. About 2 minutes of Sec. 5 studies for a new hand: not part of `make test`.
test-hand: $(STAMP)
	$(PY) -m pytest tests/test_your_hand.py -m hand_flow -q

# Regenerate the data into a temporary folder and compare with data/ (numbers within their
# stated tolerances, text equal, Monte Carlo cells identical: tactstiff/reproducibility.py).
check-data: $(STAMP)
	$(PY) -m tactstiff check-data

# The data check under other code paths of this machine (one numba thread, numpy without
# AVX-512, numba for a generic CPU, no derivation cache), one at a time and together. Slow
# (numba recompiles for the generic CPU, about 2 min): not part of `make test`.
test-portable: $(STAMP)
	PY=$(PY) bash tests/portable.sh

# The Sec. 5 sensitivity study (Morris over every assumed parameter of the Sec. 5 box, then
# Sobol over those that matter; about 6 minutes, cached and resumable in .sweep/sensitivity):
# writes figures/ and data/sec5_sensitivity.*, whose nominal column the data check verifies.
# Then the design study's answer against its knobs (about 20 s): data/design_robustness.*,
# whose nominal row the data check verifies.
sensitivity: $(STAMP)
	$(PY) -m tactstiff sensitivity --write
	$(PY) -m tactstiff design-robustness --write

# The property-based fuzz suites with the long random profile (make test runs the short,
# derandomised one); prints how many generated inputs ran.
fuzz: $(STAMP)
	$(PY) -m pytest tests/test_fuzz_*.py -q --hypothesis-profile=fuzz

# The design study's full grid (every rows x cols of 4..32 elements, both electronics and
# read-outs, the three Sec. 5.2 schemes) on a Dask LocalCluster; chunks cached in .sweep/.
sweep: $(STAMP)
	$(PY) -m tactstiff design --all-shapes --sizes 4 5 6 8 12 16 20 24 32 --cache .sweep

lint: $(STAMP)
	$(PY) -m ruff check .
	$(PY) -m ruff format --check .

format: $(STAMP)
	$(PY) -m ruff format .
	$(PY) -m ruff check --fix .

# The README's paper-vs-reproduction table, generated from tactstiff.claims.
readme: $(STAMP)
	$(PY) -m tactstiff readme

bench: $(STAMP)
	$(PY) benchmarks/run.py

notebooks: $(STAMP)
	$(PY) -m jupyter nbconvert --to notebook --execute --inplace notebooks/*.ipynb

# The HTML report of every chapter; with CONFIG=FILE the chapters run for that hand
# (papermill parameters) into report/<config name>/.
report: $(STAMP)
	$(if $(CONFIG),,$(PY) -m tactstiff figures)
	$(PY) -m tactstiff.report $(if $(CONFIG),--config $(CONFIG))

# After an intended figure change: rewrite the pytest-mpl baseline images, look at them, then
# commit them (the test compares within an RMS tolerance: tests/test_figure_regression.py).
mpl-baseline: $(STAMP)
	$(PY) -m pytest tests/test_figure_regression.py -q --mpl-generate-path=tests/figure_baselines

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .ruff_cache report
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

# camber: `make demo` and `make test` work on a fresh machine (they create .venv themselves).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed-$(shell cat pyproject.toml | cksum | cut -d' ' -f1)

.PHONY: demo test test-slow bench lint clean venv docs

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -e '.[test,lint,dem]'
	rm -f $(VENV)/.installed-* && touch $(STAMP)

venv: $(STAMP)

# `camber verify` first: it derives the symbolic table (or finds it in the cache) without a time
# budget, so that `camber paper` (whose verification has a wall-clock budget) finds it cached.
demo: $(STAMP)
	$(VENV)/bin/camber verify
	$(VENV)/bin/camber paper --out out --force

test: $(STAMP)
	$(PY) -m pytest -q -n 2

test-slow: $(STAMP)
	$(PY) -m pytest -q -m slow

bench: $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,lint,bench,dem]'
	$(PY) benchmarks/run.py

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks examples scripts

# The documentation site (docs/_build/html): warnings are errors, every internal link is checked,
# the gallery (examples/) is executed, and a headless Chromium checks the site and the report.
DOCS_STAMP := $(VENV)/.docs-$(shell cat pyproject.toml | cksum | cut -d' ' -f1)

$(DOCS_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[test,lint,dem,docs]'
	rm -f $(VENV)/.docs-* && touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	bash docs/install_chromium.sh
	$(VENV)/bin/camber verify
	$(VENV)/bin/camber paper --out out --force
	rm -rf docs/_build/html docs/_build/doctrees
	$(VENV)/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html
	$(PY) docs/check_links.py docs/_build/html
	$(PY) docs/browser_check.py --site docs/_build/html --report out/report.html

clean:
	rm -rf out .pytest_cache .hypothesis build dist src/*.egg-info docs/_build docs/gallery \
		docs/api docs/sg_execution_times.rst

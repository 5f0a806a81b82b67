# The two set-up commands of the README: `make demo` and `make test`.
# Both create .venv in the checkout and install macrogen into it (nothing else is needed).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test lint generated clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,plot]'
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m macrogen demo

test: $(STAMP)
	$(PY) -m ruff check macrogen tests
	$(PY) -m ruff format --check macrogen tests
	$(PY) -m mypy macrogen
	$(PY) -m pytest -q

lint: $(STAMP)
	$(PY) -m ruff check --fix macrogen tests
	$(PY) -m ruff format macrogen tests

# Rewrite the committed generated encodings (CI fails when they are stale).
generated: $(STAMP)
	$(PY) -m macrogen regenerate

clean:
	rm -rf $(VENV) build *.egg-info

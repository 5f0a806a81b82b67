# The two set-up commands of the README: `make demo` and `make test`.
# Both create .venv in the checkout and install macrogen into it (nothing else is needed).
# The fd extra (Fast Downward's binaries, up-fast-downward) is installed too, so that the
# tests of `plan --backend fd` and of fd configurations in `bench` run rather than skip:
# measured, its install took 8-14 s and those tests 18 s (docs/pddl.md).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: demo test lint generated clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,plot,fd]'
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

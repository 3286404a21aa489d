# handarm developer tasks. `make report` and `make test` set everything up on a fresh machine.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: install test report lint bench docs clean

install: $(STAMP)

# setuptools tells every editable install, in a block of asterisks, that folders named like
# the package may shadow it; the message filter silences that notice alone (any other
# warning or error of the install still shows)
QUIET_EDITABLE := PYTHONWARNINGS="ignore:Editable installation"

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(QUIET_EDITABLE) $(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

report: $(STAMP)
	$(BIN)/handarm evaluate configs/all.yaml

bench: $(STAMP)
	$(BIN)/python -c "import control" 2>/dev/null || $(QUIET_EDITABLE) $(BIN)/python -m pip install --quiet -e '.[test,bench]'
	$(BIN)/python bench/bench_dpmi.py
	$(BIN)/python bench/bench_fit.py
	$(BIN)/python bench/bench_reports.py

docs: $(STAMP)
	$(BIN)/python docs/generate.py

# ruff over everything; mypy type-checks handarm_cli as configured in pyproject.toml
lint: $(STAMP)
	$(BIN)/ruff check handarm_cli tests bench docs
	$(BIN)/ruff format --check handarm_cli tests bench docs
	$(BIN)/mypy

clean:
	rm -rf $(VENV) build dist *.egg-info .pytest_cache .ruff_cache .mypy_cache reports/all
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

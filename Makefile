# bogie: two commands for a fresh machine, `make run` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
OUT ?= out
SCENARIO ?= scenarios/default.yaml
# Several test modules exercise numba kernels; compile once per session in a shared cache.
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache

.PHONY: setup run test test-slow test-all lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

setup: $(STAMP)

## run: set up and run the main job (model A on the shipped default scenario), then summarise it
run: $(STAMP)
	mkdir -p $(OUT)
	$(BIN)/bogie simulate $(SCENARIO) -o $(OUT)/default.h5
	$(BIN)/bogie inspect $(OUT)/default.h5
	$(BIN)/bogie report $(OUT)/default.h5 -o $(OUT)/default_report

## test: set up and pass the test suite (the slow validation tier runs in test-slow)
test: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow" -p no:cacheprovider

test-slow: $(STAMP)
	$(BIN)/python -m pytest -q -m "slow" -p no:cacheprovider

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -p no:cacheprovider

lint: $(STAMP)
	$(BIN)/ruff check bogie_cli tests bench

bench: $(STAMP)
	for f in bench/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) .numba_cache .pytest_cache

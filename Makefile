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

# The cluster stack (dask, distributed) is the extra [cluster]; a laptop install can drop it with
# `make setup EXTRAS=dev`.
EXTRAS ?= dev,cluster
# The numba kernels are compiled once into NUMBA_CACHE_DIR by the warm-up; it runs again only
# when a kernel source changes. numba keys a cached function on its own file only, so the
# package keeps its compiled code in NUMBA_CACHE_DIR/src-<key>, keyed by every source compiled
# code depends on (bogie_cli/numba_cache.py; a callee's edit is never run stale); the warm-up
# removes the folders of other source states, and old cache files are deleted first to bound
# the folder's size.
WARM := $(NUMBA_CACHE_DIR)/.warm
KERNEL_SOURCES := $(wildcard bogie_cli/engine/*.py bogie_cli/contact/*.py bogie_cli/control/*.py \
	bogie_cli/vehicle/*.py bogie_cli/benchmarks/*.py bogie_cli/studies/problems.py)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[$(EXTRAS)]"
	touch $(STAMP)

$(WARM): $(STAMP) $(KERNEL_SOURCES)
	if [ -d "$(NUMBA_CACHE_DIR)" ]; then find "$(NUMBA_CACHE_DIR)" -name '*.nb[ic]' -delete; fi
	$(BIN)/python -m bogie_cli.warmup
	mkdir -p $(NUMBA_CACHE_DIR) && touch $(WARM)

## setup: install into .venv and compile the numba kernels once (about a minute on 2 cores)
setup: $(WARM)

## run: set up and run the main job (model A on the shipped default scenario), then summarise it
run: $(WARM)
	mkdir -p $(OUT)
	$(BIN)/bogie simulate $(SCENARIO) -o $(OUT)/default.h5
	$(BIN)/bogie inspect $(OUT)/default.h5
	$(BIN)/bogie report $(OUT)/default.h5 -o $(OUT)/default_report

## test: set up and pass the test suite (the slow validation tier runs in test-slow)
test: $(WARM)
	$(BIN)/python -m pytest -q -m "not slow" -p no:cacheprovider

test-slow: $(WARM)
	$(BIN)/python -m pytest -q -m "slow and not full" -p no:cacheprovider

## test-full: full-size studies too long for CI (Paper A's 5100 designs: 25-60 min)
test-full: $(WARM)
	$(BIN)/python -m pytest -q -m "full" -p no:cacheprovider

test-all: $(WARM)
	$(BIN)/python -m pytest -q -p no:cacheprovider

lint: $(STAMP)
	$(BIN)/ruff check bogie_cli tests bench

bench: $(WARM)
	for f in bench/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) .numba_cache .pytest_cache

# finds: developer entry points. `make test` is what CI runs (.ci/run).
.PHONY: venv run test test-ray lint format bench clean

SHELL := /bin/bash
VENV := .venv
STAMP := $(VENV)/.synced
# `python3 -m uv` works when uv was installed with pip into a directory not on PATH.
UV := $(shell command -v uv 2>/dev/null || echo python3 -m uv)

# Caches must be absolute: numba and matplotlib resolve them from wherever they run.
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache
export MPLCONFIGDIR := $(CURDIR)/.mplconfig

venv: $(STAMP)

# Re-sync only when the project or the lock changes; --frozen never rewrites uv.lock.
$(STAMP): pyproject.toml uv.lock
	@command -v uv >/dev/null 2>&1 || python3 -m uv --version >/dev/null 2>&1 \
		|| python3 -m pip install --user uv || pip install uv
	$(UV) sync --frozen
	@touch $@

run: venv
	$(VENV)/bin/finds run +experiment=users_guide_sample

# pytest exits 5 when it collects no tests; that is not a failure here.
test: venv
	@mkdir -p $(MPLCONFIGDIR)
	@$(VENV)/bin/pytest -q; rc=$$?; \
		if [ $$rc -eq 5 ]; then echo "no tests collected"; exit 0; fi; exit $$rc

# The Ray launcher test on a local cluster: adds the optional `ray` extra to the venv.
test-ray: venv
	$(UV) sync --frozen --extra ray
	$(VENV)/bin/pytest -q -m ray

lint: venv
	$(VENV)/bin/ruff check . && $(VENV)/bin/ruff format --check .

format: venv
	$(VENV)/bin/ruff check --select I --fix .
	$(VENV)/bin/ruff format .

bench: venv
	$(VENV)/bin/python benchmarks/run.py
	$(VENV)/bin/python benchmarks/detection.py
	$(VENV)/bin/python benchmarks/sweep.py
	$(VENV)/bin/python benchmarks/metrics.py

# Caches and Hydra/benchmark scratch only: the run database (finds-db/) and .venv stay.
clean:
	rm -rf .numba_cache .mplconfig .pytest_cache .ruff_cache outputs multirun bench-out
	find . -path ./$(VENV) -prune -o -type d -name __pycache__ -exec rm -rf {} +

# Replication of Zhao et al. (2025). `make help` lists the targets.
# The first target that needs Python creates .venv from requirements.lock (exact versions).
SHELL := /bin/bash
.DELETE_ON_ERROR:
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
# One compilation cache for the project; only one recipe at a time compiles (see the results rule).
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache

SRC := $(wildcard replication/*.py)
CONF := $(shell find conf -name '*.yaml')
STRATEGIES := group2 group1 proposed
run = $(foreach c,$(STRATEGIES),$(foreach n,False True,$(foreach v,$(2),results/runs/$(1)_$(c)_v$(v)_neso$(n)/result.npz)))
RESULTS := $(call run,circle,0.25 0.5 1.0) $(call run,eight,0.25 0.5 1.0) $(call run,square,0.15 0.3 0.6)

.PHONY: all help test test-fast bench convergence results clean venv

all: results ## Main job: simulate the 54 runs of Tables 3-8 (figures, tables, REPORT.md: next issue)

help: ## List the targets
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | column -t -s $$'\t'

venv: $(VENV)/.installed ## Create the virtual environment from requirements.lock

$(VENV)/.installed: requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps -e .
	touch $@

results: $(RESULTS) ## The 54 result files under results/runs/

# One process runs all 54 (one compilation, two threads); each file is written atomically.
$(RESULTS) &: $(SRC) $(CONF) | $(VENV)/.installed
	$(PY) -m replication.batch

test: $(VENV)/.installed ## Run the test suite (theory, model, numerics, config checks)
	$(PY) -m pytest -q

bench: $(VENV)/.installed ## Benchmark: 54 runs wall time, time per step, ratio against solve_ivp
	$(PY) -m replication.bench

convergence: $(VENV)/.installed ## Step-convergence study that fixes sim.step (writes results/convergence.csv)
	$(PY) -m replication.convergence

clean: ## Remove everything `make all` makes (keeps .venv)
	rm -rf results .numba_cache outputs multirun
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

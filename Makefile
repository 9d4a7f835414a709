# Replication of Zhao et al. (2025). `make help` lists the targets.
# results -> figures, tables, claims -> REPORT.md. The first target that needs Python creates .venv.
SHELL := /bin/bash
.DELETE_ON_ERROR:
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
# One compilation cache for the project, filled by a single recipe (warm) before any parallel one reads it.
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache
export SOURCE_DATE_EPOCH := 0
export MPLBACKEND := Agg
# single-threaded numerics everywhere: parallelism comes from jobs (threads, joblib workers), not BLAS
export OMP_NUM_THREADS := 1
export OPENBLAS_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

STRATEGIES := group2 group1 proposed
# the paper's three speeds per path, read from conf/trajectory/<path>.yaml (the single source)
speeds_of = $(shell sed -n 's/^speeds: *\[\([^]]*\)\].*/\1/p' conf/trajectory/$(1).yaml | tr -d ,)
SPEEDS_circle := $(call speeds_of,circle)
SPEEDS_eight := $(call speeds_of,eight)
SPEEDS_square := $(call speeds_of,square)
# runs(traj, neso-list): the result files of one trajectory
runs = $(foreach c,$(STRATEGIES),$(foreach n,$(2),$(foreach v,$(SPEEDS_$(1)),results/runs/$(1)_$(c)_v$(v)_neso$(n)/result.npz)))
RUNS_circle := $(call runs,circle,False True)
RUNS_eight := $(call runs,eight,False True)
RUNS_square := $(call runs,square,False True)
RESULTS := $(RUNS_circle) $(RUNS_eight) $(RUNS_square)

M := replication
SIM_SRC := $(addprefix $(M)/,__init__.py nonlinearities.py plant.py disturbance.py trajectory.py kinematic.py \
  command_filter.py sliding_mode.py observer.py params.py simulation.py metrics.py result.py outputs.py batch.py)
BASE_CONF := conf/config.yaml $(wildcard conf/plant/*.yaml conf/controller/*.yaml)
WARM := .numba_cache/.warm
FIG_SRC := $(M)/figures.py $(M)/tables.py $(M)/outputs.py $(M)/result.py

TABLES := $(foreach n,3 4 5 6 7 8,$(foreach e,csv md tex,tables/table$(n).$(e))) tables/all.csv
fig = figures/fig$(1)_$(2).pdf figures/fig$(1)_$(2).png
FIGS_circle := $(call fig,04,circle_paths_noneso) $(call fig,05,circle_paths_neso) $(call fig,06,circle_pose_errors) \
  $(call fig,07,circle_velocity_errors) $(call fig,08,circle_control)
FIGS_eight := $(call fig,09,eight_paths_noneso) $(call fig,10,eight_paths_neso) $(call fig,11,eight_pose_errors) \
  $(call fig,12,eight_velocity_errors) $(call fig,13,eight_control)
FIGS_square := $(call fig,14,square_paths_noneso) $(call fig,15,square_paths_neso) $(call fig,16,square_pose_errors) \
  $(call fig,17,square_velocity_errors) $(call fig,18,square_control)
FIGURES := $(FIGS_circle) $(FIGS_eight) $(FIGS_square)
ANALYSES := results/claims.csv results/theory.json results/sensitivity.csv results/convergence.csv

STUDIES := predefined_times eps omega0 sat_layer step disturbance montecarlo saturation mismatch
ABL_MD := $(foreach s,$(STUDIES),results/ablations/$(s).md)
LAUNCHER ?= local

.PHONY: all help test bench results figures tables report ablations clean venv

all: results figures tables report ## Everything: 54 runs, Figures 4-18, Tables 3-8, claims, sensitivity, REPORT.md

help: ## List the targets
	@grep -E '^[a-zA-Z_-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | column -t -s $$'\t'

venv: $(VENV)/.installed ## Create the virtual environment from requirements.lock

$(VENV)/.installed: requirements.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps -e .
	touch $@

$(WARM): $(SIM_SRC) $(M)/theory.py | $(VENV)/.installed
	$(PY) -m replication.batch --warm
	@mkdir -p $(@D) && touch $@

results: $(RESULTS) ## The 54 result files under results/runs/ (one per Table 3-8 cell)

# One process per experiment (one compilation load, two threads); each file is written atomically.
$(RUNS_circle) &: conf/experiment/circle.yaml conf/trajectory/circle.yaml $(BASE_CONF) $(SIM_SRC) $(WARM)
	$(PY) -m replication.batch --experiment circle
$(RUNS_eight) &: conf/experiment/eight.yaml conf/trajectory/eight.yaml $(BASE_CONF) $(SIM_SRC) $(WARM)
	$(PY) -m replication.batch --experiment eight
$(RUNS_square) &: conf/experiment/square.yaml conf/trajectory/square.yaml $(BASE_CONF) $(SIM_SRC) $(WARM)
	$(PY) -m replication.batch --experiment square

tables: $(TABLES) ## Tables 3-8: paper, ours, ratio (CSV, Markdown, LaTeX)
$(TABLES) &: $(RESULTS) data/paper_tables.csv $(M)/tables.py
	$(PY) -m replication.tables

figures: $(FIGURES) ## Figures 4-18 (PDF and PNG)
define figure_rule
$(call fig,$(1),$(2)) &: $(RUNS_$(3)) $(FIG_SRC)
	$(PY) -m replication.figures $(1)
endef
$(eval $(call figure_rule,04,circle_paths_noneso,circle))
$(eval $(call figure_rule,05,circle_paths_neso,circle))
$(eval $(call figure_rule,06,circle_pose_errors,circle))
$(eval $(call figure_rule,07,circle_velocity_errors,circle))
$(eval $(call figure_rule,08,circle_control,circle))
$(eval $(call figure_rule,09,eight_paths_noneso,eight))
$(eval $(call figure_rule,10,eight_paths_neso,eight))
$(eval $(call figure_rule,11,eight_pose_errors,eight))
$(eval $(call figure_rule,12,eight_velocity_errors,eight))
$(eval $(call figure_rule,13,eight_control,eight))
$(eval $(call figure_rule,14,square_paths_noneso,square))
$(eval $(call figure_rule,15,square_paths_neso,square))
$(eval $(call figure_rule,16,square_pose_errors,square))
$(eval $(call figure_rule,17,square_velocity_errors,square))
$(eval $(call figure_rule,18,square_control,square))

results/claims.csv results/features.csv &: $(RESULTS) $(M)/claims.py
	$(PY) -m replication.claims
results/theory.json results/theory.md &: $(SIM_SRC) $(M)/theory.py $(WARM)
	$(PY) -m replication.theory
results/sensitivity.csv: $(SIM_SRC) $(M)/claims.py $(M)/sensitivity.py $(BASE_CONF) $(wildcard conf/experiment/*.yaml conf/trajectory/*.yaml) $(WARM)
	$(PY) -m replication.sensitivity
results/convergence.csv: $(SIM_SRC) $(M)/convergence.py $(BASE_CONF) $(wildcard conf/experiment/*.yaml conf/trajectory/*.yaml) $(WARM)
	$(PY) -m replication.convergence

report: REPORT.md ## REPORT.md from report/REPORT.src.md and the generated pieces
REPORT.md: report/REPORT.src.md $(M)/report.py $(TABLES) $(FIGURES) $(ANALYSES) results/theory.md $(wildcard results/ablations/*.md)
	$(PY) -m replication.report

ablations: $(ABL_MD) ## Hydra multirun studies (conf/study/*.yaml) -> tables, figures/ablations/, REPORT.md sections
	$(MAKE) REPORT.md

# One multirun per study (LAUNCHER=local: joblib on both cores; LAUNCHER=slurm on a cluster).
define study_rule
results/ablations/$(1)/.done: conf/study/$(1).yaml conf/hydra/launcher/$(LAUNCHER).yaml $(BASE_CONF) $(SIM_SRC) $(M)/simulate.py $(WARM)
	rm -rf results/ablations/$(1)
	time $(PY) -m replication.simulate -m +study=$(1) hydra/launcher=$(LAUNCHER)
	touch $$@
results/ablations/$(1).md results/ablations/$(1).csv figures/ablations/$(1).pdf figures/ablations/$(1).png &: results/ablations/$(1)/.done $(M)/aggregate.py $(FIG_SRC) $(M)/claims.py
	$(PY) -m replication.aggregate $(1)
endef
$(foreach s,$(STUDIES),$(eval $(call study_rule,$(s))))

test: $(VENV)/.installed ## The test suite: theory, model, numerics, config checks, claims ledger
	$(PY) -m pytest -q

bench: $(VENV)/.installed ## Benchmark: 54 runs wall time, time per step, ratio against solve_ivp
	$(PY) -m replication.bench

clean: ## Remove everything `make all` makes (keeps .venv)
	rm -rf results figures/*.pdf figures/*.png figures/ablations tables/*.csv tables/*.md tables/*.tex REPORT.md .numba_cache
	find . -name __pycache__ -type d -prune -not -path './.venv/*' -exec rm -rf {} +

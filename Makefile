# Replication of Zhao et al. (2025). `make help` lists the targets.
# results -> figures, tables, claims -> REPORT.md. The first target that needs Python creates .venv.
# No list is typed here.  targets.mk (committed: read it) lists the targets of the paper's design, the 54
# run files, Figures 4-18, Tables 3-8 and the studies, and the conf/ files each target's runs read;
# .build/deps.mk the source files of each module.  `python -m replication make` writes both from the
# package and conf/, and make rewrites them when those change (about a second); make -n and make -q write
# nothing (they read the lists as they are).
SHELL := /bin/bash
# A supported interpreter (3.11-3.13: Hydra 1.3.8 and the pinned numba); PYTHON=... chooses another.
PYTHON ?= $(firstword $(foreach v,3.11 3.12 3.13,$(shell command -v python$(v) 2>/dev/null)))
VENV := .venv
PY := $(VENV)/bin/python
SUPPORTED := import sys; sys.exit(not (3, 11) <= sys.version_info[:2] <= (3, 13))
# A .venv of an unsupported interpreter, or one whose install did not finish, is rebuilt from scratch by the
# recipe of $(VENV)/.installed (FORCE makes it run); reading the Makefile only looks (make -n, make help).
VENV_USABLE := $(shell [ -f $(VENV)/.installed ] && $(PY) -c '$(SUPPORTED)' 2>/dev/null && echo yes)
# grouped targets (&:) and their .FEATURES entry arrived in GNU Make 4.3
ifeq ($(filter grouped-target,$(.FEATURES)),)
$(error this Makefile needs GNU Make 4.3 or newer (grouped targets "&:"); this is make $(MAKE_VERSION))
endif
export SOURCE_DATE_EPOCH := 0
export MPLBACKEND := Agg
# single-threaded numerics everywhere: parallelism comes from jobs (threads, joblib workers), not BLAS
export OMP_NUM_THREADS := 1
export OPENBLAS_NUM_THREADS := 1
export MKL_NUM_THREADS := 1
# As many recipes at once as the machine has cores (`make -j1 ...` or `make -jN` overrides; the timings of
# README.md are measured so); one at a time when clean is a goal, which must not run beside a build.
ifeq ($(filter clean,$(MAKECMDGOALS)),)
MAKEFLAGS += -j$(shell nproc 2>/dev/null || echo 2)
endif

M := replication
include targets.mk
DEPS_MK := .build/deps.mk
-include $(DEPS_MK)
# The lists are rewritten when the package or conf/ changes (make then restarts with them), except for the
# targets that need no list and under make -n or -q, which must not write anything.  Not on the
# configuration that make itself writes (best_fit.yaml: the reading search's output).
GENERATED_CONF := conf/reading/best_fit.yaml
DRY_RUN := $(findstring n,$(firstword -$(MAKEFLAGS)))$(findstring q,$(firstword -$(MAKEFLAGS)))
NO_LISTS := clean help venv lint test test-all bench
ifeq ($(DRY_RUN),)
ifneq ($(filter-out $(NO_LISTS),$(or $(MAKECMDGOALS),all)),)
LIST_INPUTS := $(filter-out $(GENERATED_CONF),$(shell find $(M) -name '*.py') $(wildcard conf/*.yaml conf/*/*.yaml))
.PRECIOUS: targets.mk
targets.mk: $(LIST_INPUTS) | $(VENV)/.installed
	$(PY) -m $(M).make targets --previous $@ > $@.tmp && mv $@.tmp $@
$(DEPS_MK): $(LIST_INPUTS) | $(VENV)/.installed
	@mkdir -p $(@D)
	$(PY) -m $(M).make deps > $@.tmp && mv $@.tmp $@
endif
endif

# One compilation per source tree (the numba cache folder is named by a hash of the package's sources),
# filled by a single recipe before any parallel one reads it.
WARM := $(or $(CACHE_DIR),.numba_cache)/.warm
RESULTS := $(foreach p,$(PATHS),$(RUNS_$(p)))
fig = figures/$(FIGURE_$(1)).pdf figures/$(FIGURE_$(1)).png
FIGURES := $(foreach n,$(FIGURE_NUMBERS),$(call fig,$(n)))
TABLES := $(foreach n,$(TABLE_NUMBERS),$(foreach e,csv md tex,tables/table$(n).$(e))) tables/all.csv
ANALYSES := results/claims.csv results/theory.json results/sensitivity.csv results/convergence.csv
READINGS := results/readings.csv results/readings_factors.csv results/readings_cv.csv results/readings_best_fit.csv $(GENERATED_CONF)
READINGS_FIG := figures/readings.pdf figures/readings.png
ABL_MD := $(foreach s,$(STUDIES),results/ablations/$(s).md)
VERDICT := results/scorecard.csv
BAND := results/band.csv
ALT_BAND := results/band_alternatives.csv
VERDICT_FIGS := $(foreach k,cells claims sensitivity,$(foreach e,pdf png,figures/verdict_$(k).$(e)))
LAUNCHER ?= batch
ABL_OUT := $(foreach s,$(STUDIES),results/ablations/$(s).md results/ablations/$(s).csv figures/ablations/$(s).pdf figures/ablations/$(s).png)
DIGITAL := results/digital_1khz
DIGITAL_TABLES := $(foreach n,$(TABLE_NUMBERS),$(foreach e,csv md tex,tables/digital_1khz/table$(n).$(e))) tables/digital_1khz/all.csv
DEPLOYED := $(foreach f,cells errors claims features,results/deployed/$(f).csv)
# No target is ever deleted, neither when its recipe fails nor on Ctrl-C: most are committed, and every
# recipe writes its files under a temporary name and renames them when complete (replication/outputs.py;
# stamps are touched last), so a failed or interrupted recipe leaves the previous complete file in place,
# and a target older than its sources reruns.  Hence no .DELETE_ON_ERROR, and every target is .PRECIOUS.
.PRECIOUS: $(RESULTS) $(FIGURES) $(TABLES) $(ANALYSES) results/features.csv results/theory.md $(READINGS) \
  $(READINGS_FIG) REPORT.md $(ABL_OUT) $(DIGITAL_TABLES) $(DIGITAL)/claims.csv $(DIGITAL)/features.csv \
  $(VERDICT) $(VERDICT_FIGS) $(BAND) $(ALT_BAND) $(DIGITAL)/band.csv results/sensitivity_features.csv \
  results/claims.csv results/features.csv results/accuracy.csv results/theory.json results/readings.csv $(DEPLOYED)

.PHONY: all help test test-all bench results figures tables ledger report studies ablations readings digital deployed clean venv lint FORCE
FORCE:

all: results figures tables studies readings digital deployed report ## Everything: 54 runs, Figures 4-18, Tables 3-8, claims, studies, readings, the digital protocol, the deployed variants, REPORT.md

help: ## List the targets
	@grep -hE '^[a-zA-Z_-]+:.*## ' $(firstword $(MAKEFILE_LIST)) | sed 's/:.*## /\t/' | column -t -s $$'\t'

venv: $(VENV)/.installed ## Create the virtual environment from requirements.lock

# compat editable mode puts the project folder on sys.path: Hydra finds the project's launchers
# (hydra_plugins/replication_launcher) by listing the hydra_plugins namespace, which the default mode hides.
# PYTHONWARNINGS=ignore: without setuptools' 15-line notice that this mode is transitional (it read as a failure).
$(VENV)/.installed: requirements.lock pyproject.toml $(if $(VENV_USABLE),,FORCE)
	@[ -n "$(PYTHON)" ] && $(PYTHON) -c '$(SUPPORTED)' || { echo "error: make needs Python 3.11, 3.12 or 3.13 \
	  (python3.11 ... on PATH, or PYTHON=/path/to/python); found: '$(PYTHON)'" >&2; exit 2; }
	@echo "[make] building $(VENV) from requirements.lock (pip, about a minute)"
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	@echo "[make] pip: upgrading pip (a few seconds)"
	$(PY) -m pip install --quiet --upgrade pip
	@echo "[make] pip: installing the pinned packages of requirements.lock (numba, hydra, matplotlib, ...; about 40 s)"
	$(PY) -m pip install --quiet -r requirements.lock
	@echo "[make] pip: installing this package into $(VENV) in editable mode (a few seconds)"
	PYTHONWARNINGS=ignore $(PY) -m pip install --quiet --no-deps -e . --config-settings editable_mode=compat
	touch $@

$(WARM): | $(VENV)/.installed
	$(PY) -m $(M).running.batch --warm
	@mkdir -p $(@D) && touch $@

results: $(RESULTS) ## The 54 result files under results/runs/ (one per Table 3-8 cell)

# One process per experiment (one compilation load, two threads); each file is written atomically.  A path's
# runs read the table runs' conf files but the other paths' (a new controller or path is not among them).
define results_rule
$(RUNS_$(1)) &: $(filter-out $(foreach q,$(filter-out $(1),$(PATHS)),conf/%/$(q).yaml),$(CONF_TABLE)) $(SRC_running.batch) | $(WARM)
	$(PY) -m $(M).running.batch --experiment $(1)
endef
$(foreach p,$(PATHS),$(eval $(call results_rule,$(p))))

tables: $(TABLES) ## Tables 3-8: paper, ours, ratio (CSV, Markdown, LaTeX)
$(TABLES) &: $(RESULTS) data/paper_tables.csv $(SRC_reporting.tables)
	$(PY) -m $(M).reporting.tables

figures: $(FIGURES) ## Figures 4-18 (PDF and PNG)
define figure_rule
$(call fig,$(1)) &: $(RUNS_$(FIGURE_PATH_$(1))) $(SRC_reporting.figures)
	$(PY) -m $(M).reporting.figures $(1)
endef
$(foreach n,$(FIGURE_NUMBERS),$(eval $(call figure_rule,$(n))))

# every configuration a run can read, for the targets that compose any reading (the bands, the search, the
# sensitivity); the others depend on what their compositions read (CONF_*, replication/make.py conf_reads)
ALL_CONF := $(filter-out $(GENERATED_CONF) conf/study/% conf/hydra/%,$(wildcard conf/*.yaml conf/*/*.yaml conf/*/*/*.yaml))
# The core: Tables 3-8, Figures 4-18 and the claims ledger read the 54 table runs and the band measured on
# them alone (each cell at h/8 and on the seeds of analysis/band.py SEEDS: analysis/errors.py).
# The table runs a prerequisite (the band's `value` column is their features): results/band.csv is committed,
# and in a fresh clone or after make clean, where the runs are made again, it must be measured again, not
# taken as newer than its sources; an edit that reruns neither the runs nor the band's sources leaves it.
$(BAND): $(SRC_analysis.errors) $(CONF_TABLE) $(RESULTS) | $(WARM)
	@echo "[make] the tie band: the 54 table runs at h/8 and on 7 more seeds (about a minute on 2 cores)"
	$(PY) -m $(M).analysis.errors
results/claims.csv results/features.csv results/accuracy.csv &: $(RESULTS) $(SRC_analysis.claims) $(BAND)
	$(PY) -m $(M).analysis.claims
ledger: results/claims.csv ## The claims ledger of the 54 table runs within their own measured band
# The exploration reads the core and never feeds it: the band of the cells each alternative reading changes
# (the search's factors and the sensitivity table's variants, each alone) for the search and the sensitivity.
$(ALT_BAND): $(SRC_analysis.alternative_band) $(ALL_CONF) | $(WARM)
	$(PY) -m $(M).analysis.alternative_band
results/theory.json results/theory.md &: $(SRC_analysis.theory) | $(WARM)
	$(PY) -m $(M).analysis.theory
# after the search (order only): most of its runs are the search's, found in the run store
results/sensitivity.csv results/sensitivity_features.csv &: $(SRC_analysis.sensitivity) $(ALL_CONF) $(BAND) $(ALT_BAND) | $(WARM) results/readings.csv
	$(PY) -m $(M).analysis.sensitivity
# the systematic offset (REPORT section 9.4): the table runs under each candidate, the factors alone (run store)
offset: results/offset.csv ## The offset against the paper's tables under each candidate explanation
.PHONY: offset
.PRECIOUS: results/offset.csv
results/offset.csv: $(SRC_analysis.offset) $(ALL_CONF) data/paper_tables.csv | $(WARM)
	$(PY) -m $(M).analysis.offset
REPORT.md: results/offset.csv
results/convergence.csv: $(SRC_analysis.convergence) $(CONF_TABLE) | $(WARM) $(BAND)
	@echo "[make] the step convergence study: the 54 table runs at 5 steps (about 85 s on 2 cores)"
	$(PY) -m $(M).analysis.convergence

# the paper's 54 runs under the embedded setting of conf/reading/digital_1khz.yaml (REPORT section 12)
digital: $(DIGITAL)/claims.csv $(DIGITAL_TABLES) ## The 54 table runs with a 1 kHz controller, Qbot 2 sensing, +-12 V (reading=digital_1khz)
$(DIGITAL)/.done: $(CONF_DIGITAL) $(SRC_running.batch) | $(WARM)
	$(PY) -m $(M).running.batch --experiment rms reading=digital_1khz out_dir=$(DIGITAL)/runs
	touch $@
$(DIGITAL)/band.csv: $(SRC_analysis.errors) $(CONF_DIGITAL) | $(WARM)
	$(PY) -m $(M).analysis.errors --reading digital_1khz
$(DIGITAL)/claims.csv $(DIGITAL)/features.csv $(DIGITAL)/accuracy.csv &: $(DIGITAL)/.done $(SRC_analysis.claims) $(DIGITAL)/band.csv
	$(PY) -m $(M).analysis.claims --results $(DIGITAL)/runs --out $(DIGITAL)/claims.csv --band $(DIGITAL)/band.csv
$(DIGITAL_TABLES) &: $(DIGITAL)/.done data/paper_tables.csv $(SRC_reporting.tables)
	$(PY) -m $(M).reporting.tables --results $(DIGITAL)/runs --out tables/digital_1khz --label "ours (digital 1 kHz)"

# ---- figures: the table runs recorded at 1 kHz and at half the step, read by Figures 4-18 ----
# Every figure draws the 54 table runs recorded every 1 ms (the same runs: checked on loading; the tables'
# 100 Hz record aliases the proposed law's 22-30 Hz limit cycle): the paths' zooms, the error and voltage
# traces; the voltage figures measure the oscillation again in the same runs at h/2, also recorded every 1 ms
# (is the cycle the law's or the integrator's?), and the numerical floor of the error figures compares the
# table runs with them at the tables' 10 ms instants (replication/reporting/floors.py).
FIG_HIRATE := results/hirate_1khz
FIG_HIRATE_HALF := results/hirate_halfstep
FIG_FLOORS := results/numerical_floor.json
figures_of = $(foreach n,$(FIGURE_NUMBERS),$(if $(filter %_$(1),$(FIGURE_$(n))),$(call fig,$(n))))
$(FIG_HIRATE)/.done: $(CONF_TABLE) $(SRC_running.batch) | $(WARM)
	$(PY) -m $(M).running.batch --experiment rms sim.record_dt=1e-3 out_dir=$(FIG_HIRATE)/runs
	touch $@
$(FIG_HIRATE_HALF)/.done: $(CONF_TABLE) $(SRC_running.batch) | $(WARM)
	$(PY) -m $(M).running.batch --experiment rms sim.step=5e-4 sim.record_dt=1e-3 out_dir=$(FIG_HIRATE_HALF)/runs
	touch $@
$(FIG_FLOORS): $(RESULTS) $(FIG_HIRATE_HALF)/.done $(SRC_reporting.floors)
	$(PY) -m $(M).reporting.floors
$(FIGURES): $(FIG_HIRATE)/.done
$(call figures_of,control): $(FIG_HIRATE_HALF)/.done
$(call figures_of,pose_errors) $(call figures_of,velocity_errors): $(FIG_FLOORS)
REPORT.md: $(FIG_HIRATE)/.done $(FIG_HIRATE_HALF)/.done $(FIG_FLOORS)
# ---- end of the figures block ----

# the proposed law's first-order variants under the same profile, judged by the ledger in its place (REPORT
# section 11.1, Appendix K): their 18 runs each, recorded at every sample, with each cell's h/8 and seed runs
# (the run store), beside the profile's ledger inputs and the continuous law's 1 ms runs; and the sample-rate
# sweep of every strategy and variant (analysis/deployed_rates.py).  Every configuration: they compose every
# controller under the profile.
DEPLOYED_RATES := results/deployed/rates.csv
DEPLOYED_FIG := figures/deployed_rates.pdf figures/deployed_rates.png
.PRECIOUS: $(DEPLOYED_RATES) $(DEPLOYED_FIG)
deployed: $(DEPLOYED) $(DEPLOYED_RATES) $(DEPLOYED_FIG) ## The proposed law's first-order variants at 1 kHz (reading=digital_1khz), measured and judged by the ledger
$(DEPLOYED) &: $(SRC_analysis.deployed) $(ALL_CONF) $(DIGITAL)/features.csv $(DIGITAL)/band.csv $(FIG_HIRATE)/.done | $(WARM)
	$(PY) -m $(M).analysis.deployed
$(DEPLOYED_RATES): $(SRC_analysis.deployed_rates) $(ALL_CONF) | $(WARM)
	$(PY) -m $(M).analysis.deployed_rates
$(DEPLOYED_FIG) &: $(DEPLOYED_RATES) results/deployed/cells.csv $(SRC_reporting.deployment)
	$(PY) -m $(M).reporting.deployment
REPORT.md: $(DEPLOYED_RATES) $(DEPLOYED_FIG)

readings: $(READINGS) $(READINGS_FIG) ## The search over the paper's open choices (full factorial of conf/reading's factors)
# conf/reading/best_fit.yaml is an output (the best reading), so the inputs are the other config files
$(READINGS) &: $(SRC_analysis.search) $(ALL_CONF) $(BAND) $(ALT_BAND) | $(WARM)
	@echo "[make] the reading search: every combination of the reading factors (it prints its size and progress)"
	$(PY) -m $(M).analysis.search
$(READINGS_FIG) &: results/readings.csv $(SRC_reporting.readings_plot)
	$(PY) -m $(M).reporting.readings_plot

# the answer: every ledger row across the readings and the paper's tables, the accuracy split, the glance figures
$(VERDICT) &: $(SRC_analysis.scorecard) results/claims.csv results/features.csv $(READINGS) results/theory.json $(DIGITAL)/claims.csv $(ABL_MD) $(BAND)
	$(PY) -m $(M).analysis.scorecard
$(VERDICT_FIGS) &: $(SRC_reporting.verdict) $(VERDICT) results/features.csv $(READINGS) results/sensitivity.csv $(BAND)
	$(PY) -m $(M).reporting.verdict

report: REPORT.md ## REPORT.md from report/REPORT.src.md and the generated pieces
REPORT.md: report/REPORT.src.md report/deviations.csv $(SRC_reporting.report) $(TABLES) $(FIGURES) $(ANALYSES) results/theory.md $(ABL_MD) $(READINGS) $(READINGS_FIG) $(DIGITAL)/claims.csv $(DIGITAL_TABLES) $(BAND) $(ALT_BAND) $(VERDICT) $(VERDICT_FIGS) results/sensitivity_features.csv $(DEPLOYED)
	$(PY) -m $(M).reporting.report

studies: $(ABL_MD) ## The Hydra multirun studies of conf/study/ -> results/ablations/, figures/ablations/ (part of all)
ablations: studies report ## The studies and the REPORT.md sections they fill (LAUNCHER=batch|local|batch_slurm|slurm)

# One multirun per study (LAUNCHER=batch: in this process on both cores; local: joblib; batch_slurm or
# slurm on a cluster), into a fresh folder that replaces the study's folder only when the sweep is complete:
# an interrupted rerun leaves the previous complete study in place, and no job of an older definition stays.
define study_rule
results/ablations/$(1)/.done: $(CONF_study_$(1)) $(wildcard conf/hydra/launcher/$(LAUNCHER).yaml) $(SRC_running.simulate) | $(WARM)
	rm -rf results/ablations/.$(1).new
	time $(PY) -m $(M).running.simulate -m +study=$(1) hydra/launcher=$(LAUNCHER) hydra.sweep.dir=results/ablations/.$(1).new \
	  || [ $$$$? -eq 3 ]  # 3: some jobs failed, by design
	rm -rf results/ablations/$(1) && mv results/ablations/.$(1).new results/ablations/$(1)
	touch $$@
results/ablations/$(1).md results/ablations/$(1).csv figures/ablations/$(1).pdf figures/ablations/$(1).png &: results/ablations/$(1)/.done $(SRC_study_$(1))
	$(PY) -m $(M).analysis.studies.aggregate $(1)
endef
$(foreach s,$(STUDIES),$(eval $(call study_rule,$(s))))

# two workers (pytest-xdist), a test file each at a time (the module fixtures, e.g. the extension's tree copies, once)
PYTEST := $(PY) -m pytest -q -n 2 --dist loadfile
test: $(VENV)/.installed ## The fast tests: theory, model, numerics, config checks, claims ledger (times: README)
	$(PYTEST) -m "not slow"

test-all: $(VENV)/.installed ## Every test, the slow ones too (what CI runs)
	$(PYTEST)

lint: $(VENV)/.installed ## ruff: lint and format check (configured in pyproject.toml)
	$(PY) -m ruff check replication tests hydra_plugins
	$(PY) -m ruff format --check replication tests hydra_plugins

bench: $(VENV)/.installed ## How fast the runs are here: compilation, ns per RK4 step, the 54 runs on 1 and 2 threads (prints; writes nothing)
	$(PY) -m $(M).bench

# The outputs git tracks (the figures, tables, result tables, REPORT.md and best_fit.yaml of the last commit)
# are kept: no target deletes a committed file (the next `make all` rewrites them anyway); the untracked
# ones in their folders go.  The two caches stay, each named by a hash of the sources it depends on and so
# never stale: the compiled kernels (but not the stamp that says they were compiled here, so the rules that
# read it, the band, rerun) and the run store (results/store: the features of every run the band, the search,
# the sensitivity and the convergence study simulated; they are computed again from it).  `rm -rf
# results/store .numba_cache` makes the next build start cold.  Outside a git checkout the top-level result
# tables and the store are kept and the run folders go.
COMMITTED_OUTPUTS := figures tables results REPORT.md $(GENERATED_CONF)
RESTORE := \`git checkout -- $(COMMITTED_OUTPUTS)\` restores the committed versions of any that a build changed
clean: ## Remove what `make all` made (keeps .venv, every committed file and the two caches: compiled kernels, run store)
	rm -rf .build
	find $(or $(REPLICATION_CACHE_DIR),.numba_cache) -mindepth 2 -maxdepth 2 -name .warm -delete 2>/dev/null || true
	@if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then \
	  git ls-files -z --others -- $(COMMITTED_OUTPUTS) ':!results/store' | xargs -0 -r rm -f --; \
	  find $(COMMITTED_OUTPUTS) -depth -type d -empty -delete 2>/dev/null; \
	  echo "[make] clean: kept the committed outputs ($(COMMITTED_OUTPUTS)); $(RESTORE)"; \
	else [ ! -d results ] || find results -mindepth 1 -maxdepth 1 -type d ! -name store -exec rm -rf {} +; \
	  echo "[make] clean: not a git checkout: kept $(COMMITTED_OUTPUTS) but the run folders of results/"; fi
	find . -name __pycache__ -type d -prune -not -path './.venv/*' -exec rm -rf {} +

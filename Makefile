# The study as a make DAG: configs -> runs -> tables -> figures -> report.
#
#   make all                 set up, build, run the paper preset and write out/paper/report.pdf
#   make check               build, run every test, run the ci preset and compare its table hashes
#   make all PRESET=ci       any preset in study/presets/
#   make verify PRESET=paper compare the preset's tables with figures/data-paper.sha256
#   make rehash PRESET=…     rewrite that manifest after a deliberate change of results
#   make all LAUNCH='srun -n1'   prefix every simulation (results do not depend on it)
#   make all EDSIM_THREADS=2     each run sums its correlator on a second thread (the same results)
#   make bench               engine throughput (not part of `make check`)
#   make bench-reference EDMD=/path/to/EDMD   edsim beside Smallenburg's EDMD, paired runs
#   make mutants             mutation testing: does the suite catch each planted bug?
#
# Every target is a file that depends on what it is made from: a run on its config and the engine
# binary, a table on its runs and the analysis binary, a figure on its tables and script, the report
# on everything it shows. Configs are rewritten only when their text changes, so editing one run in
# a preset redoes that run and what depends on it, and a second `make all` does nothing.

BUILD ?= build
OUT ?= out
PRESET ?= paper
PRESET_FILE ?= study/presets/$(PRESET).toml
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
LAUNCH ?=
# edsim run --threads: 2 gives each run's correlator sums a thread (and a core) of their own. A run
# resumes only with the threads it started with, so keep it between a stop and the resubmission.
EDSIM_THREADS ?= 1
PYTHON ?= /usr/bin/python3
# SKIP_BUILD=1 uses the binaries as they are (for tests that run make inside a build).
SKIP_BUILD ?=

EDSIM := $(BUILD)/engine/edsim
EDSTAT := $(BUILD)/analysis/edstat
EDPRESET := $(BUILD)/study/edpreset
P := $(OUT)/$(PRESET)
MANIFEST := figures/data-$(PRESET).sha256

.PHONY: all study results deps build build-study check test bench-engine bench-shell bench-checkpoint bench-reference bench mutants clean verify rehash ci-study FORCE
.DELETE_ON_ERROR:

# `make all` runs the study on every core unless the caller chose the parallelism with -j. A
# preset's report may show other presets' results (its `shows` key: the paper's shows methods), so
# their runs, tables and figures are made first, side by side with its own under one job server
# (none waits for another's last long run with a core idle), and the report last, with SHOWN set.
PARALLEL = $(if $(findstring -j,$(MAKEFLAGS)),,-j$(JOBS))
all: build-study
	@$(MAKE) --no-print-directory SKIP_BUILD=1 $(PARALLEL) results-with-shown
	@$(MAKE) --no-print-directory SKIP_BUILD=1 study-with-shown

.PHONY: results-with-shown study-with-shown
# (results-with-shown's prerequisites come from the preset: its rule follows the fragment's include.)
study-with-shown:
	@$(MAKE) --no-print-directory SKIP_BUILD=1 SHOWN="$(PRESET_SHOWS)" study

# ---------------------------------------------------------------- setup and build

# The dependency stamp is redone whenever the package list changes.
$(BUILD)/deps.stamp: deps/debian-packages.txt deps/install
	@mkdir -p $(BUILD)
	deps/install
	@touch $@

deps: $(BUILD)/deps.stamp

$(BUILD)/CMakeCache.txt: $(BUILD)/deps.stamp CMakeLists.txt
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# What the study runs: the three binaries without the tests (half the build's time).
STUDY_TARGETS := --target edsim edstat edpreset
build-study: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) $(STUDY_TARGETS)

# The binaries are always handed to CMake, which relinks only what changed; make then compares
# their times, so an unchanged engine reruns nothing.
$(EDSIM) $(EDSTAT) $(EDPRESET) &: $(if $(SKIP_BUILD),,$(BUILD)/CMakeCache.txt FORCE)
	$(if $(SKIP_BUILD),@true,@MAKEFLAGS= cmake --build $(BUILD) -j $(JOBS) $(STUDY_TARGETS) > $(BUILD)/build.log || { cat $(BUILD)/build.log; exit 1; })

check: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(MAKE) --no-print-directory ci-study

# The ci preset from scratch, in the build tree, then its hashes against the committed manifest.
ci-study:
	rm -rf $(BUILD)/ci-study
	@$(MAKE) --no-print-directory -j$(JOBS) PRESET=ci OUT=$(BUILD)/ci-study study verify

test: check

# Engine throughput on the fluid: collisions per second, memory and the state timed (Q6, Z against
# Carnahan-Starling) against N, every run from a fluid grown once per (N, phi) into out/bench/starts
# (not part of `make check`).
bench-engine: build
	bench/engine.sh $(EDSIM) $(EDSTAT) out/bench

# Neighbour-list shells against cell lists over phi (the fit behind neighbour_shell's default).
bench-shell: build
	bench/shell.sh $(EDSIM) out/bench

# Seconds from SIGTERM to exit of an N = 256000 run with the paper's sampling (the checkpoint).
bench-checkpoint: build
	bench/checkpoint.sh $(EDSIM) out/bench

bench: bench-engine bench-shell bench-checkpoint

# edsim beside Smallenburg's EDMD on the same fluid, paired runs (not part of `make bench`: it needs
# a checkout of EDMD, e.g. git clone https://github.com/FSmallenburg/EDMD, which it builds in a copy
# under out/bench/reference): make bench-reference EDMD=/path/to/EDMD
ifneq ($(filter bench-reference,$(MAKECMDGOALS)),)
ifeq ($(EDMD),)
$(error bench-reference: say where a checkout of Smallenburg's EDMD is: make bench-reference EDMD=/path/to/EDMD (git clone https://github.com/FSmallenburg/EDMD))
endif
endif
bench-reference: build
	bench/reference.sh $(EDSIM) $(EDSTAT) $(EDMD) out/bench

# Mutation testing (not part of make check): each mutant of tests/mutants/mutants.toml planted
# alone in a copy under $(BUILD)/mutants, rebuilt and tested; a survivor is a hole in the suite.
mutants: build
	$(PYTHON) tests/mutants/run.py --work $(BUILD)/mutants

clean:
	rm -rf $(BUILD)

# ---------------------------------------------------------------- the preset

# edpreset writes one config per run (only where its text changed) and $(P)/preset.mk, which
# names the runs and the runs of each figure. Make rereads the fragment after remaking it.
$(P)/preset.mk: $(PRESET_FILE) $(EDPRESET)
	$(EDPRESET) $(PRESET_FILE) $(P)

# Goals that need no preset do not read (or make) the fragment.
NO_PRESET_GOALS := all deps build build-study check test bench bench-engine bench-shell bench-checkpoint bench-reference mutants clean ci-study
ifneq ($(filter-out $(NO_PRESET_GOALS),$(or $(MAKECMDGOALS),all)),)
include $(P)/preset.mk
# A preset laid over another ("base") is remade when either changes.
$(P)/preset.mk: $(PRESET_SOURCES)
endif

# The presets this one's report shows, made beside its own results (see `all`).
results-with-shown: $(PRESET_SHOWS:%=results-of-%) results
results-of-%:
	+@$(MAKE) --no-print-directory SKIP_BUILD=1 PRESET=$* results

# Tables are made per state point (a set): a run, or the replicas of a run with `replicas = K`,
# pooled. Runs whose failure is a result (a sweep with outcomes = true) are recorded, not analysed.
ANALYSED := $(filter-out $(PRESET_OUTCOME_RUNS) $(PRESET_CHANNEL),$(PRESET_SETS))
members = $(or $(PRESET_MEMBERS_$(1)),$(1))
set_runs = $(patsubst %,runs/%.h5,$(call members,$(1)))
RUNS := $(foreach set,$(ANALYSED),$(addprefix $(P)/,$(call set_runs,$(set))))
SHEARED := $(filter-out $(PRESET_OUTCOME_RUNS),$(PRESET_SHEARED))
ELASTIC := $(filter-out $(PRESET_SHEARED) $(PRESET_OUTCOME_RUNS) $(PRESET_CHANNEL),$(PRESET_SETS))
# The experiment's channels ([scene] geometry = "channel"): no correlator; their cameras go to edstat track.
CHANNEL_RUNS := $(foreach set,$(PRESET_CHANNEL),$(addprefix $(P)/,$(call set_runs,$(set))))
OUTCOMES := $(PRESET_OUTCOME_RUNS:%=$(P)/outcomes/%.txt)
# How a set is pooled (the preset's fluid_only and jackknife keys; q6 takes only the first).
fluid_flag = $(if $(filter $(1),$(PRESET_FLUID_ONLY)),--fluid-only)
pool_flags = $(call fluid_flag,$(1)) $(if $(filter $(1),$(PRESET_JACKKNIFE_RUNS)),--jackknife runs)

# A config (or the ladder list) someone deleted is written again from the preset.
$(P)/configs/%.toml: | $(P)/preset.mk
	$(EDPRESET) $(PRESET_FILE) $(P)
$(P)/ladders.tsv $(P)/sets.tsv: | $(P)/preset.mk
	$(EDPRESET) $(PRESET_FILE) $(P)

# ---------------------------------------------------------------- runs

# An interrupted run resumes from its checkpoint; a finished one appears only when complete. A
# checkpoint older than edsim was written by another build, and one older than its config was
# made from an earlier config (edpreset rewrites a config only when its text changes): edsim
# cannot resume either, so it is removed (with a message) and the run starts over.
$(P)/runs/%.h5: $(P)/configs/%.toml $(EDSIM)
	@mkdir -p $(@D)
	@if [ -e $@.checkpoint ] && ! [ $@.checkpoint -nt $(EDSIM) ]; then \
	  echo "$@.checkpoint: older than $(EDSIM), which cannot resume it; starting the run over"; rm -f $@.checkpoint; fi
	@if [ -e $@.checkpoint ] && ! [ $@.checkpoint -nt $< ]; then \
	  echo "$@.checkpoint: older than $<, so made from an earlier config, which edsim cannot resume; starting the run over"; rm -f $@.checkpoint; fi
	$(LAUNCH) $(EDSIM) run $< -o $@ --threads $(EDSIM_THREADS) $$([ -e $@.checkpoint ] && echo --resume)

# A run whose failure is a result: its outcome file holds the exit status and edsim's error
# message (deterministic; the log with the wall clock is beside it), and the run file exists only
# if the run completed.
$(OUTCOMES): $(P)/outcomes/%.txt: $(P)/configs/%.toml $(EDSIM)
	@mkdir -p $(@D) $(P)/runs
	@rm -f $(P)/runs/$*.h5.checkpoint
	status=0; $(LAUNCH) $(EDSIM) run $< -o $(P)/runs/$*.h5 --threads $(EDSIM_THREADS) 2> $(P)/outcomes/$*.log || status=$$?; \
	  { echo "status $$status"; grep '^edsim: ' $(P)/outcomes/$*.log | grep -v ' collisions in ' || true; } > $@.partial
	@mv $@.partial $@

# ---------------------------------------------------------------- tables

# edstat runs inside $(P) with relative paths, so a table's header (and hash) does not depend on
# where the output directory is.
STAT = cd $(P) && $(abspath $(EDSTAT))

# A set's tables read every run of the set (secondary expansion finds them from the stem).
.SECONDEXPANSION:
$(P)/tables/vacf-%.tsv: $$(addprefix $(P)/,$$(call set_runs,$$*)) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) vacf $(call set_runs,$*) $(call pool_flags,$*) -o tables/vacf-$*.tsv

$(P)/tables/msd-%.tsv: $$(addprefix $(P)/,$$(call set_runs,$$*)) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) msd $(call set_runs,$*) $(call pool_flags,$*) -o tables/msd-$*.tsv

$(P)/tables/q6-%.tsv: $$(addprefix $(P)/,$$(call set_runs,$$*)) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) q6 $(call set_runs,$*) $(call fluid_flag,$*) -o tables/q6-$*.tsv

$(P)/tables/summary.tsv: $(RUNS) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) summary --no-wall-clock $(RUNS:$(P)/%=%) -o tables/summary.tsv

# What every run was made with, from its run file (the scripts of study/ read this, never the
# configs), and the hard-sphere values of its state point: a restatement of inputs, not hashed.
$(P)/tables/parameters.tsv: $(RUNS) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) summary --parameters $(RUNS:$(P)/%=%) -o tables/parameters.tsv

# Wall-clock speed of every run: reported, never hashed.
$(P)/tables/timing.tsv: $(RUNS) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) summary $(RUNS:$(P)/%=%) -o tables/timing.tsv

# Fits of psi (windows from the preset's [fits]). Sheared runs against the strain: an exponential
# where psi stands three errors above zero, and a power law on the tail (from where psi falls
# below sheared_tail_below). Elastic runs: a power law of |psi| on the window elastic_tail (in tau),
# or the set's own in elastic_tail_by_set.
$(SHEARED:%=$(P)/tables/fit-exp-%.tsv): $(P)/tables/fit-exp-%.tsv: $(P)/tables/vacf-%.tsv $(EDSTAT)
	$(STAT) fit tables/vacf-$*.tsv --column psi --x shear_strain --model exp --auto -o tables/fit-exp-$*.tsv

$(SHEARED:%=$(P)/tables/fit-power-%.tsv): $(P)/tables/fit-power-%.tsv: $(P)/tables/vacf-%.tsv $(EDSTAT) $(P)/preset.mk
	$(STAT) fit tables/vacf-$*.tsv --column psi --x shear_strain --model power --auto --below $(PRESET_SHEARED_TAIL_BELOW) -o tables/fit-power-$*.tsv

$(ELASTIC:%=$(P)/tables/fit-tail-%.tsv): $(P)/tables/fit-tail-%.tsv: $(P)/tables/vacf-%.tsv $(EDSTAT) $(P)/preset.mk
	$(STAT) fit tables/vacf-$*.tsv --column psi --abs --x t --model power --window $(or $(PRESET_ELASTIC_TAIL_$*),$(PRESET_ELASTIC_TAIL)) -o tables/fit-tail-$*.tsv

# The stability map: a summary of the outcome runs that completed and their parameters, then each
# run's verdict.
$(P)/tables/stability-runs.tsv $(P)/tables/stability-parameters.tsv &: $(OUTCOMES) $(EDSTAT)
	@mkdir -p $(@D)
	cd $(P) && completed=$$(LC_ALL=C grep -l '^status 0$$' $(sort $(OUTCOMES:$(P)/%=%)) | sed 's|^outcomes/\(.*\)\.txt$$|runs/\1.h5|'); \
	  $(abspath $(EDSTAT)) summary --no-wall-clock $$completed -o tables/stability-runs.tsv && \
	  $(abspath $(EDSTAT)) summary --parameters $$completed -o tables/stability-parameters.tsv
$(P)/tables/stability.tsv: $(P)/tables/stability-runs.tsv $(OUTCOMES) study/stability.py study/tables.py
	$(PYTHON) study/stability.py $(P) $(PRESET_OUTCOME_RUNS)

# Cost against error over the ladders (sweeps with `ladder = true`, listed by edpreset in
# ladders.tsv): wall-clock seconds inside, so like timing.tsv it is shown but not hashed.
LADDER := $(PRESET_LADDER_RUNS)
$(P)/tables/cost_error.tsv: $(P)/ladders.tsv $(P)/tables/summary.tsv $(P)/tables/timing.tsv $(P)/tables/parameters.tsv \
    study/cost_error.py study/tables.py \
    $(LADDER:%=$(P)/tables/vacf-%.tsv) $(patsubst %,$(P)/tables/fit-exp-%.tsv,$(filter $(SHEARED),$(LADDER)))
	$(PYTHON) study/cost_error.py $(P)

RUN_TABLES := $(foreach kind,vacf msd q6,$(ANALYSED:%=$(P)/tables/$(kind)-%.tsv))
FIT_TABLES := $(foreach kind,exp power,$(SHEARED:%=$(P)/tables/fit-$(kind)-%.tsv)) \
              $(ELASTIC:%=$(P)/tables/fit-tail-%.tsv)
STABILITY_TABLES := $(if $(PRESET_OUTCOME_RUNS),$(P)/tables/stability.tsv $(P)/tables/stability-runs.tsv)

# The experiment's analysis ([tracks.<name>] of the preset): edstat track on a channel set's camera
# writes the folder tables/track-<name>/ whole; the balances of every channel run in balance.tsv.
track_files = layers profile density $(foreach k,$(PRESET_TRACK_LAYERS_$(1)),psi-layer-$(k) msd-layer-$(k))
define track_rule
$(patsubst %,$(P)/tables/track-$(1)/%.tsv,$(call track_files,$(1))) &: $(addprefix $(P)/,$(call set_runs,$(PRESET_TRACK_SET_$(1)))) $(EDSTAT) $(P)/preset.mk
	@mkdir -p $(P)/tables
	rm -rf $(P)/tables/track-$(1)
	$(STAT) track $(call set_runs,$(PRESET_TRACK_SET_$(1))) $(PRESET_TRACK_FLAGS_$(1)) -o tables/track-$(1)
endef
$(foreach t,$(PRESET_TRACKS),$(eval $(call track_rule,$(t))))
TRACK_TABLES := $(foreach t,$(PRESET_TRACKS),$(patsubst %,$(P)/tables/track-$(t)/%.tsv,$(call track_files,$(t))))
BALANCE_TABLE := $(if $(CHANNEL_RUNS),$(P)/tables/balance.tsv)
$(P)/tables/balance.tsv: $(CHANNEL_RUNS) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) balance $(CHANNEL_RUNS:$(P)/%=%) -o tables/balance.tsv
# The channels' wall-clock speed: shown, never hashed.
$(P)/tables/channel-timing.tsv: $(CHANNEL_RUNS) $(EDSTAT)
	@mkdir -p $(@D)
	$(STAT) balance --wall-clock $(CHANNEL_RUNS:$(P)/%=%) -o tables/channel-timing.tsv

# The tails (a preset whose figures read tails.tsv): psi(3) against its t^-3/2 continuation per
# set, the verdict per phi and the elastic baseline, from every set's vacf table, the elastic tail
# fits and the summary (study/tails.py).
TAILS_TABLES := $(if $(filter tails tails-elastic,$(foreach f,$(PRESET_FIGURES),$(PRESET_FIGURE_PRESET_TABLES_$(f)))),\
                  $(P)/tables/tails.tsv $(P)/tables/tails-verdict.tsv $(P)/tables/tails-elastic.tsv)
$(P)/tables/tails.tsv $(P)/tables/tails-verdict.tsv $(P)/tables/tails-elastic.tsv &: $(ANALYSED:%=$(P)/tables/vacf-%.tsv) \
    $(ELASTIC:%=$(P)/tables/fit-tail-%.tsv) $(P)/tables/summary.tsv $(P)/tables/parameters.tsv $(P)/preset.mk $(P)/sets.tsv \
    study/tails.py study/hard_spheres.py study/tables.py
	$(PYTHON) study/tails.py $(P)

# Every table the figures and the report read; the hash manifest lists exactly these. The report
# also reads the wall-clock timing and the runs' parameters, which are shown but not hashed.
HASHED_TABLES := $(RUN_TABLES) $(FIT_TABLES) $(if $(RUNS),$(P)/tables/summary.tsv) $(STABILITY_TABLES) $(TAILS_TABLES) \
                 $(TRACK_TABLES) $(BALANCE_TABLE)
SHOWN_TABLES := $(if $(RUNS),$(P)/tables/timing.tsv $(P)/tables/parameters.tsv) \
                $(if $(STABILITY_TABLES),$(P)/tables/stability-parameters.tsv) $(if $(CHANNEL_RUNS),$(P)/tables/channel-timing.tsv)

# ---------------------------------------------------------------- figures

# One gnuplot script per figure, called with the output stem and the tables it plots; it writes
# the PDF (for the report) and the PNG (for a quick look). The preset declares each figure's script
# and tables ([figures.<name>] in study/presets/*.toml: preset_tables once, then each kind of
# tables for every set), so a new figure is a script and a preset entry.
figure_tables = $(PRESET_FIGURE_PRESET_TABLES_$(1):%=$(P)/tables/%.tsv) \
                $(foreach kind,$(PRESET_FIGURE_TABLES_$(1)),$(PRESET_FIGURE_$(1):%=$(P)/tables/$(kind)-%.tsv)) \
                $(foreach kind,$(PRESET_FIGURE_TRACK_TABLES_$(1)),$(PRESET_FIGURE_TRACKS_$(1):%=$(P)/tables/track-%/$(kind).tsv))
$(foreach f,$(PRESET_FIGURES),$(eval FIGURE_TABLES_$(f) := $(call figure_tables,$(f))) \
  $(eval FIGURE_SCRIPT_$(f) := $(PRESET_FIGURE_SCRIPT_$(f))))
# Figures every preset with such runs gets: the stability map (outcome sweeps), cost against error (ladders).
FIGURE_TABLES_stability = $(P)/tables/stability.tsv
FIGURE_TABLES_cost_error = $(P)/tables/cost_error.tsv
DERIVED_FIGURES := $(if $(PRESET_OUTCOME_RUNS),stability) $(if $(LADDER),cost_error)
FIGURES := $(PRESET_FIGURES:%=$(P)/figures/%.pdf) $(DERIVED_FIGURES:%=$(P)/figures/%.pdf)

define figure_rule
$(P)/figures/$(1).pdf $(P)/figures/$(1).png &: figures/$(or $(FIGURE_SCRIPT_$(1)),$(1)).gp figures/common.gp $$(FIGURE_TABLES_$(1))
	@mkdir -p $(P)/figures
	gnuplot -c figures/$(or $(FIGURE_SCRIPT_$(1)),$(1)).gp $(P)/figures/$(1) $$(FIGURE_TABLES_$(1))
endef
$(foreach figure,$(PRESET_FIGURES) $(DERIVED_FIGURES),$(eval $(call figure_rule,$(figure))))

# ---------------------------------------------------------------- report

# The report's numbers come from the tables: report.py fills study/report.md's placeholders.
# The PDF is reproducible: a fixed date, no creation time, no trailer id.
# SHOWN names presets whose results the report shows (`make all` sets it to the preset's `shows`);
# the report then depends on their results (each preset's results.stamp). Of the presets in
# `shows_first_built` (the paper's: tails-cluster, tails) the first whose results exist is shown
# too. A section whose preset is not there says "Not built". shown.list holds the directories
# shown, rewritten only when they change, so a report made without them is remade with them.
REPORT_DATE ?= 1767225600
SHOWN_DIRS := $(SHOWN:%=$(OUT)/%)
FIRST_BUILT := $(firstword $(foreach t,$(PRESET_SHOWS_FIRST_BUILT),$(if $(wildcard $(OUT)/$(t)/results.stamp),$(OUT)/$(t)))) \
               $(foreach t,$(PRESET_SHOWS_IF_BUILT),$(if $(wildcard $(OUT)/$(t)/results.stamp),$(OUT)/$(t)))
$(P)/shown.list: FORCE
	@mkdir -p $(@D)
	@printf '%s\n' $(SHOWN_DIRS) $(FIRST_BUILT) > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
$(addsuffix /results.stamp,$(SHOWN_DIRS)):
	@echo "report: $(@D) holds no finished results of preset $(notdir $(@D)): make results PRESET=$(notdir $(@D)) first (make all does)"; exit 1
$(P)/report.pdf: study/report.md study/report.py study/tables.py study/methods_report.py study/tails_report.py \
    study/experiment_report.py study/hard_spheres.py \
    study/pdf-header.tex $(FIGURES) $(HASHED_TABLES) $(SHOWN_TABLES) $(P)/preset.mk $(P)/sets.tsv \
    $(P)/shown.list $(addsuffix /results.stamp,$(SHOWN_DIRS) $(FIRST_BUILT))
	$(PYTHON) study/report.py study/report.md $(P) $(PRESET) $(P)/report.filled.md $(addprefix --shown ,$(SHOWN_DIRS) $(FIRST_BUILT))
	cd $(P) && SOURCE_DATE_EPOCH=$(REPORT_DATE) FORCE_SOURCE_DATE=1 TZ=UTC \
	  pandoc report.filled.md --columns=150 --include-in-header=$(abspath study/pdf-header.tex) -o report.partial.pdf
	mv $(P)/report.partial.pdf $@

# A preset with report = false (methods) ends at its figures: the paper's report shows them.
# results.stamp is newer than every one of them: what a report that shows this preset depends on.
results: $(P)/results.stamp
$(P)/results.stamp: $(FIGURES) $(HASHED_TABLES) $(SHOWN_TABLES)
	@touch $@
study: $(if $(PRESET_REPORT),$(P)/report.pdf,results)

# ---------------------------------------------------------------- hashes

# The manifest holds the SHA-256 of every table a figure or the report reads, paths relative to
# $(P). verify fails naming each table whose hash differs, and any table missing from either side.
verify: $(HASHED_TABLES)
	@cd $(P) && printf '%s\n' $(HASHED_TABLES:$(P)/%=%) | sort > hashed.list
	@cut -d' ' -f3 $(MANIFEST) | sort | diff -u - $(P)/hashed.list > $(P)/hashed.diff || \
	  { echo "verify: the tables of preset $(PRESET) and $(MANIFEST) list different files:"; cat $(P)/hashed.diff; exit 1; }
	@cd $(P) && sha256sum --check --quiet $(abspath $(MANIFEST)) || \
	  { echo "verify: tables of preset $(PRESET) differ from $(MANIFEST) (named above); if the change is deliberate, run make rehash PRESET=$(PRESET) and commit the manifest with the reason"; exit 1; }
	@echo "verify: $(words $(HASHED_TABLES)) tables of preset $(PRESET) match $(MANIFEST)"

rehash: $(HASHED_TABLES)
	cd $(P) && sha256sum $(sort $(HASHED_TABLES:$(P)/%=%)) > $(abspath $(MANIFEST)).partial
	mv $(MANIFEST).partial $(MANIFEST)
	@echo "rehash: wrote $(MANIFEST); commit it with the reason the results changed"

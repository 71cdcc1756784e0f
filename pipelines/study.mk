# pipelines/study.mk - `make study` and `make demo`: the paper's study as Make rules from files
# to files, pre -> solver -> post -> plots -> report, in runs/$(STUDY)/<case>/ (included by the
# top-level Makefile).
#
#   make study                     the paper's study at its production values, the large-step scheme
#                                  (the 3-D cases at l0 = 0.007 m over 10 s: about 4.5 h on 2 cores)
#   make -j2 study THREADS=1       two runs side by side, one thread each
#   make demo                      the same pipeline scaled to about a minute on 2 cores
#
# Type the same command again after Ctrl-C, a kill or a reboot: every unfinished run resumes
# from its newest checkpoint (mpsfem-solver --resume), finished stages are skipped, a failed
# stage left no target and is retried.  Variables (command line or environment):
#   STUDY        name of the study, its folder runs/$(STUDY)            (paper)
#   MODULI       Young's moduli of the elastic 3-D tanks, MPa          (80 40 20, the paper's)
#   STUDY_CASES  case specs from cases/, without .spec; tank3d_eN for  (tank3d_rigid, tank3d_eN for
#                a modulus N without a spec of its own is tank3d_e20    each N of MODULI,
#                with youngs_modulus = N MPa on both walls             tank2d_rigid, tank2d_e20)
#   SPACING_3D   particle spacing of the 3-D cases, m                  (0.007, the paper's production)
#   SPACING_2D   particle spacing of the 2-D cases, m                  (0.004, the shipped one)
#   END          simulated time, s                                     (10, the paper's)
#   END_<case>   simulated time of one case, s                         (END)
#   THREADS      OpenMP threads per run                                (2)
#   CKPT_SECONDS wall-clock seconds between checkpoints                (120)
#   CKPT_STEPS   steps between checkpoints                             (the case's)
#   STUDY_ROOT   folder of the studies                                 (runs)
#   CASES_DIR    folder of the case specs                              (cases)
#   PERIOD       roll period for the per-cycle statistics, s           (1.6312, the cases' motion)
#   SCHEME       large: the large-step scheme (docs/method.md 1.6: mps.gamma_time, shifting,
#                collision_distance_wall (in 3-D for every fluid particle), surface_dense,
#                in 2-D acoustic_courant and surface_band, in 3-D
#                the 3.1 l0 Laplacian; the adaptive step, dt_max 0.21 l0 s/m up to max(2e-3 s,
#                0.2 l0 s/m), 1e-3 s with elastic walls), about ten times faster than the paper's
#                step; shipped: the cases as shipped, the paper's scheme at its fixed dt = 1e-4 s
#                (the reference the large-step scheme is measured against; days for the 3-D
#                study)                                                 (large)
#   PRE_SET      more preprocessor flags for every case, after the scheme's, e.g.    (none)
#                "--set mps.re_laplacian=4.0" (the large-step scheme with the paper's 3-D
#                Laplacian radius); changing it rebuilds the models
#   PLOTS        png or svg                                            (png)
#   VTK_FROM, VTK_TO, VTK_EVERY  ParaView files only for snapshots in [VTK_FROM, VTK_TO] s, every
#                VTK_EVERY-th of them (mpsfem-post vtk --from --to --every)   (all)
# Changing SPACING_* rebuilds the models and restarts their runs; raising END continues
# finished runs from their last checkpoint.

STUDY        ?= paper
MODULI       ?= 80 40 20
STUDY_CASES  ?= tank3d_rigid $(foreach m,$(MODULI),tank3d_e$(m)) tank2d_rigid tank2d_e20
SPACING_3D   ?= 0.007
SPACING_2D   ?= 0.004
END          ?= 10
THREADS      ?= 2
CKPT_SECONDS ?= 120
CKPT_STEPS   ?=
STUDY_ROOT   ?= runs
CASES_DIR    ?= cases
PERIOD       ?= 1.6312
PLOTS        ?= png
SCHEME       ?= large
PRE_SET      ?=
VTK_FROM     ?=
VTK_TO       ?=
VTK_EVERY    ?=
ifneq ($(filter study study-report demo,$(MAKECMDGOALS)),)
ifneq ($(filter-out large shipped,$(SCHEME))$(words $(SCHEME)),1)
$(error SCHEME = '$(SCHEME)': expected large (the large-step scheme) or shipped (the cases as shipped, dt = 1e-4 s))
endif
endif

STUDY_DIR  = $(STUDY_ROOT)/$(STUDY)
study_spacing = $(if $(findstring 3d,$(1)),$(SPACING_3D),$(SPACING_2D))
study_end     = $(or $(END_$(1)),$(END))
# the large-step scheme's preprocessor and solver settings (SCHEME = large)
study_pre_scheme = $(if $(filter large,$(SCHEME)),$(shell sh scripts/large_step.sh pre $(if $(findstring 3d,$(1)),3,2)))
# (a case whose spec has an elastic structure, a youngs_modulus, runs at the coupled cap)
study_run_scheme = $(if $(filter large,$(SCHEME)),$(shell sh scripts/large_step.sh run $(call study_spacing,$(1)) \
                   $(if $(shell grep -l '^[[:space:]]*youngs_modulus' $(call study_spec,$(1)) 2>/dev/null),coupled)))
STUDY_RUNS = $(foreach c,$(STUDY_CASES),$(STUDY_DIR)/$(c)/run.done)
STUDY_POST = $(foreach c,$(STUDY_CASES),$(STUDY_DIR)/$(c)/probes.csv $(STUDY_DIR)/$(c)/cycles.txt $(STUDY_DIR)/$(c)/vtk.done \
               $(STUDY_DIR)/$(c)/impacts.done $(STUDY_DIR)/$(c)/wall.done)

.PHONY: study study-report FORCE
study: $(STUDY_DIR)/report.md
	@echo "study $(STUDY): report $(STUDY_DIR)/report.md; ParaView: open $(STUDY_DIR)/<case>/vtk/*.pvd"

# The values a stage's output depends on, one file per case, rewritten only when they change
# (so Make reruns exactly what they affect).
$(STUDY_DIR)/%/model.params: FORCE
	@mkdir -p $(@D)
	@v="spacing=$(call study_spacing,$*) scheme=$(SCHEME)$(if $(strip $(PRE_SET)), set=$(strip $(PRE_SET)))"; [ -f $@ ] && [ "$$(cat $@)" = "$$v" ] || echo "$$v" > $@
$(STUDY_DIR)/%/run.params: FORCE
	@mkdir -p $(@D)
	@v="end=$(call study_end,$*)"; [ -f $@ ] && [ "$$(cat $@)" = "$$v" ] || echo "$$v" > $@

# pre: a new model voids the run made from the old one.  A case tank3d_eN without a spec of its
# own is tank3d_e20 with E = N MPa on both walls.
study_spec = $(if $(wildcard $(CASES_DIR)/$(1).spec),$(CASES_DIR)/$(1).spec,$(if $(filter tank3d_e%,$(1)),$(CASES_DIR)/tank3d_e20.spec,$(CASES_DIR)/$(1).spec))
study_sets = $(if $(wildcard $(CASES_DIR)/$(1).spec),,$(if $(filter tank3d_e%,$(1)),$(foreach w,left right,--set \
             structure.$(w).youngs_modulus=$(patsubst tank3d_e%,%,$(1))e6)))
.SECONDEXPANSION:
$(STUDY_DIR)/%/model.h5: $$(call study_spec,$$*) $(STUDY_DIR)/%/model.params $(BIN)/mpsfem-pre
	@echo "study: preprocessing $* (l0 = $(call study_spacing,$*) m)"
	@rm -rf $(@D)/run $(@D)/run.done
	$(Q)$(BIN)/mpsfem-pre $< -o $@ -q --set fluid.spacing=$(call study_spacing,$*) $(call study_sets,$*) \
	    $(call study_pre_scheme,$*) $(PRE_SET)

# Every run waits for every model (order-only: a rebuilt model of one case reruns only its own
# run).  Without it a run whose model finished while Make was starting another run could wait
# for that whole run: GNU Make 4.3 does not look again at a target it passed over in the same scan
# of its goals (`make -j2 demo` took 85 s instead of 47 s one time in six).  Preprocessing takes
# seconds, the runs minutes to hours.
.PHONY: study-models
study-models: $(foreach c,$(STUDY_CASES),$(STUDY_DIR)/$(c)/model.h5)

# solver: fresh, or --resume when the folder holds a checkpoint of this model (the run's
# spec.txt holds its step settings, SCHEME's among them: a resume sets only the end and the
# checkpoint intervals).  The stamp when
# the run ended well, or when it stopped on a numerical failure (exit 1: deterministic, a retry
# would stop there again; its summary says why, and the report shows the case as stopped, with
# what it computed up to there); any other failure (a signal, I/O) leaves no stamp and the next
# call resumes it.
$(STUDY_DIR)/%/run.done: $(STUDY_DIR)/%/model.h5 $(STUDY_DIR)/%/run.params $(BIN)/mpsfem-solver | study-models
	$(Q)d=$(@D)/run; set -- --threads $(THREADS) --set time.end=$(call study_end,$*) \
	    --set time.checkpoint_seconds=$(CKPT_SECONDS) $(if $(CKPT_STEPS),--set time.checkpoint_steps=$(CKPT_STEPS)); \
	if ls $$d/ckpt/ckpt_*.h5 >/dev/null 2>&1 && [ -f $$d/spec.txt ]; then \
	    echo "study: resuming $* from its last checkpoint"; $(BIN)/mpsfem-solver --resume $$d "$$@"; \
	else echo "study: running $* to t = $(call study_end,$*) s"; $(BIN)/mpsfem-solver $< -o $$d "$$@" $(call study_run_scheme,$*); fi; rc=$$?; \
	if [ $$rc -eq 0 ] && grep -q '^status = ok$$' $$d/summary.txt; then touch $@; \
	elif [ $$rc -eq 1 ] && grep -q '^status = failed$$' $$d/summary.txt; then \
	    echo "study: $* stopped on a numerical failure; kept as it is (see its summary and the report)"; touch $@; \
	else exit 1; fi

# post, per case
$(STUDY_DIR)/%/probes.csv: $(STUDY_DIR)/%/run.done $(BIN)/mpsfem-post
	$(Q)$(BIN)/mpsfem-post probes $(@D)/run -o $@.tmp >/dev/null && mv $@.tmp $@
$(STUDY_DIR)/%/cycles.txt: $(STUDY_DIR)/%/run.done scripts/cycle_stats.py
	$(Q)/usr/bin/python3 scripts/cycle_stats.py $(@D)/run $(PERIOD) > $@.tmp && mv $@.tmp $@
# the impacts at P (mpsfem-post impacts: peaks per roll cycle, their windows; none without a
# pressure probe)
$(STUDY_DIR)/%/impacts.done: $(STUDY_DIR)/%/probes.csv $(BIN)/mpsfem-post
	$(Q)rm -rf $(@D)/impacts && { ! head -1 $< | grep -q '_Pa' || \
	    $(BIN)/mpsfem-post impacts $(@D)/run --period $(PERIOD) -o $(@D)/impacts >/dev/null; } && touch $@
# each elastic wall at its largest deflection (mpsfem-post wall; nothing for a rigid tank)
$(STUDY_DIR)/%/wall.done: $(STUDY_DIR)/%/run.done $(BIN)/mpsfem-post
	$(Q)rm -rf $(@D)/wall && { ! grep -q '^structure_' $(@D)/run/summary.txt || ! ls $(@D)/run/snap/snap_*.h5 >/dev/null 2>&1 || \
	    $(BIN)/mpsfem-post wall $(@D)/run -o $(@D)/wall >/dev/null; } && touch $@
# ParaView files of the snapshots (none when the case writes no snapshot)
$(STUDY_DIR)/%/vtk.done: $(STUDY_DIR)/%/run.done $(BIN)/mpsfem-post
	$(Q)rm -rf $(@D)/vtk && { ! ls $(@D)/run/snap/snap_*.h5 >/dev/null 2>&1 || \
	    $(BIN)/mpsfem-post vtk $(@D)/run -o $(@D)/vtk $(if $(VTK_FROM),--from $(VTK_FROM)) \
	    $(if $(VTK_TO),--to $(VTK_TO)) $(if $(VTK_EVERY),--every $(VTK_EVERY)) >/dev/null; } && touch $@

# the study's plots and report, from every case's outputs
$(STUDY_DIR)/plots.params: FORCE
	@mkdir -p $(@D)
	@v="plots=$(PLOTS) cases=$(STUDY_CASES)"; [ -f $@ ] && [ "$$(cat $@)" = "$$v" ] || echo "$$v" > $@
$(STUDY_DIR)/plots.done: $(STUDY_POST) $(STUDY_DIR)/plots.params scripts/study_plots.sh
	$(Q)PLOTS=$(PLOTS) sh scripts/study_plots.sh $(STUDY_DIR) $(PERIOD) $(STUDY_CASES) && touch $@
$(STUDY_DIR)/report.md: $(STUDY_DIR)/plots.done $(STUDY_DIR)/plots.params scripts/study_report.py
	$(Q)/usr/bin/python3 scripts/study_report.py $(STUDY_DIR) $(PERIOD) $(STUDY_CASES) > $@.tmp && mv $@.tmp $@

FORCE:

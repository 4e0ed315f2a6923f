# scenes/Makefile: renders every scene with every method, measures each against the reference and
# writes the report (the paper's section 5: Tables 1 and 2, error against time). See docs/scenes.md.
#
#   make -C scenes                  every scene, every method, metrics, report
#   make -C scenes main             the README's main job: the Cornell box, ending with its two tables
#   make -C scenes RES=256 AB=1     another resolution and ambient setting (each gets its own folder)
#   make -C scenes twins            regenerate the committed POV-Ray twins (scene/scene.pov)
#   make -C scenes check-tools      say which tools each method needs and which are missing
#   make -C scenes frontier         issue 16's fair test: every method's budget swept on room and thin
#                                   at 1024x1024 -ab 1, warm and cold cache (bench/selective_frontier.sh);
#                                   table, summary and plots in out/res1024_ab1_pj0/frontier/
#   make -C scenes SCENES="cornell room thin"   the thin-feature scene too (opt-in: it adds minutes)
#   make -C scenes farm ENGINE=slurm|parallel TILES=4x4
#                                   every scene rendered as tiles by qsrfarm (a Slurm job array or
#                                   GNU parallel), merged, and compared with one process (docs/farm.md)
#
# Incremental: every output depends on its scene, view, tool and inputs; make -j2 is safe (every
# step that computes, timed or not, takes one lock, so nothing runs beside a timed step and the
# times stay comparable).

RES     ?= 512
AB      ?= 0
PJ      ?= 0
THREADS ?= $(shell nproc 2>/dev/null || echo 1)
SCENES  ?= cornell room
BIN     ?= $(abspath ../build/bin)
OUTROOT ?= out
# Each timed step runs REPEAT times and keeps its shortest wall time (the tools are deterministic;
# on this 2-core VM single runs of one command vary by 10-20% and often come in two modes, 0.048
# or 0.065 s for one command: with 5 runs all of one method's were once in the slow one).
REPEAT  ?= 9
export REPEAT
# Extra rpict options given to every qsrpict run and to rad2pov (e.g. RPICT_OPTS="-ad 256").
RPICT_OPTS ?=
# Metric options for imgcmp (viewing conditions; the defaults are stated in the report).
IMGCMP_OPTS ?=
# The guide: snapshot's edge map with edge magnitudes (-Et 0), so that each selective run picks its
# own budget with qsrpict -Et (qsrpict's default -Et 0.1 gives the same edges as snapshot's default).
# Budget sweeps for the error-against-time curves. qsrpict: guide threshold:largest leaf:smallest
# leaf[:ambient anchor spacing (-Ea)[:refinement contrast (-Ed)]]; srpict: guide threshold; rpict
# -ps: pixel sampling step.
QSR_SWEEP ?= 0.05:8:1 0.1:16:1 0.2:16:1 0.4:32:1 0.8:32:2 1.6:64:2 0.05:4:1:8 0.05:4:1:8:0.1 0.05:2:1:4
SRP_SWEEP ?= 0.05 0.1 0.2 0.4 0.8 1.6
PS_SWEEP  ?= 2 4 8 16
# qsrpict -Em corners (the quadtree sampled at its leaves' corners, filled bilinearly as rpict -ps
# fills its grid, -Ed as rpict's -pt): guide threshold:largest leaf:smallest leaf:contrast.
# CORNERS_OPTS: the tables' corners row.
CQ_SWEEP  ?= 1.6:8:2:0.4 1.6:8:2:0.2 0.4:8:2:0.2 0.4:8:2:0.1 0.4:4:2:0.1 0.4:4:2:0.05 0.4:4:1:0.05 \
             0.4:8:1:0.03 0.4:4:1:0.02 0.4:2:1:0.05
CORNERS_OPTS ?= -Et 0.4 -Ex 8 -En 2 -Ed 0.1
# nconv variants for qsrpict's samples (docs/recon.md): nc is the paper's method; ncL filters
# log values; vnc varies the scale; ea is edge-aware, guided by snapshot's edge map (its threshold the
# quadtree's, so the edge band it keeps apart is the band traced at full density); eag adds the
# G-buffer to it; pp is OIIO's push-pull.
NCONV_VARIANTS ?= nc ncL vnc ea eag pp
SWEEP_VARIANTS ?= nc ea
NCONV_nc  = -M nc
NCONV_ncL = -M nc -L
NCONV_vnc = -M vnc
NCONV_ea  = -M ea -e $(@D)/edges.hdr
NCONV_eag = -M ea -e $(@D)/edges.hdr -g $(@D)/gbuffer.exr
NCONV_pp  = -M pp
# The main job (README's first command): the Cornell box at this size and setting.
MAIN_RES ?= 256
MAIN_AB  ?= 1
MAIN_REPEAT ?= 1
MAIN_QSR_SWEEP ?= 0.05:8:1 0.4:32:1 1.6:64:2 0.05:4:1:8 0.05:4:1:8:0.1 0.05:2:1:4 0.05:2:1:0
MAIN_SRP_SWEEP ?= 0.05 0.4
MAIN_PS_SWEEP  ?= 4 16
MAIN_CQ_SWEEP  ?= 0.4:16:2:0.2 0.4:8:1:0.1 0.05:8:1:0
MAIN_NCONV_VARIANTS ?= nc ea
MAIN_SWEEP_VARIANTS ?= nc ea

QSRPICT  := $(BIN)/qsrpict
SNAPSHOT := $(BIN)/snapshot
NCONV    := $(BIN)/nconv
IMGCMP   := $(BIN)/imgcmp
RAD2POV  := $(BIN)/rad2pov
POVRAY   ?= povray
TIMED    := $(CURDIR)/tools/timed.sh
REPORT   := $(abspath ../scripts/report.py)
CFG      := res$(RES)_ab$(AB)_pj$(PJ)
O        := $(OUTROOT)/$(CFG)
LOCK     := $(OUTROOT)/.render.lock
# Untimed work (metrics, pictures) holds the same lock as the timed steps (tools/timed.sh).
LOCKED   := flock $(LOCK)

SHELL := /bin/bash
.DELETE_ON_ERROR:
# Keep what the pattern chains make (sparse samples, logs): outputs are written to .tmp and renamed,
# so a kept file is always complete. (Not .SECONDARY: a missing secondary file would not be remade.)
.PRECIOUS: %.hdr %.rec %.json %.png %.exr %.pov %.ini
.SUFFIXES:

# Every qsrpict run in one comparison: the same view, resolution, jitter, ambient setting, threads.
common = -vf $(1)/$(1).vf -x $(RES) -y $(RES) -pj $(PJ) -ab $(AB) -n $(THREADS) -t 100000 $(RPICT_OPTS)
scene_files = $(1)/$(1).rad $(1)/$(1).vf

sweep_id   = t$(word 1,$(subst :, ,$(1)))_x$(word 2,$(subst :, ,$(1)))_n$(word 3,$(subst :, ,$(1)))$(if $(word 4,$(subst :, ,$(1))),_a$(word 4,$(subst :, ,$(1))))$(if $(word 5,$(subst :, ,$(1))),_d$(word 5,$(subst :, ,$(1))))
qsr_points = $(foreach v,$(SWEEP_VARIANTS),$(foreach p,$(QSR_SWEEP),rc$(v)_$(call sweep_id,$(p))))
srp_points = $(foreach t,$(SRP_SWEEP),srpict_t$(t))
ps_points  = $(foreach s,$(PS_SWEEP),ps$(s))
cq_id      = cq_t$(word 1,$(subst :, ,$(1)))_x$(word 2,$(subst :, ,$(1)))_n$(word 3,$(subst :, ,$(1)))_d$(word 4,$(subst :, ,$(1)))
cq_points  = $(foreach p,$(CQ_SWEEP),$(call cq_id,$(p)))
# With indirect light the reference has its own noise (the ambient cache's records): FLOOR_OPTS
# renders every pixel with 4x the ambient rays and half the cache's -aa; its distance from the
# reference is what any other independent picture of the scene is expected to differ by too.
FLOOR_OPTS ?= -ps 1 -ad 2048 -as 512 -aa 0.1
floor_method = $(if $(filter 0,$(AB)),,floor)
# Everything measured against the reference, per scene.
methods = $(floor_method) ps4 srpict corners $(addprefix qsr_,$(NCONV_VARIANTS)) pov $(qsr_points) $(srp_points) $(ps_points) $(cq_points)

# The farm: tiles on ENGINE (slurm or parallel; SSHLOGIN for parallel's hosts, SBATCH_OPTS for
# sbatch), with an ambient file shared by the tiles where AB > 0 (qsrfarm's first pass fills it).
ENGINE   ?= parallel
TILES    ?= 4x4
SSHLOGIN ?= :
SBATCH_OPTS ?=
# EXACT=1: qsrfarm -exact (the tiles again from the completed ambient file), and the one process
# reads a copy of the farm's file, so that at AB > 0 too the two are to be the same bytes.
EXACT    ?=
FARM_DIR := $(OUTROOT)/farm_$(CFG)_$(ENGINE)_$(TILES)
farm_amb = $(if $(filter 0,$(AB)),,-af $(FARM_DIR)/$(1).amb)

# The frontier (issue 16): bench/selective_frontier.sh at its own size and ambient setting, into that
# configuration's report folder (report.py adds its summary to a report made there).
FRONTIER_RES    ?= 1024
FRONTIER_AB     ?= 1
FRONTIER_SCENES ?= room thin
FRONTIER_REPEAT ?= 3
# More options for the script (e.g. -q for its quick mode, -m "ps corners", -p "-ad 256").
FRONTIER_OPTS   ?=
FRONTIER_DIR    := $(OUTROOT)/res$(FRONTIER_RES)_ab$(FRONTIER_AB)_pj$(PJ)/frontier
FRONTIER_SH     := $(abspath ../bench/selective_frontier.sh)

.PHONY: all main report twins check-tools clean-cfg farm frontier
all: report

report: $(O)/report.md
	@echo "scenes: report in $(abspath $(O))/report.md"

main:
	@$(MAKE) --no-print-directory SCENES=cornell RES=$(MAIN_RES) AB=$(MAIN_AB) REPEAT=$(MAIN_REPEAT) \
	    QSR_SWEEP="$(MAIN_QSR_SWEEP)" SRP_SWEEP="$(MAIN_SRP_SWEEP)" PS_SWEEP="$(MAIN_PS_SWEEP)" CQ_SWEEP="$(MAIN_CQ_SWEEP)" \
	    NCONV_VARIANTS="$(MAIN_NCONV_VARIANTS)" SWEEP_VARIANTS="$(MAIN_SWEEP_VARIANTS)" \
	    OUTROOT=$(OUTROOT) REPORT_NAME=main report
	@python3 $(REPORT) --tables-only $(OUTROOT)/res$(MAIN_RES)_ab$(MAIN_AB)_pj$(PJ) cornell

REPORT_NAME ?= full
$(O)/report.md: $(foreach s,$(SCENES),$(foreach m,$(methods),$(O)/$(s)/$(m).json) $(O)/$(s)/ref.rec $(O)/$(s)/quadtree.png $(O)/$(s)/samples.png) \
    $(O)/startup.rec $(REPORT)
	python3 $(REPORT) --name $(REPORT_NAME) --res $(RES) --ab $(AB) --pj $(PJ) --threads $(THREADS) \
	    --methods "$(methods)" $(O) $(SCENES)

frontier: $(FRONTIER_DIR)/frontier.tsv
	@echo "scenes: frontier in $(abspath $(FRONTIER_DIR)): frontier.tsv, summary.md, frontier_*.png/.svg"

# Made in a folder beside it and renamed when complete, so a stopped run leaves no table behind.
$(FRONTIER_DIR)/frontier.tsv: $(foreach s,$(FRONTIER_SCENES),$(call scene_files,$(s))) $(QSRPICT) $(SNAPSHOT) $(NCONV) $(IMGCMP) \
    $(FRONTIER_SH) ../bench/frontier_summary.py
	rm -rf $(FRONTIER_DIR).tmp
	bash $(FRONTIER_SH) -x $(FRONTIER_RES) -a $(FRONTIER_AB) -s "$(FRONTIER_SCENES)" -r $(FRONTIER_REPEAT) -n $(THREADS) -j $(PJ) \
	    $(if $(RPICT_OPTS),-p "$(RPICT_OPTS)") $(FRONTIER_OPTS) -o $(FRONTIER_DIR).tmp $(BIN)
	rm -rf $(FRONTIER_DIR) && mv $(FRONTIER_DIR).tmp $(FRONTIER_DIR)

# A tool that is not built stops the batch with a message, never a made-up result.
$(BIN)/%:
	@echo "scenes: $@ does not exist: build it first (cmake --build <build dir>; see README)" >&2; exit 1

# Every scene as tiles, then one process with the same options; the two are compared (at -ab 0
# their pixels are the same bytes; with the cache, see docs/farm.md). Always made afresh.
farm: $(BIN)/qsrfarm $(BIN)/qsrpict $(BIN)/qsrmerge $(BIN)/pcompare
	@mkdir -p $(FARM_DIR)
	@set -e; for s in $(SCENES); do \
	    rm -f $(FARM_DIR)/$$s.hdr $(FARM_DIR)/$$s.one.hdr $(FARM_DIR)/$$s.amb $(FARM_DIR)/$$s.one.amb; \
	    $(BIN)/qsrfarm -engine $(ENGINE) -tiles $(TILES) -sshlogin "$(SSHLOGIN)" $(if $(SBATCH_OPTS),-sbatch "$(SBATCH_OPTS)") \
	        $(if $(EXACT),$(if $(filter 0,$(AB)),,-exact)) -o $(FARM_DIR)/$$s.hdr -- $(call common,$$s) $(call farm_amb,$$s) -w- $$s/$$s.rad; \
	    $(if $(EXACT),$(if $(filter 0,$(AB)),,cp $(FARM_DIR)/$$s.amb $(FARM_DIR)/$$s.one.amb;)) \
	    $(QSRPICT) $(call common,$$s) $(if $(filter 0,$(AB)),,-af $(FARM_DIR)/$$s.one.amb) -w- -o $(FARM_DIR)/$$s.one.hdr $$s/$$s.rad; \
	    if cmp -s <(sed '1,/^$$/d' $(FARM_DIR)/$$s.hdr) <(sed '1,/^$$/d' $(FARM_DIR)/$$s.one.hdr); then \
	        echo "scenes: farm $$s: $(TILES) tiles on $(ENGINE), byte for byte the one-process picture"; \
	    else \
	        echo "scenes: farm $$s: $(TILES) tiles on $(ENGINE) against one process:"; \
	        $(BIN)/pcompare $(FARM_DIR)/$$s.one.hdr $(FARM_DIR)/$$s.hdr | sed 's/^/    /'; \
	    fi; \
	done; echo "scenes: farm pictures in $(abspath $(FARM_DIR))"

check-tools:
	@for t in $(QSRPICT) $(SNAPSHOT) $(NCONV) $(IMGCMP) $(RAD2POV); do \
	    if [ -x $$t ]; then echo "ok       $$t"; else echo "MISSING  $$t"; fi; done; \
	if command -v $(POVRAY) >/dev/null; then echo "ok       $(POVRAY)"; else echo "MISSING  $(POVRAY)"; fi; \
	if command -v gnuplot >/dev/null; then echo "ok       gnuplot"; else echo "MISSING  gnuplot"; fi

# What every qsrpict run pays before its first ray: process start and loading its shared libraries.
$(O)/startup.rec: $(QSRPICT) | $(O)/.dir
	$(TIMED) $@ - $(LOCK) -- $(QSRPICT) -version

$(O)/.dir:
	@mkdir -p $(@D) && touch $@
$(O)/%/.dir:
	@mkdir -p $(@D) && touch $@

# "t0.1_x16_n1" -> -Et 0.1 -Ex 16 -En 1; "t0.1_x4_n1_a8_d0.1" adds -Ea 8 -Ed 0.1
sweep_opts = $(subst _d, -Ed ,$(subst _a, -Ea ,$(subst _n, -En ,$(subst _x, -Ex ,$(patsubst t%,-Et %,$(1))))))

# "t0.4_x8_n2_d0.1" -> -Et 0.4 -Ex 8 -En 2 -Ed 0.1
cq_opts = $(subst _d, -Ed ,$(subst _n, -En ,$(subst _x, -Ex ,$(patsubst t%,-Et %,$(1)))))

# A sweep point reconstructed with nconv variant $(2) (scene $(1)).
define sweep_recon_rule
.PRECIOUS: $(O)/$(1)/rc$(2)_%.hdr $(O)/$(1)/rc$(2)_%.rec
$(O)/$(1)/rc$(2)_%.hdr $(O)/$(1)/rc$(2)_%.rec: $(O)/$(1)/sw_%.hdr $(O)/$(1)/gbuffer.exr $(NCONV)
	$(TIMED) $(O)/$(1)/rc$(2)_$$*.rec $(O)/$(1)/rc$(2)_$$*.hdr $(LOCK) -- $(NCONV) -t $$(NCONV_$(2)) \
	    $(if $(filter ea eag,$(2)),-et $$(patsubst t%,%,$$(word 1,$$(subst _, ,$$*)))) $(O)/$(1)/sw_$$*.hdr

endef

# Rules per scene: $(1) = scene name.
define scene_rules
# Make keeps the intermediate files of a pattern chain only when the rule's own target pattern is
# precious (a bare %.hdr does not match these).
.PRECIOUS: $(O)/$(1)/ps%.hdr $(O)/$(1)/ps%.rec $(O)/$(1)/srpict_t%.hdr $(O)/$(1)/srpict_t%.rec $(O)/$(1)/cq_%.hdr $(O)/$(1)/cq_%.rec \
    $(O)/$(1)/qsr_%.hdr $(O)/$(1)/qsr_%.rec $(O)/$(1)/sw_%.hdr $(O)/$(1)/sw_%.rec $(O)/$(1)/%.json
# Full reference: every pixel traced (rpict -ps 1).
$(O)/$(1)/ref.hdr $(O)/$(1)/ref.rec &: $(call scene_files,$(1)) $(QSRPICT) | $(O)/$(1)/.dir
	$(TIMED) $(O)/$(1)/ref.rec $(O)/$(1)/ref.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) -ps 1 $(1)/$(1).rad

# The reference's noise floor (AB > 0): a better-converged render of every pixel, untimed.
$(O)/$(1)/floor.hdr: $(call scene_files,$(1)) $(QSRPICT) | $(O)/$(1)/.dir
	$(LOCKED) $(QSRPICT) $(call common,$(1)) $(FLOOR_OPTS) $(1)/$(1).rad > $$@.tmp 2> $(O)/$(1)/floor.log && mv $$@.tmp $$@

# rpict's own adaptive sampling, -ps N (N = 4 is rpict's default).
$(O)/$(1)/ps%.hdr $(O)/$(1)/ps%.rec: $(call scene_files,$(1)) $(QSRPICT) | $(O)/$(1)/.dir
	$(TIMED) $(O)/$(1)/ps$$*.rec $(O)/$(1)/ps$$*.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) -ps $$* $(1)/$(1).rad

# Snapshot: the rasterised preview, the edge map (the guide) and the G-buffer.
$(O)/$(1)/edges.hdr $(O)/$(1)/gbuffer.exr $(O)/$(1)/preview.hdr $(O)/$(1)/snapshot.rec &: $(call scene_files,$(1)) $(SNAPSHOT) | $(O)/$(1)/.dir
	TIMED_RM="$(O)/$(1)/edges.hdr $(O)/$(1)/gbuffer.exr $(O)/$(1)/preview.hdr" $(TIMED) $(O)/$(1)/snapshot.rec - $(LOCK) -- $(SNAPSHOT) -vf $(1)/$(1).vf -x $(RES) -y $(RES) -Et 0 -t 1 \
	    -o $(O)/$(1)/preview.hdr -E $(O)/$(1)/edges.hdr -G $(O)/$(1)/gbuffer.exr $(1)/$(1).rad

# The srpict baseline: 4 x 4 blocks, refined where the guide has edges (its picture is complete).
$(O)/$(1)/srpict.hdr $(O)/$(1)/srpict.rec &: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/srpict.rec $(O)/$(1)/srpict.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em adaptive $(1)/$(1).rad
$(O)/$(1)/srpict_t%.hdr $(O)/$(1)/srpict_t%.rec: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/srpict_t$$*.rec $(O)/$(1)/srpict_t$$*.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em adaptive -Et $$* $(1)/$(1).rad

# qsrpict -Em corners: the quadtree's leaves sampled at their corners and filled in (a full picture).
$(O)/$(1)/corners.hdr $(O)/$(1)/corners.rec &: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/corners.rec $(O)/$(1)/corners.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em corners $(CORNERS_OPTS) $(1)/$(1).rad
# Its sweep: cq_tT_xX_nN_dD = guide threshold T, largest leaf X, smallest leaf N, contrast D.
$(O)/$(1)/cq_%.hdr $(O)/$(1)/cq_%.rec: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/cq_$$*.rec $(O)/$(1)/cq_$$*.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em corners $$(call cq_opts,$$*) $(1)/$(1).rad

# qsrpict: quadtree samples from the guide (default budget), then each nconv variant.
$(O)/$(1)/qsr_samples.hdr $(O)/$(1)/qsr_samples.rec &: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/qsr_samples.rec $(O)/$(1)/qsr_samples.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em quadtree $(1)/$(1).rad
# The quadtree and the chosen pixels as pictures (the paper's figure 4), untimed: writing PNG loads
# OpenImageIO, which would add its start-up to the render's time. The plan depends on the guide
# alone, so a direct-only run draws the same one.
$(O)/$(1)/quadtree.png $(O)/$(1)/samples.png &: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	rm -f $(O)/$(1)/quadtree.png $(O)/$(1)/samples.png
	$(LOCKED) $(QSRPICT) $(call common,$(1)) -ab 0 -E $(O)/$(1)/edges.hdr -Em quadtree -Eq $(O)/$(1)/quadtree.png \
	    -Ep $(O)/$(1)/samples.png $(1)/$(1).rad > /dev/null 2> $(O)/$(1)/quadtree.log
$(O)/$(1)/qsr_%.hdr $(O)/$(1)/qsr_%.rec: $(O)/$(1)/qsr_samples.hdr $(O)/$(1)/gbuffer.exr $(NCONV)
	$(TIMED) $(O)/$(1)/qsr_$$*.rec $(O)/$(1)/qsr_$$*.hdr $(LOCK) -- $(NCONV) -t $$(NCONV_$$*) $(O)/$(1)/qsr_samples.hdr

# The qsrpict budget sweep: sw_tT_xX_nN = guide threshold T, largest leaf X, smallest leaf N.
$(O)/$(1)/sw_%.hdr $(O)/$(1)/sw_%.rec: $(call scene_files,$(1)) $(QSRPICT) $(O)/$(1)/edges.hdr
	$(TIMED) $(O)/$(1)/sw_$$*.rec $(O)/$(1)/sw_$$*.hdr $(LOCK) -- $(QSRPICT) $(call common,$(1)) \
	    -E $(O)/$(1)/edges.hdr -Em quadtree $$(call sweep_opts,$$*) $(1)/$(1).rad
$(foreach v,$(SWEEP_VARIANTS),$(call sweep_recon_rule,$(1),$(v)))

# POV-Ray: the twin made by rad2pov for this batch's settings, one ray per pixel centre.
$(O)/$(1)/twin.pov $(O)/$(1)/twin.ini &: $(call scene_files,$(1)) $(RAD2POV) | $(O)/$(1)/.dir
	rm -f $(O)/$(1)/twin.ini
	$(RAD2POV) -vf $(1)/$(1).vf -x $(RES) -y $(RES) -ab $(AB) $(RPICT_OPTS) -W $(O)/$(1)/twin.ini $(1)/$(1).rad > $(O)/$(1)/twin.pov.tmp
	mv $(O)/$(1)/twin.pov.tmp $(O)/$(1)/twin.pov
$(O)/$(1)/pov.hdr $(O)/$(1)/pov.rec &: $(O)/$(1)/twin.pov $(O)/$(1)/twin.ini
	@command -v $(POVRAY) >/dev/null || { echo "scenes: $(POVRAY) is not installed (POV-Ray 3.7)" >&2; exit 1; }
	rm -f $(O)/$(1)/pov.hdr
	$(TIMED) $(O)/$(1)/pov.rec - $(LOCK) -- $(POVRAY) $(O)/$(1)/twin.ini +WT$(THREADS) +I$(O)/$(1)/twin.pov +O$(O)/$(1)/pov.hdr
	@test -s $(O)/$(1)/pov.hdr || { echo "scenes: POV-Ray wrote no picture (see $(O)/$(1)/pov.rec.log)" >&2; exit 1; }

# Metrics of each method against the reference (imgcmp -j: RMSE, FLIP, Yee and more).
$(O)/$(1)/%.json: $(O)/$(1)/%.hdr $(O)/$(1)/ref.hdr $(IMGCMP)
	$(LOCKED) $(IMGCMP) -j -n 1 $(IMGCMP_OPTS) $(O)/$(1)/ref.hdr $$< > $$@.tmp && mv $$@.tmp $$@
endef
$(foreach s,$(SCENES),$(eval $(call scene_rules,$(s))))

# The committed POV-Ray twins: rad2pov's output for the scene's own view, direct light only, 512 x 512.
twins: $(foreach s,$(SCENES),$(s)/$(s).pov)
%.pov: %.rad %.vf $(RAD2POV)
	@s=$$(basename $*); rm -f $*.ini; \
	$(RAD2POV) -vf $*.vf -x 512 -y 512 -W $*.ini $*.rad > $@.tmp && mv $@.tmp $@ && echo "scenes: wrote $@ and $*.ini"

clean-cfg:
	rm -rf $(O)

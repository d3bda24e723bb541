# Chapter 5 (included by the top Makefile): section 5.2 (five packings, seeds 7, 8, 9, 11, 12:
# uniaxial at two dampings, 20 MPa triaxial to 1 % strain intact and with an unbonded weak region,
# damping runs Q2/Q30/Q200 on the seed-10000 sample) and 5.1 (the Table 5.1 sandstone, calibrated like
# chapter 4's, triaxial at 0, 20, 40 MPa, and with a smooth joint at 20 and 40 MPa). Tables and
# figures in figures/ch5/$(SIZE); runs in runs/ch5/$(SIZE), each done when its .done stamp holds its
# scene data's digest (run_scene), an interrupted run resumes from its checkpoint. The run list is experiments/ch5/scenes.py's.
CH5_RUNDIR := runs/ch5/$(SIZE)
CH5_FIGDIR := figures/ch5/$(SIZE)
CH5_SEEDS := 7 8 9 11 12
# (the two calibration samples first: their calibrations are the critical path under make -j)
CH5_GENESIS := s52_genesis_10000 s51_genesis $(foreach s,$(CH5_SEEDS),s52_genesis_$(s))
CH5_51 := $(foreach s,0 20 40,s51_triax_$(s))
# the jointed runs of 5.1 (smooth joint, Table 5.3), as scenes.jointed(SIZE): all four radii at full, only the
# 6 mm joint (scaled to the specimen) below
CH5_51J := $(if $(filter full,$(SIZE)),$(foreach r,6 4 3 2,$(foreach s,20 40,s51_joint$(r)_$(s))),s51_joint6_20 s51_joint6_40)
CH5_51 += $(CH5_51J)
CH5_52_UCS := $(foreach s,$(CH5_SEEDS),s52_ucs_$(s)_a0.7 s52_ucs_$(s)_a0.05236)
CH5_52_TRIAX := $(foreach s,$(CH5_SEEDS),s52_S$(s) s52_S$(s)w) s52_Q2 s52_Q30 s52_Q200
CH5_RUNS := $(CH5_GENESIS) $(CH5_52_TRIAX) $(CH5_51) $(CH5_52_UCS)
CH5_CAL := $(CH5_RUNDIR)/cal51/calibration.json $(CH5_RUNDIR)/cal52/calibration.json

# Scene files, written from the chapter's scene data (built on chapter 4's); a run is redone only where
# its data change.
CH5_CODE := experiments/ch5/scenes.py experiments/ch4/scenes.py experiments/common/scene.py
$(CH5_RUNDIR)/%.toml: $(CH5_CODE) | deps
	@$(PY) -m experiments.ch5.scenes $(SIZE) $(CH5_RUNDIR) $*

$(CH5_RUNDIR)/%.done: $(CH5_RUNDIR)/%.toml | build
	$(call run_scene,ch5,$(CH5_RUNDIR),$*)

# Each test needs its sample's genesis.
$(foreach t,$(CH5_51),$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s51_genesis.done
define CH5_SEED_DEPS
$(foreach t,s52_ucs_$(1)_a0.7 s52_ucs_$(1)_a0.05236 s52_S$(1) s52_S$(1)w,$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s52_genesis_$(1).done
endef
$(foreach s,$(CH5_SEEDS),$(eval $(call CH5_SEED_DEPS,$(s))))
$(foreach t,s52_Q2 s52_Q30 s52_Q200,$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s52_genesis_10000.done

# Calibrations (scenes.calibrations) on a copy of the section's calibration sample: 5.1 to Table 5.2
# from Table 5.1, 5.2 to the Piceance sandstone from Table 4.3 on the seed-10000 sample (thesis 5.2.3).
# The tests' micro-parameters and V_P, V_S come from calibration.json.
$(CH5_RUNDIR)/cal51/calibration.json: $(CH5_RUNDIR)/s51_genesis.done
$(CH5_RUNDIR)/cal52/calibration.json: $(CH5_RUNDIR)/s52_genesis_10000.done
$(CH5_RUNDIR)/cal51/calibration.json: CH5_SAMPLE = s51_genesis
$(CH5_RUNDIR)/cal52/calibration.json: CH5_SAMPLE = s52_genesis_10000
$(CH5_CAL): $(CH5_CODE) experiments/common/calibration.py experiments/common/run.py | build
	@mkdir -p $(@D) && cp $(CH5_RUNDIR)/sample_$(CH5_SAMPLE).h5 $(@D)/sample.h5
	$(call calibrate,ch5,$(CH5_RUNDIR),$(if $(findstring cal51,$@),5.1,5.2),$(@D))

# At SIZE=full the seed-10000 sample and its calibration to the Piceance sandstone are chapter 4's (the
# same scenes but for their file names, which run.py --copy checks), so they are copied from runs/ch4/full
# instead of being run again: about 3 CPU-hours (the calibration copies each such finished test itself).
ifeq ($(SIZE),full)
$(CH5_RUNDIR)/s52_genesis_10000.done: $(CH5_RUNDIR)/s52_genesis_10000.toml runs/ch4/full/genesis.done
	@$(PY) -m experiments.common.run --copy runs/ch4/full/genesis.toml --label "ch5 $(SIZE)" $(CH5_RUNDIR) s52_genesis_10000
$(CH5_RUNDIR)/cal52/calibration.json: runs/ch4/full/calibration.json
endif
$(foreach t,$(CH5_51),$(CH5_RUNDIR)/$(t).toml): $(CH5_RUNDIR)/cal51/calibration.json
$(foreach t,$(CH5_52_UCS) $(CH5_52_TRIAX),$(CH5_RUNDIR)/$(t).toml): $(CH5_RUNDIR)/cal52/calibration.json

$(CH5_FIGDIR)/README.md: $(foreach r,$(CH5_RUNS),$(CH5_RUNDIR)/$(r).done) $(CH5_CAL) $(call figure_code,ch5)
	$(PY) -m experiments.ch5.figures $(SIZE) $(CH5_RUNDIR) $(CH5_FIGDIR)

# Dynamic damping (scenes.DYNAMIC_51): the 20 MPa test of 5.1 at alpha 0.7 without and with dynamic damping,
# beside s51_triax_20; apart from `make ch5` (CI time), its table joins the README when both have run.
CH5_DYNAMIC := s51_triax_20_a0.7 s51_triax_20_dynamic
$(foreach t,$(CH5_DYNAMIC),$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s51_genesis.done
$(foreach t,$(CH5_DYNAMIC),$(CH5_RUNDIR)/$(t).toml): $(CH5_RUNDIR)/cal51/calibration.json
$(eval $(call study,ch5-dynamic,$(CH5_FIGDIR)/README.md,$(foreach t,$(CH5_DYNAMIC),$(CH5_RUNDIR)/$(t).done)))

# The two readings of the joint's angle (scenes.joint_readings): the 6 and 4 mm joints at 20 and 40 MPa with the
# plane at 27 deg to the axis (the default, make ch5's at full) and with the normal there; apart from `make ch5`
# (CI time), its table joins the README when all have run.
CH5_READINGS := $(foreach r,6 4,$(foreach s,20 40,s51_joint$(r)_$(s) s51_joint$(r)_$(s)_normal))
$(foreach t,$(CH5_READINGS),$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s51_genesis.done
$(foreach t,$(CH5_READINGS),$(CH5_RUNDIR)/$(t).toml): $(CH5_RUNDIR)/cal51/calibration.json
$(eval $(call study,ch5-joint-readings,$(CH5_FIGDIR)/README.md,$(foreach t,$(CH5_READINGS),$(CH5_RUNDIR)/$(t).done)))

# Loading-rate study (scenes.RATE_52): S7's 20 MPa test at 2.5, 1 and 0.5 /s beside s52_S7 at 5 /s; apart from
# `make ch5` (CI time; at SIZE=full about 1,000, 2,600 and 5,200 s on one core), its table joins the README
# for the rates that have run (`make ch5-rate CH5_RATES="2.5 1"` runs some of them).
CH5_RATES ?= 2.5 1 0.5
CH5_RATE_RUNS := $(foreach v,$(CH5_RATES),s52_S7_rate$(v))
$(foreach t,$(CH5_RATE_RUNS),$(CH5_RUNDIR)/$(t).done): $(CH5_RUNDIR)/s52_genesis_7.done
$(foreach t,$(CH5_RATE_RUNS),$(CH5_RUNDIR)/$(t).toml): $(CH5_RUNDIR)/cal52/calibration.json
$(eval $(call study,ch5-rate,$(CH5_FIGDIR)/README.md,$(foreach t,$(CH5_RATE_RUNS),$(CH5_RUNDIR)/$(t).done)))

.PRECIOUS: $(CH5_RUNDIR)/%.toml $(CH5_RUNDIR)/%.done
.PHONY: ch5
ch5: $(CH5_FIGDIR)/README.md

# Both sizes side by side (figures/ch5/sizes.md): the tables of figures/ch5/small and figures/ch5/full,
# each written by its own `make ch5 SIZE=...`.
.PHONY: ch5-sizes
ch5-sizes: | deps
	@for s in small full; do test -f figures/ch5/$$s/README.md || \
	  { echo "ch5-sizes: figures/ch5/$$s is missing: run make ch5 SIZE=$$s first"; exit 2; }; done
	$(PY) -m experiments.ch5.sizes figures/ch5/small figures/ch5/full figures/ch5

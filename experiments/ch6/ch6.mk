# Chapter 6 (included by the top Makefile): section 6.1, joint calibration by direct shear of a block of
# chapter 4's sandstone (its genesis parameters, its calibration at the same SIZE) across three joints:
# bonds crossing the plane removed, a 0.9 mm unbonded slab, a smooth joint; section 6.2, uniaxial tests
# of chapter 5's packings S7, S8, S9 with a slab joint at 0-90 deg; section 6.3, triaxial tests of an
# intact and two jointed samples with the energy ledger; tables and figures in figures/ch6/$(SIZE). Runs live in runs/ch6/$(SIZE); each is done when its .done stamp holds its scene
# data's digest (run_scene), and an interrupted run resumes from its checkpoint. The run list is
# experiments/ch6/scenes.py's (shear_runs).
CH6_RUNDIR := runs/ch6/$(SIZE)
CH6_FIGDIR := figures/ch6/$(SIZE)
# (as scenes.shear_runs, scenes.half_damping_runs, scenes.long_runs and scenes.jointed_runs: the thesis' normal stresses and angles at full, part of them below)
ifeq ($(SIZE),full)
CH6_SHEAR := $(foreach s,5 10 15 20 25 30,shear_cut_$(s)) $(foreach s,5 10 15 20 25 30 35 40,shear_slab_$(s)) \
  $(foreach s,10 20 30 40,shear_smooth_$(s)) $(foreach s,10 20 40,shear_wide_$(s)) shear_slab_20_half_speed \
  shear_cut_20_half_speed shear_smooth_20_half_damping shear_cut_20_long shear_slab_20_long
CH6_BETAS := 0 15 30 45 60 75 90
else
CH6_SHEAR := $(foreach s,5 10 20 30,shear_cut_$(s)) $(foreach s,5 10 20 30 40,shear_slab_$(s)) \
  $(foreach s,10 20 40,shear_smooth_$(s)) shear_wide_20 shear_slab_20_half_speed shear_smooth_20_half_damping \
  shear_cut_20_long shear_slab_20_long
CH6_BETAS := 0 30 45 60 90
endif
# 6.3: triaxial tests of H1 (intact), J1 (slab joint) and J1s (smooth joint), as scenes.RUNS_63; at full size on
# their own ~73,000-ball sample (genesis_h1), below on chapter 4's sample
CH6_TRIAXIAL := $(foreach n,H1 J1 J1s,triaxial_$(n))
# (the full-size sample's genesis, hours long, listed after the direct-shear and jointed runs, so that
# Make, which follows the list, runs those first)
ifeq ($(SIZE),full)
CH6_H1_SAMPLE := $(CH6_RUNDIR)/genesis_h1.done
CH6_H1_GENESIS := genesis_h1
else
CH6_H1_SAMPLE := runs/ch4/$(SIZE)/genesis.done
CH6_H1_GENESIS :=
endif
CH6_SEEDS := 7 8 9
CH6_JOINTED := $(foreach s,$(CH6_SEEDS),$(foreach b,$(CH6_BETAS),jointed_$(s)_b$(b)))
CH6_RUNS := genesis_block $(CH6_SHEAR) $(CH6_JOINTED) $(CH6_H1_GENESIS) $(CH6_TRIAXIAL)
# chapter 5's runs that 6.2 uses: the packings, their calibration, and their intact uniaxial tests (E_m)
CH6_CH5 := runs/ch5/$(SIZE)
CH6_INTACT := $(foreach s,$(CH6_SEEDS),$(CH6_CH5)/s52_ucs_$(s)_a0.7.done)

CH6_CODE := experiments/ch6/scenes.py experiments/ch5/scenes.py experiments/ch4/scenes.py experiments/common/scene.py
$(CH6_RUNDIR)/%.toml: $(CH6_CODE) | deps
	@$(PY) -m experiments.ch6.scenes $(SIZE) $(CH6_RUNDIR) $*

$(CH6_RUNDIR)/%.done: $(CH6_RUNDIR)/%.toml | build
	$(call run_scene,ch6,$(CH6_RUNDIR),$*)

# The tests use chapter 4's calibrated micro-parameters and the block's genesis sample.
$(foreach t,$(CH6_SHEAR),$(CH6_RUNDIR)/$(t).toml): runs/ch4/$(SIZE)/calibration.json
$(foreach t,$(CH6_SHEAR),$(CH6_RUNDIR)/$(t).done): $(CH6_RUNDIR)/genesis_block.done
$(foreach t,$(CH6_TRIAXIAL),$(CH6_RUNDIR)/$(t).toml): runs/ch4/$(SIZE)/calibration.json runs/ch4/$(SIZE)/genesis.done
$(foreach t,$(CH6_TRIAXIAL),$(CH6_RUNDIR)/$(t).done): $(CH6_H1_SAMPLE)
$(foreach t,$(CH6_JOINTED),$(CH6_RUNDIR)/$(t).toml): $(CH6_CH5)/cal52/calibration.json
define CH6_SEED_DEPS
$(foreach b,$(CH6_BETAS),$(CH6_RUNDIR)/jointed_$(1)_b$(b).done): $(CH6_CH5)/s52_genesis_$(1).done
endef
$(foreach s,$(CH6_SEEDS),$(eval $(call CH6_SEED_DEPS,$(s))))

$(CH6_FIGDIR)/README.md: $(foreach r,$(CH6_RUNS),$(CH6_RUNDIR)/$(r).done) $(CH6_INTACT) $(call figure_code,ch6)
	$(PY) -m experiments.ch6.figures $(SIZE) $(CH6_RUNDIR) $(CH6_FIGDIR)

.PRECIOUS: $(CH6_RUNDIR)/%.toml $(CH6_RUNDIR)/%.done
.PHONY: ch6
ch6: $(CH6_FIGDIR)/README.md

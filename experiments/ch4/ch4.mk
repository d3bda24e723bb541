# Chapter 4 (included by the top Makefile): genesis, calibration, uniaxial (at the production
# loading rate and at half of it), triaxial and Brazilian tests, porosity sweep; tables and figures in
# figures/ch4/$(SIZE). Runs live in runs/ch4/$(SIZE); each is done when its .done stamp holds its scene
# data's digest (run_scene), and an interrupted run resumes from its checkpoint.
CH4_RUNDIR := runs/ch4/$(SIZE)
CH4_FIGDIR := figures/ch4/$(SIZE)
# Table 4.1 (as scenes.sweep_run): at full size the sweep's cylinder is the sample's, and its 2.8 row is genesis
CH4_SWEEP := $(foreach r,$(if $(filter full,$(SIZE)),,2.8) 5 10 15,genesis_ratio_$(r))
# The quasi-static check (the uniaxial test at half the loading rate): part of ch4 at full size, `make
# ch4-quasistatic` below it (CI time: 15 CPU-minutes at SIZE=small)
CH4_QUASISTATIC := uniaxial_half_rate
CH4_TESTS := uniaxial $(if $(filter full,$(SIZE)),$(CH4_QUASISTATIC)) $(foreach s,10 20 30 50,triaxial_$(s))
# Porosity reduction (Table 4.2, Fig 4.2): part of ch4 at full size, `make ch4-porosity` below it (CI time)
CH4_POROSITY := genesis_reduced triaxial_10_reduced
# (in critical-path order, which `make -j` follows: genesis, calibration, its tests; then the rest)
CH4_RUNS := genesis $(CH4_TESTS) genesis_disc brazilian $(CH4_SWEEP) $(if $(filter full,$(SIZE)),$(CH4_POROSITY))

# Scene files, written from the chapter's scene data; a run is redone only where its data change.
CH4_CODE := experiments/ch4/scenes.py experiments/common/scene.py
$(CH4_RUNDIR)/%.toml: $(CH4_CODE) | deps
	@$(PY) -m experiments.ch4.scenes $(SIZE) $(CH4_RUNDIR) $*

$(CH4_RUNDIR)/%.done: $(CH4_RUNDIR)/%.toml | build
	$(call run_scene,ch4,$(CH4_RUNDIR),$*)

$(foreach t,$(CH4_TESTS),$(CH4_RUNDIR)/$(t).done): $(CH4_RUNDIR)/genesis.done
$(CH4_RUNDIR)/brazilian.done: $(CH4_RUNDIR)/genesis_disc.done

# Calibration to the Piceance sandstone (thesis 4.5) on the genesis sample; the laboratory tests
# use the micro-parameters it finds (their scene files are written from calibration.json).
$(CH4_RUNDIR)/calibration.json: $(CH4_RUNDIR)/genesis.done $(CH4_CODE) experiments/common/calibration.py \
  experiments/common/run.py | build
	$(call calibrate,ch4,$(CH4_RUNDIR),,$(CH4_RUNDIR))
$(foreach t,$(CH4_TESTS) brazilian,$(CH4_RUNDIR)/$(t).toml): $(CH4_RUNDIR)/calibration.json

$(CH4_FIGDIR)/README.md: $(CH4_RUNDIR)/calibration.json $(foreach r,$(CH4_RUNS),$(CH4_RUNDIR)/$(r).done) $(call figure_code,ch4)
	$(PY) -m experiments.ch4.figures $(SIZE) $(CH4_RUNDIR) $(CH4_FIGDIR)

.PRECIOUS: $(CH4_RUNDIR)/%.toml $(CH4_RUNDIR)/%.done
.PHONY: ch4
ch4: $(CH4_FIGDIR)/README.md

# Speed against error (not part of ch4: about 15 min at SIZE=small): the uniaxial test at
# time-step safety factors 0.1 to 1.4 with the energy ledger on.
.PHONY: ch4-timestep
ch4-timestep: $(CH4_RUNDIR)/genesis.done | build
	$(PY) -m experiments.ch4.timestep_study $(SIZE) $(CH4_RUNDIR) $(CH4_FIGDIR) --bpm "$(LAUNCH) $(abspath $(BPM))"

# Speed against error (not part of ch4): uniaxial E, nu and UCS at about 1,000, 2,000, 4,000 and 10,500
# balls, three seeds each, with the SIZE=small calibration; the 10,500-ball geneses are copied from the
# full-size chapter runs when those have them (else they cost about 45 CPU-minutes more).
.PHONY: ch4-resolution
ch4-resolution: runs/ch4/small/calibration.json | build
	$(PY) -m experiments.ch4.resolution runs/ch4/small/calibration.json runs/ch4/resolution figures/ch4/resolution \
	  --bpm "$(LAUNCH) $(abspath $(BPM))" --reuse runs/ch4/full runs/ch5/full

# Porosity reduction (thesis 4.4, Table 4.2 and Fig 4.2; part of ch4 only at SIZE=full, about an hour
# there, 20 min at SIZE=small): the genesis sample with balls inserted into its voids, and its 10 MPa
# triaxial test.
$(CH4_RUNDIR)/triaxial_10_reduced.done: $(CH4_RUNDIR)/genesis_reduced.done
$(CH4_RUNDIR)/triaxial_10_reduced.toml: $(CH4_RUNDIR)/calibration.json
$(CH4_RUNDIR)/uniaxial_half_rate.done: $(CH4_RUNDIR)/genesis.done
$(CH4_RUNDIR)/uniaxial_half_rate.toml: $(CH4_RUNDIR)/calibration.json
$(eval $(call study,ch4-quasistatic,$(CH4_FIGDIR)/README.md,$(CH4_RUNDIR)/uniaxial_half_rate.done))

$(eval $(call study,ch4-porosity,$(CH4_FIGDIR)/README.md,$(CH4_RUNDIR)/triaxial_10_reduced.done))

# Why the porosity reduction stops short of the thesis' (issue 22 part 3; not part of ch4): the genesis
# with step 4 in the variants of scenes.POROSITY_STUDY, each rejected insertion counted by its reason, and the
# 10 MPa triaxial test on the sample of scenes.POROSITY_LOWEST (with the chapter's floater rounds) beside
# Table 4.2's two tests; their table_4_2_insertion, table_4_2_lowest and figures join the README (at SIZE=small
# about 30 CPU-minutes for the variants and 20 for Table 4.2's runs; the lowest's genesis and test about 2 h at
# SIZE=full).
CH4_POROSITY_STUDY := $(foreach v,chapter thesis_target angle_30 uniform fill radius_2 radius_0.25,porosity_$(v))
CH4_POROSITY_LOWEST := genesis_reduced_angle_30 triaxial_10_reduced_angle_30
$(CH4_RUNDIR)/$(lastword $(CH4_POROSITY_LOWEST)).done: $(CH4_RUNDIR)/$(firstword $(CH4_POROSITY_LOWEST)).done
$(CH4_RUNDIR)/$(lastword $(CH4_POROSITY_LOWEST)).toml: $(CH4_RUNDIR)/calibration.json
$(eval $(call study,ch4-porosity-study,$(CH4_FIGDIR)/README.md,$(foreach t,$(CH4_POROSITY_STUDY) $(CH4_POROSITY) $(CH4_POROSITY_LOWEST),$(CH4_RUNDIR)/$(t).done)))

# What moves the Brazilian strength (issue 22 part 2; not part of ch4): the chapter's test on three packings
# in the variants of scenes.BRAZILIAN_STUDY (loading rate, ISRM jaws, disc size, how far past the peak), each test after its seed's
# disc geneses; table_4_brazilian_study and fig_4_brazilian_study join the README.
CH4_BRAZIL_SEEDS := 10000 10001 10002
CH4_BRAZIL_SCALES := 1 0.5 0.7 1.4
CH4_BRAZIL_VARIANTS := base rate_0.5 rate_0.25 jaws disc_0.5 disc_0.7 disc_1.4 post_peak_0.3
CH4_BRAZIL_DISCS := $(foreach s,$(CH4_BRAZIL_SEEDS),$(foreach c,$(CH4_BRAZIL_SCALES),genesis_brazil_$(c)_$(s)))
CH4_BRAZIL_TESTS := $(foreach s,$(CH4_BRAZIL_SEEDS),$(foreach v,$(CH4_BRAZIL_VARIANTS),brazil_$(v)_$(s)))
define CH4_BRAZIL_SEED_DEPS
$(foreach v,$(CH4_BRAZIL_VARIANTS),$(CH4_RUNDIR)/brazil_$(v)_$(1).done): $(foreach c,$(CH4_BRAZIL_SCALES),$(CH4_RUNDIR)/genesis_brazil_$(c)_$(1).done)
endef
$(foreach s,$(CH4_BRAZIL_SEEDS),$(eval $(call CH4_BRAZIL_SEED_DEPS,$(s))))
$(foreach t,$(CH4_BRAZIL_TESTS),$(CH4_RUNDIR)/$(t).toml): $(CH4_RUNDIR)/calibration.json
# the first packing's disc at scale 1 is the chapter's genesis_disc (the same scene but for its file names): copied
$(CH4_RUNDIR)/genesis_brazil_1_10000.done: $(CH4_RUNDIR)/genesis_brazil_1_10000.toml $(CH4_RUNDIR)/genesis_disc.done
	@$(PY) -m experiments.common.run --copy $(CH4_RUNDIR)/genesis_disc.toml --label "ch4 $(SIZE)" $(CH4_RUNDIR) genesis_brazil_1_10000
# beside it, the direct tension test of the chapter's cylinder (scenes.direct_tension): the strength a disc's centre
# would have to reach to split
$(CH4_RUNDIR)/tension.done: $(CH4_RUNDIR)/genesis.done
$(CH4_RUNDIR)/tension.toml: $(CH4_RUNDIR)/calibration.json
$(eval $(call study,ch4-brazilian-study,$(CH4_FIGDIR)/README.md,$(foreach t,$(CH4_BRAZIL_DISCS) $(CH4_BRAZIL_TESTS) tension,$(CH4_RUNDIR)/$(t).done)))

# Table 4.5 by every reading of eqs 2.21-2.22, with the radial strain of gauge balls as well as the
# cylinder's (issue 22): the triaxial tests again with a gauge group (not part of ch4: the same runs
# twice; about half an hour per core at SIZE=full).
CH4_MODULI := $(foreach s,10 20 30 50,triaxial_$(s)_gauge)
$(foreach t,$(CH4_MODULI),$(CH4_RUNDIR)/$(t).done): $(CH4_RUNDIR)/genesis.done
$(foreach t,$(CH4_MODULI),$(CH4_RUNDIR)/$(t).toml): $(CH4_RUNDIR)/calibration.json
$(eval $(call study,ch4-moduli,$(CH4_FIGDIR)/README.md,$(foreach t,$(CH4_MODULI),$(CH4_RUNDIR)/$(t).done)))

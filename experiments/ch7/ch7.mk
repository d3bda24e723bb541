# Chapter 7 (included by the top Makefile): section 7.1, P and S waves along the axis of the sample and the
# radiation of a single-particle dislocation, each with free faces and with a quiet boundary, and the
# reference runs (the source's ball held still) subtracted from them; seismograms of chapter 5's triaxial test and chapter 6's H1; tables and figures in figures/ch7/$(SIZE). Runs live in
# runs/ch7/$(SIZE); each is done when its .done stamp holds its scene data's digest (run_scene). The run
# list is experiments/ch7/scenes.py's (wave_names, sweep_names).
CH7_RUNDIR := runs/ch7/$(SIZE)
CH7_FIGDIR := figures/ch7/$(SIZE)
CH7_WAVES := $(foreach k,p s radiation,$(foreach b,free quiet,$(k)_$(b) $(k)_$(b)_reference))
# Speed against wavelength: the wavelengths in mean ball diameters (scenes.py's SIZES[SIZE]["sweep"]).
CH7_SWEEP_RATIOS := $(if $(filter full,$(SIZE)),5 10 20 30,4 6 8)
CH7_WAVES += $(foreach k,p s,$(foreach x,$(CH7_SWEEP_RATIOS),sweep_$(k)_$(x) sweep_$(k)_$(x)_reference))
# The medium the waves cross: at small chapter 4's sample and its calibration, at full HRS1 and its uniaxial test.
ifeq ($(SIZE),full)
CH7_MEDIUM := $(CH7_RUNDIR)/uniaxial_hrs1.done
CH7_RUNS := genesis_hrs1 uniaxial_hrs1 $(CH7_WAVES)
$(CH7_RUNDIR)/uniaxial_hrs1.done: $(CH7_RUNDIR)/genesis_hrs1.done
$(CH7_RUNDIR)/uniaxial_hrs1.toml $(CH7_RUNDIR)/genesis_hrs1.toml: runs/ch4/full/calibration.json
else
CH7_MEDIUM := runs/ch4/small/calibration.json
CH7_RUNS := $(CH7_WAVES)
endif

# Seismograms of chapter 5's triaxial test S7, as chapter 5 loads it and with slowing platens.
CH7_TRIAXIAL := triaxial triaxial_slowed
CH7_RUNS += $(CH7_TRIAXIAL)
$(foreach r,$(CH7_TRIAXIAL),$(CH7_RUNDIR)/$(r).toml): runs/ch5/$(SIZE)/s52_S7.done
# Chapter 6's H1 with the same array (scenes.py's H1_RUN).
CH7_RUNS += triaxial_h1
$(CH7_RUNDIR)/triaxial_h1.toml: runs/ch6/$(SIZE)/triaxial_H1.done

CH7_CODE := experiments/ch7/scenes.py experiments/ch6/scenes.py experiments/ch5/scenes.py experiments/ch4/scenes.py experiments/common/scene.py
$(CH7_RUNDIR)/%.toml: $(CH7_CODE) | deps
	@mkdir -p $(CH7_RUNDIR)
	@$(PY) -m experiments.ch7.scenes $(SIZE) $(CH7_RUNDIR) $*

$(CH7_RUNDIR)/%.done: $(CH7_RUNDIR)/%.toml | build
	$(call run_scene,ch7,$(CH7_RUNDIR),$*)

$(foreach r,$(CH7_WAVES),$(CH7_RUNDIR)/$(r).toml): $(CH7_MEDIUM) runs/ch4/$(SIZE)/calibration.json

$(CH7_FIGDIR)/README.md: $(foreach r,$(CH7_RUNS),$(CH7_RUNDIR)/$(r).done) $(call figure_code,ch7)
	$(PY) -m experiments.ch7.figures $(SIZE) $(CH7_RUNDIR) $(CH7_FIGDIR)

.PRECIOUS: $(CH7_RUNDIR)/%.toml $(CH7_RUNDIR)/%.done
.PHONY: ch7
ch7: $(CH7_FIGDIR)/README.md

# Chapter 4 (included by the top Makefile): genesis, uniaxial, triaxial and Brazilian tests,
# porosity sweep; tables and figures in figures/ch4/$(SIZE). Runs live in runs/ch4/$(SIZE); each
# is done when its .done stamp exists, and an interrupted run resumes from its checkpoint.
CH4_RUNDIR := runs/ch4/$(SIZE)
CH4_FIGDIR := figures/ch4/$(SIZE)
CH4_SWEEP := $(foreach r,2.8 5 10 15,genesis_ratio_$(r))
CH4_TESTS := uniaxial $(foreach s,10 20 30 50,triaxial_$(s))
CH4_RUNS := genesis genesis_disc $(CH4_SWEEP) $(CH4_TESTS) brazilian

# Scene files: rewritten only when their text changes, so finished runs are kept.
$(CH4_RUNDIR)/%.toml: experiments/ch4/scenes.py | deps
	@$(PY) experiments/ch4/scenes.py $(SIZE) $(CH4_RUNDIR)

$(CH4_RUNDIR)/%.done: $(CH4_RUNDIR)/%.toml | build
	@echo "ch4 $(SIZE): running $* (log: $(CH4_RUNDIR)/$*.log)"
	@cd $(CH4_RUNDIR) && $(LAUNCH) $(abspath $(BPM)) run $*.toml > $*.log 2>&1 || { tail -n 5 $*.log; exit 1; }
	@touch $@

$(foreach t,$(CH4_TESTS),$(CH4_RUNDIR)/$(t).done): $(CH4_RUNDIR)/genesis.done
$(CH4_RUNDIR)/brazilian.done: $(CH4_RUNDIR)/genesis_disc.done

$(CH4_FIGDIR)/README.md: $(foreach r,$(CH4_RUNS),$(CH4_RUNDIR)/$(r).done) experiments/ch4/figures.py
	$(PY) experiments/ch4/figures.py $(SIZE) $(CH4_RUNDIR) $(CH4_FIGDIR)

.PRECIOUS: $(CH4_RUNDIR)/%.toml $(CH4_RUNDIR)/%.done
.PHONY: ch4
ch4: $(CH4_FIGDIR)/README.md

# Speed against error (not part of ch4: about 15 min at SIZE=small): the uniaxial test at
# time-step safety factors 0.1 to 1.0 with the energy ledger on.
.PHONY: ch4-timestep
ch4-timestep: $(CH4_RUNDIR)/genesis.done | build
	$(PY) experiments/ch4/timestep_study.py $(SIZE) $(CH4_RUNDIR) $(CH4_FIGDIR) --bpm $(abspath $(BPM))

"""bpm_analysis: post-processing for bonded-particle-model rock-mechanics runs.

`Run(path)` opens one run file: its scene, status, histories, cracks and events (pandas), snapshots
and receivers (obspy); bpm_analysis.run.

Modules
-------
run         the Run class.
scene       scenes as dicts: load, override, write as TOML, check and run with the solver.
paraview    a run file's snapshots, cracks and events as ParaView files (.vtu, .pvd).
source      moment-tensor source parameters (M0, Mw, energy, decomposition, Hudson k-T).
statistics  event statistics (Gutenberg-Richter b, completeness, correlation dimension,
            energy-magnitude fit).
mohr        continuum rock-mechanics helpers (stress on a plane, Mohr-Coulomb fit,
            Brazilian test, sliding-crack compliance, wave speeds).
plots       matplotlib figures (Hudson plot, frequency-magnitude, event locations,
            events and stress against time).
lab         laboratory-test measurements (stress-strain curves, E, nu, peak, crack initiation).
runs        run bookkeeping (a finished run, the same run) and run metadata (provenance,
            wall time, genesis attributes, loading start).
tables      tables written as CSV and Markdown, with relative differences.
moment_tensor  far-field P moment-tensor inversion, ISO/DC/CLVD split, Kagan angle.
seismo      receivers and acoustic-emission events as obspy objects and MiniSEED, StationXML,
            QuakeML and ASDF files; arrival pickers and wave-speed fits.

All quantities are SI (m, s, Pa, N, N*m, J) unless a docstring says otherwise; see
docs/physics.md sections 11, 14 and 15 for the formulas.
"""

# Imported when first used (PEP 562), so that a script that needs one module does not pay for scipy and
# pandas at start-up: every run of the chapters' Makefiles starts Python twice. plots (matplotlib) is not
# offered here; use `from bpm_analysis import plots`.
import importlib

__all__ = ["Run", "mohr", "source", "statistics"]
__version__ = "0.1.0"


def __getattr__(name):
    if name == "Run":
        return importlib.import_module(".run", __name__).Run
    if name in ("mohr", "source", "statistics"):
        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

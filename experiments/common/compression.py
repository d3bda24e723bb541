"""A compression test read from its run file: the stress-strain curve, where axial loading starts
(from the scene text the file holds) and the test's analysis."""
import numpy as np
from bpm_analysis import lab, runs


class Compression:
    """Uniaxial (gauge balls) or triaxial (servo cylinder named "cylinder") test."""

    def __init__(self, path, specimen_radius, radial="cylinder"):
        """`radial`: where a triaxial test's radial strain comes from, "cylinder" (its wall) or "gauge" (its gauge
        balls, where the scene has them); a uniaxial test's always from its gauge balls."""
        self.path = path
        scene = runs.run_info(path).scene
        if any(w.get("name") == "cylinder" for w in scene.get("walls", [])):
            gauge = "gauge" if radial == "gauge" else None
            self.curve = lab.read_curve(path, cylinder="cylinder", gauge=gauge, specimen_radius=specimen_radius)
        else:
            self.curve = lab.read_curve(path, gauge="gauge", specimen_radius=specimen_radius)
        c = self.curve
        self.i0 = int(np.searchsorted(c.step, runs.loading_start_step(scene)))
        self.loaded = self.i0 < len(c.step) - 1  # False: the stop rule ended it while confining
        if self.loaded:
            self.res = lab.analyse(c, start=self.i0)
        else:  # no loading branch: the peak axial stress of the run, no moduli
            self.i0, ipk = 0, int(np.argmax(c.axial_stress))
            self.res = lab.LabResult(float(c.axial_stress[ipk]), float(c.axial_strain[ipk]), np.nan, np.nan, np.nan,
                                     int(c.cracks[ipk]), float(np.mean(c.confinement[:ipk + 1])))

    @property
    def strain(self):  # axial strain from the start of axial loading
        return self.curve.axial_strain[self.i0:] - self.curve.axial_strain[self.i0]

    @property
    def stress(self):
        return self.curve.axial_stress[self.i0:]

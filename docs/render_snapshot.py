"""The picture in docs/output.md: a run's last snapshot rendered off screen from the ParaView files that
`python -m bpm_analysis.paraview RUN.h5` writes, as ParaView's Glyph filter would show it.

    pip install pyvista           # not a project dependency: only this picture needs it
    python docs/render_snapshot.py examples/uniaxial_paraview docs/images/uniaxial.png
"""
import sys
from pathlib import Path

import numpy as np
import pyvista as pv


def main(folder, png):
    folder = Path(folder)
    last = sorted(folder.glob("snapshot_*.vtu"))[-1]
    balls = pv.read(last)
    balls["speed [m/s]"] = np.linalg.norm(balls.point_data["velocity"], axis=1)
    balls.point_data["diameter"] = 2.0 * balls.point_data["radius"]
    spheres = balls.glyph(scale="diameter", geom=pv.Sphere(radius=0.5, theta_resolution=16, phi_resolution=16), orient=False)
    p = pv.Plotter(off_screen=True, window_size=(1000, 760), shape=(1, 2))
    p.subplot(0, 0)
    p.add_text(f"balls by speed, {last.stem}", font_size=10)
    p.add_mesh(spheres, scalars="speed [m/s]", cmap="viridis",
               scalar_bar_args={"vertical": True, "position_x": 0.1, "position_y": 0.25, "height": 0.5})
    p.view_xz()
    p.subplot(0, 1)
    p.add_text("cracks (vermillion: tension, blue: shear)", font_size=10)
    p.add_mesh(spheres, color="lightgrey", opacity=0.15)
    cracks = folder / "cracks.vtu"
    if cracks.exists():
        c = pv.read(cracks)
        p.add_mesh(c, scalars=np.ravel(c.point_data["mode"]).astype(float), cmap=["#D55E00", "#0072B2"],
                   point_size=9, render_points_as_spheres=True, show_scalar_bar=False)
    p.view_xz()
    p.link_views()
    p.camera.zoom(1.45)
    p.screenshot(png)
    print(f"{png}: {last.name}")


if __name__ == "__main__":
    main(*sys.argv[1:3])

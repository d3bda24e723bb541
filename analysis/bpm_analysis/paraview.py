"""A run file as ParaView files: every snapshot as a binary VTK XML unstructured grid (`.vtu`),
a `.pvd` collection that carries each snapshot's simulated time, and the cracks and events as
point sets of their own.

    python -m bpm_analysis.paraview RUN.h5 [--out FOLDER]

writes FOLDER (default RUN_paraview/) with `snapshot_NNNNNN.vtu`, `RUN.pvd`, `cracks.vtu` and
`events.vtu` (the last two when the run has any). In a snapshot, balls are vertices and parallel
bonds are lines between their centres:

* point data: `radius` [m], `velocity` [m/s], `spin` [rad/s], `force` [N], `group` (bit mask of
  /groups), `fixed` (1 for velocity-controlled balls);
* cell data: `kind` (0 ball, 1 bond), `bond_intact` (1, 0 broken, -1 for a ball), `bond_normal_force`
  [N, compression positive; 0 for a ball].

Cracks: `time` [s], `step`, `mode` (0 tension, 1 shear), `normal`, `radius` [m], `energy` [J],
`sigma`, `tau` [Pa]. Events: `t_start`, `t_end` [s], `M0` [N m], `Mw`, `cracks`, `tension`,
`shear`, `tensor` (the moment tensor as 9 components, row by row, for ParaView's tensor glyph).
In ParaView: open the `.pvd`, then Glyph (sphere, scale array `radius`, factor 2).
"""
from __future__ import annotations

import argparse
import base64
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import h5py
import numpy as np

VTK_VERTEX, VTK_LINE = 1, 3
_TYPES = {np.dtype("float64"): "Float64", np.dtype("float32"): "Float32", np.dtype("int64"): "Int64",
          np.dtype("int32"): "Int32", np.dtype("uint32"): "UInt32", np.dtype("int8"): "Int8",
          np.dtype("uint8"): "UInt8"}


def _data_array(name: str, values) -> str:
    """One DataArray, inline binary: base64 of a UInt64 byte count and the little-endian values."""
    a = np.ascontiguousarray(values)
    if a.dtype.byteorder == ">":
        a = a.astype(a.dtype.newbyteorder("<"))
    if a.dtype not in _TYPES:
        raise TypeError(f"{name}: no VTK type for {a.dtype}")
    comps = 1 if a.ndim == 1 else a.shape[1]
    raw = a.tobytes()
    payload = base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")
    return (f'<DataArray type="{_TYPES[a.dtype]}" Name={quoteattr(name)} NumberOfComponents="{comps}" '
            f'format="binary">{payload}</DataArray>\n')


def write_vtu(path, points, vertices, lines=None, point_data=None, cell_data=None) -> None:
    """An unstructured grid: `points` (n x 3); cells: a vertex on each point index of `vertices`, then a
    line for each row of `lines` (m x 2 point indices); dicts of point and cell arrays (cells in that order)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    vertices = np.asarray(vertices, dtype=np.int64).reshape(-1)
    lines = np.zeros((0, 2), np.int64) if lines is None else np.asarray(lines, dtype=np.int64).reshape(-1, 2)
    nv, nl = len(vertices), len(lines)
    connectivity = np.concatenate([vertices, lines.reshape(-1)])
    offsets = np.concatenate([np.arange(1, nv + 1), nv + 2 * np.arange(1, nl + 1)]).astype(np.int64)
    types = np.concatenate([np.full(nv, VTK_VERTEX, np.uint8), np.full(nl, VTK_LINE, np.uint8)])
    parts = ['<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
             'header_type="UInt64">\n<UnstructuredGrid>\n',
             f'<Piece NumberOfPoints="{len(points)}" NumberOfCells="{nv + nl}">\n',
             "<Points>\n", _data_array("Points", points), "</Points>\n",
             "<Cells>\n", _data_array("connectivity", connectivity), _data_array("offsets", offsets),
             _data_array("types", types), "</Cells>\n"]
    for tag, data in (("PointData", point_data), ("CellData", cell_data)):
        parts.append(f"<{tag}>\n")
        parts.extend(_data_array(k, v) for k, v in (data or {}).items())
        parts.append(f"</{tag}>\n")
    parts.append("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")
    Path(path).write_text("".join(parts))


def _points_only(path, points, data) -> None:
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    write_vtu(path, points, np.arange(len(points)), point_data=data)


def _snapshot(path, snap) -> None:
    x = snap["position"][:]
    n = len(x)
    pairs = snap["bonds/balls"][:] if "bonds" in snap else np.zeros((0, 2), np.int64)
    nb = len(pairs)
    pdata = {"radius": snap["radius"][:]}
    for key in ("velocity", "spin", "force"):
        if key in snap:
            pdata[key] = snap[key][:]
    pdata["group"] = snap["group"][:].astype(np.uint32)
    pdata["fixed"] = snap["fixed"][:].astype(np.uint8)
    intact = snap["bonds/intact"][:].astype(np.int8) if nb else np.zeros(0, np.int8)
    force = snap["bonds/normal_force"][:] if nb and "normal_force" in snap["bonds"] else np.zeros(nb)
    cdata = {"kind": np.concatenate([np.zeros(n, np.uint8), np.ones(nb, np.uint8)]),
             "bond_intact": np.concatenate([np.full(n, -1, np.int8), intact]),
             "bond_normal_force": np.concatenate([np.zeros(n), np.asarray(force, np.float64)])}
    write_vtu(path, x, np.arange(n), pairs, pdata, cdata)


def _tensor9(t6):
    """Moment tensors stored as xx, yy, zz, xy, xz, yz -> 9 components, row by row."""
    xx, yy, zz, xy, xz, yz = (t6[:, k] for k in range(6))
    return np.stack([xx, xy, xz, xy, yy, yz, xz, yz, zz], axis=1)


def convert(run, out=None) -> list[Path]:
    """Write the ParaView files of run file `run` into `out` (default RUN_paraview/); returns their paths."""
    run = Path(run)
    out = Path(out) if out else run.with_name(run.stem + "_paraview")
    written = []
    with h5py.File(run, "r") as f:
        snaps = sorted(f["snapshots"].keys()) if "snapshots" in f else []
        if not snaps and "cracks" not in f:
            raise ValueError(f"{run}: no snapshots or cracks to convert (set output.snapshot_interval or end_snapshots)")
        out.mkdir(parents=True, exist_ok=True)
        entries = []
        for name in snaps:
            snap = f["snapshots"][name]
            p = out / f"snapshot_{name}.vtu"
            _snapshot(p, snap)
            written.append(p)
            entries.append((float(snap.attrs["time"]), p.name))
        if snaps:
            pvd = out / f"{run.stem}.pvd"
            rows = "".join(f'<DataSet timestep="{t:.17g}" group="" part="0" file={quoteattr(fn)}/>\n' for t, fn in entries)
            pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                           f"<Collection>\n{rows}</Collection>\n</VTKFile>\n")
            written.append(pvd)
        if "cracks/position" in f and len(f["cracks/position"]) > 0:  # (output.crack_columns may leave it out)
            c = f["cracks"]
            data = {k: c[k][:] for k in ("time", "step", "normal", "radius", "energy", "sigma", "tau") if k in c}
            if "mode" in c:
                data["mode"] = c["mode"][:].astype(np.int8)
            p = out / "cracks.vtu"
            _points_only(p, c["position"][:], data)
            written.append(p)
        if "events" in f and len(f["events/M0"]) > 0:
            e = f["events"]
            data = {k: e[k][:] for k in ("t_start", "t_end", "M0", "Mw", "cracks", "tension", "shear") if k in e}
            data["tensor"] = _tensor9(e["tensor"][:])
            p = out / "events.vtu"
            _points_only(p, e["location"][:], data)
            written.append(p)
    return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bpm_analysis.paraview", description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="a bpm run file (HDF5)")
    ap.add_argument("--out", help="folder for the ParaView files (default: RUN_paraview beside the run)")
    args = ap.parse_args(argv)
    try:
        files = convert(args.run, args.out)
    except (OSError, KeyError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"{len(files)} files in {files[0].parent}" if files else "nothing written")
    return 0


if __name__ == "__main__":
    sys.exit(main())

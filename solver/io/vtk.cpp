// SPDX-License-Identifier: MIT
#include "io/vtk.hpp"

#include <fstream>

#include "core/text.hpp"

namespace bpm {

void write_vtk(const std::string& path, const Simulation& sim) {
  std::ofstream o(path);
  if (!o) throw InputError("output error: cannot create " + quote(path));
  o.precision(9);
  const Balls& b = sim.balls;
  const std::size_t n = b.size(), nb = sim.bonds.size();
  o << "# vtk DataFile Version 3.0\nbpm step " << sim.step << " time " << sim.time << "\nASCII\nDATASET POLYDATA\n";
  o << "POINTS " << n << " double\n";
  for (const Vec3& x : b.x) o << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  o << "VERTICES " << n << ' ' << 2 * n << '\n';
  for (std::size_t i = 0; i < n; ++i) o << "1 " << i << '\n';
  o << "LINES " << nb << ' ' << 3 * nb << '\n';
  for (const ParallelBond& pb : sim.bonds) o << "2 " << pb.a << ' ' << pb.b << '\n';
  o << "POINT_DATA " << n << "\nSCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (double r : b.R) o << r << '\n';
  o << "SCALARS group int 1\nLOOKUP_TABLE default\n";
  for (std::uint32_t g : b.groups) o << g << '\n';
  o << "VECTORS velocity double\n";
  for (const Vec3& v : b.v) o << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  o << "CELL_DATA " << n + nb << "\nSCALARS bond_intact int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o << "-1\n";  // vertices are balls, not bonds
  for (const ParallelBond& pb : sim.bonds) o << static_cast<int>(pb.intact) << '\n';
  if (!o) throw std::runtime_error("output error: writing " + quote(path) + " failed");
}

}  // namespace bpm

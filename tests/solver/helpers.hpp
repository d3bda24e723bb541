// SPDX-License-Identifier: MIT
// Small builders shared by the solver tests.
#pragma once
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "driver/build.hpp"
#include "io/hdf5_file.hpp"
#include "io/scene.hpp"
#include "sim/simulation.hpp"

namespace bpm::test {

/// Thesis Table 4.3 micro-parameters (physics.md section 3), every bond at the mean strengths.
inline void thesis_material(Simulation& s, double damping = 0.0) {
  s.contact = kTable43Contact;
  s.bond = kTable43Bond;
  s.bond.sigma_c_sd = s.bond.tau_c_sd = 0.0;
  s.damping = damping;
}

/// Append a ball; returns its index.
inline Index add_ball(Simulation& s, const Vec3& x, double R, bool fixed = false) {
  const std::size_t i = s.balls.size();
  s.balls.resize(i + 1);
  s.balls.x[i] = x;
  s.balls.density[i] = s.contact.density;
  s.balls.set_radius(i, R, s.contact.Ec, s.contact.kn_ks);
  s.balls.mu[i] = s.contact.mu;
  s.balls.fixed[i] = fixed;
  return static_cast<Index>(i);
}

/// Switch on the energy ledger's joint zone as a slab `thickness` thick about the plane (point, normal).
inline void slab_zone(Simulation& s, const Vec3& point, const Vec3& normal, double thickness) {
  s.energy.zone.on = true;
  s.energy.zone.region.kind = PairRegion::Kind::Slab;
  s.energy.zone.region.point = point, s.energy.zone.region.normal = normal;
  s.energy.zone.region.thickness = thickness;
}

/// Total strain energy of linear contacts and parallel bonds (physics.md section 12) [J].
inline double strain_energy(const Simulation& s) {
  double e = 0.0;
  for (const Pair& p : s.pairs) {
    const double d = (s.balls.x[p.b] - s.balls.x[p.a]).norm();
    const double Un = s.balls.R[p.a] + s.balls.R[p.b] - d;
    if (Un > 0.0) {
      const double Kn = s.balls.kn[p.a] * s.balls.kn[p.b] / (s.balls.kn[p.a] + s.balls.kn[p.b]);
      const double Ks = s.balls.ks[p.a] * s.balls.ks[p.b] / (s.balls.ks[p.a] + s.balls.ks[p.b]);
      e += 0.5 * Kn * Un * Un + 0.5 * p.Fs.squaredNorm() / Ks;
    }
    if (p.bond >= 0 && s.bonds[p.bond].intact) e += s.bonds[p.bond].strain_energy();
  }
  return e;
}

/// Whole text of a file.
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Replace every {key} of a template.
inline std::string fill(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [k, v] : values)
    for (std::size_t p; (p = text.find("{" + k + "}")) != std::string::npos;) text.replace(p, k.size() + 2, v);
  return text;
}

/// Two touching balls of Table 4.3 sandstone (ids 0 below, 1 above z = 0), bonded unless without_bonds,
/// with `extra` (joints, monitors) after [output].
inline std::string two_ball_scene(const std::string& extra, bool without_bonds = false) {
  std::string text = R"(
[run]
seed = 3
steps = 10
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.7
[balls]
source = "list"
[[balls.list]]
x = [0.0, 0.0, -2.5e-4]
radius = 2.5e-4
[[balls.list]]
x = [0.0, 0.0, 2.5e-4]
radius = 2.5e-4
[output]
file = "OUT"
progress = false
)";
  if (!without_bonds)
    text += "[material.parallel_bond]\nlambda = 1.0\nEc = 38.9e9\nkn_ks = 1.9\nsigma_c_mean = 156e6\ntau_c_mean = 156e6\n"
            "[bonds]\ninstall = \"touching\"\n";
  return text + extra;
}
/// The test block of tests/scenes/block.toml.in: a bonded packing (radii rmin..rmax) in six
/// walls with the top platen moving down at platen_speed; `output` goes into [output].
inline std::string block_scene(const std::string& out, double rmin, double rmax, double damping, std::int64_t steps,
                               const std::string& output = "", double platen_speed = 0.05) {
  const std::string dir = std::string(BPM_TEST_DIR) + "/scenes/";
  auto num = [](double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  const std::string balls = fill(read_text(dir + "block_packing.toml.in"), {{"rmin", num(rmin)}, {"rmax", num(rmax)}});
  std::string text = fill(read_text(dir + "block.toml.in"), {{"steps", std::to_string(steps)}, {"damping", num(damping)},
                                                               {"balls", balls}, {"out", out}, {"output", "progress = false\n" + output}});
  const std::string v = "velocity = [0.0, 0.0, -0.05]";
  return text.replace(text.find(v), v.size(), "velocity = [0.0, 0.0, " + num(-platen_speed) + "]");
}

/// A numeric attribute of an object of an HDF5 file, as a double.
inline double read_attribute(const std::string& file, const std::string& object, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file);
  double v = 0.0;
  const herr_t e = H5Aread(H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5T_NATIVE_DOUBLE, &v);
  H5Fclose(f);
  if (e < 0) throw std::runtime_error("no attribute " + object + "/" + name + " in " + file);
  return v;
}

/// Every value of a dataset of an HDF5 file, as doubles.
inline std::vector<double> read_dataset(const std::string& file, const std::string& name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d < 0) {
    H5Fclose(f);
    throw std::runtime_error("no dataset " + name + " in " + file);
  }
  const hid_t sp = H5Dget_space(d);
  std::vector<double> out(H5Sget_simple_extent_npoints(sp));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(sp), H5Dclose(d), H5Fclose(f);
  return out;
}

/// Path of a scratch file under the build tree.
inline std::string scratch(const std::string& name) { return std::string(BPM_SCRATCH_DIR) + "/" + name; }

}  // namespace bpm::test

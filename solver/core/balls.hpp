// SPDX-License-Identifier: MIT
// Ball store (structure of arrays). Mass and inertia of a solid sphere (physics.md section 0).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace bpm {

struct Balls {
  std::vector<Vec3> x;   ///< centre [m]
  std::vector<Vec3> v;   ///< velocity at t - dt/2 [m/s]
  std::vector<Vec3> w;   ///< angular velocity at t - dt/2 [rad/s]
  std::vector<Vec3> f;   ///< net force at t [N]
  std::vector<Vec3> m;   ///< net moment at t [N m]
  std::vector<double> R;        ///< radius [m]
  std::vector<double> density;  ///< grain density [kg/m^3]
  std::vector<double> mass;     ///< 4/3 pi rho R^3 [kg]
  std::vector<double> inertia;  ///< 2/5 m R^2 [kg m^2]
  std::vector<double> kn;       ///< ball normal stiffness 4 R E_c [N/m]
  std::vector<double> ks;       ///< ball shear stiffness kn/(kn/ks) [N/m]
  std::vector<double> mu;       ///< friction coefficient [-]
  std::vector<std::uint8_t> fixed;   ///< 1: velocity prescribed (not integrated from forces, not damped)
  std::vector<std::uint32_t> groups; ///< bit mask of named groups (Simulation::group_names)

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    w.resize(n, Vec3::Zero());
    f.resize(n, Vec3::Zero());
    m.resize(n, Vec3::Zero());
    R.resize(n, 0.0);
    density.resize(n, 0.0);
    mass.resize(n, 0.0);
    inertia.resize(n, 0.0);
    kn.resize(n, 0.0);
    ks.resize(n, 0.0);
    mu.resize(n, 0.0);
    fixed.resize(n, 0);
    groups.resize(n, 0);
  }

  /// Set radius and the quantities derived from it (mass, inertia, stiffness) for ball i.
  void set_radius(std::size_t i, double radius, double Ec, double kn_ks) {
    R[i] = radius;
    mass[i] = 4.0 / 3.0 * M_PI * density[i] * radius * radius * radius;
    inertia[i] = 0.4 * mass[i] * radius * radius;
    kn[i] = 4.0 * radius * Ec;  // thesis eq 3.12
    ks[i] = kn[i] / kn_ks;
  }

  /// Permute every array by order (new index k holds old ball order[k]).
  void permute(const std::vector<Index>& order);
};

}  // namespace bpm

// SPDX-License-Identifier: MIT
// Compact initial assembly (Potyondy & Cundall 2004 step 1; thesis 4.2; physics.md section 8):
// balls with radii uniform in [R_min, R_max], placed at random inside a region at reduced size,
// then grown by radius multipliers (thesis eq 4.2) to the target porosity and cycled,
// frictionless and damped, inside the scene's walls until the unbalanced-force ratio is small.
#pragma once
#include <string>

#include "core/rng.hpp"
#include "sim/simulation.hpp"

namespace bpm {

struct Region {
  enum class Kind { Box, Cylinder } kind = Kind::Box;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< box corners [m]
  Vec3 centre = Vec3::Zero();                 ///< cylinder: centre of its mid-plane; axis along z [m]
  double radius = 0.0, height = 0.0;          ///< cylinder [m]

  double volume() const {
    return kind == Kind::Box ? (hi - lo).prod() : M_PI * radius * radius * height;
  }
  bool contains(const Vec3& x, double margin = 0.0) const;
  Vec3 random_point(Rng& rng, double margin) const;
};

struct PackingSpec {
  Region region;
  double rmin = 0.0, rmax = 0.0;   ///< radius range [m]
  double porosity = 0.0;           ///< target porosity n [-]
  std::int64_t count = 0;          ///< number of balls; 0: from the porosity (corrected eq 4.1)
  std::uint64_t seed = 1;          ///< packing stream
  int stages = 8;                  ///< radius-growth stages
  std::int64_t steps_per_stage = 400;
  double tolerance = 1e-3;         ///< equilibrium: mean unbalanced / mean contact force
  std::int64_t max_settle_steps = 20000;
};

/// Number of balls of a uniform radius distribution filling volume V at porosity n:
/// N = V (1 - n) / (4/3 pi E[R^3]), E[R^3] = (Rmax^4 - Rmin^4) / (4 (Rmax - Rmin)) (physics.md 8).
std::int64_t ball_count_for_porosity(double volume, double porosity, double rmin, double rmax);

/// Fill sim.balls (which must be empty) and cycle them to equilibrium inside sim.walls.
/// Returns the porosity reached (ball volume over region volume, overlaps ignored).
double pack_balls(Simulation& sim, const PackingSpec& spec, bool progress);

/// Reorder balls along a Morton (Z-order) curve for memory locality; returns the permutation.
std::vector<Index> spatial_sort(Balls& balls);

}  // namespace bpm

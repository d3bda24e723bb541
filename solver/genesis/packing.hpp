// SPDX-License-Identifier: MIT
// Material genesis (Potyondy & Cundall 2004 steps 1-3; thesis 4.2; physics.md section 8), all
// frictionless, damped (alpha 0.7) and inside the scene's walls held still:
//  1. compact initial assembly: balls with radii uniform in [R_min, R_max] placed at random
//     without overlap at half size, grown every step to the target porosity (thesis eq 4.2) and
//     cycled until the unbalanced-force ratio is small;
//  2. isotropic stress: all radii scaled by the one-step linear estimate of physics.md 8 until
//     the mean stress of the contacts is within a tolerance of sigma_0;
//  3. floaters (balls with fewer than 3 contacts) grown to touch their third-nearest neighbour,
//     then step 2 again, so the stress stays at sigma_0.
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
  double sigma0 = 0.0;             ///< isotropic stress to install [Pa]; 0: skip steps 2-3
  double stress_tolerance = 0.01;  ///< |sigma_m - sigma0| <= tolerance sigma0
  int floater_contacts = 3;        ///< floater: fewer contacts than this (0: skip step 3)
  int max_iterations = 40;         ///< radius-scaling iterations (step 2) and floater rounds (step 3)
  std::int64_t cycle_steps = 500;  ///< cycles after each radius change
};

/// What genesis reached, for the sample's provenance and chapter 4 tables.
struct PackingReport {
  std::int64_t balls = 0;
  double porosity_packed = 0.0;   ///< after step 1
  double porosity = 0.0;          ///< final
  double mean_stress = 0.0;       ///< final sigma_m [Pa]
  int stress_iterations = 0;
  std::int64_t floaters_initial = 0, floaters_final = 0;
  double unbalanced_ratio = 0.0;
};

/// Number of balls of a uniform radius distribution filling volume V at porosity n:
/// N = V (1 - n) / (4/3 pi E[R^3]), E[R^3] = (Rmax^4 - Rmin^4) / (4 (Rmax - Rmin)) (physics.md 8).
std::int64_t ball_count_for_porosity(double volume, double porosity, double rmin, double rmax);

/// Fill sim.balls (which must be empty) by genesis steps 1-3 inside sim.walls. Porosities are
/// one minus ball volume over region volume (overlaps ignored).
PackingReport pack_balls(Simulation& sim, const PackingSpec& spec, bool progress);

/// Mean stress sigma_m = tr(sigma)/3 of the ball-ball contacts in a volume, from the average
/// stress sigma_ij = (1/V) sum_c (l_i F_j + l_j F_i)/2, compression positive [Pa].
double mean_contact_stress(const Simulation& sim, double volume);

/// Balls with fewer than `min_contacts` contacts (ball-ball and ball-wall).
std::vector<Index> floaters(const Simulation& sim, int min_contacts);

/// Reorder balls along a Morton (Z-order) curve for memory locality; returns the permutation.
std::vector<Index> spatial_sort(Balls& balls);

}  // namespace bpm

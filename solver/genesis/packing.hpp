// SPDX-License-Identifier: MIT
// Material genesis (Potyondy & Cundall 2004 steps 1-3; thesis 4.2; physics.md section 8), all
// frictionless, damped (alpha 0.7) and inside the scene's walls held still:
//  1. compact initial assembly: balls with radii uniform in [R_min, R_max] placed at random
//     without overlap at half size, grown every step to the target porosity (thesis eq 4.2) and
//     cycled until the unbalanced-force ratio is small;
//  2. isotropic stress: all radii scaled by the one-step linear estimate of physics.md 8 until
//     the mean stress of the contacts is within a tolerance of sigma_0;
//  3. floaters (balls with fewer than 3 contacts) grown to touch their third-nearest neighbour,
//     then step 2 again, so the stress stays at sigma_0;
//  4. optional: the thesis' porosity reduction (thesis 4.4, Table 4.2, Fig 4.2): balls inserted
//     into the voids (insert_balls below), step 3 again, the floaters still left grown with every
//     other ball locked (their radii reduced where their contacts grow too strong), then all
//     released and step 2 again. The floaters that remain are reported, not removed.
#pragma once
#include <functional>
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

/// Genesis step 4 (thesis 4.4): porosity reduction by inserting balls into the voids.
struct PorosityReduction {
  bool on = false;
  double target_porosity = 0.0;     ///< stop inserting at this porosity [-]; 0: no porosity target
  std::int64_t count = 0;           ///< stop after this many insertions; 0: no limit
  double angle = M_PI / 3.0;        ///< a direction is open when farther than this from every contact vector [rad]
  double r_min = 0.0, r_max = 0.0;  ///< an insertion is accepted when its radius lies in [r_min, r_max] [m]
  std::int64_t max_attempts = 1'000'000;  ///< stop after this many attempts
  bool fill_large = false;          ///< a void that takes more than r_max: rejected (false) or given a ball of r_max
  bool uniform_directions = false;  ///< directions uniform on the sphere instead of thesis eq 4.3's
  int max_iterations = 0;  ///< floater rounds of step 4 (free, then locked), and its radius-servo budget; 0: the packing's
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
  bool servo_every_check = false;  ///< step 2 scales the radii at every check, not only outside the tolerance
  int floater_contacts = 3;        ///< floater: fewer contacts than this (0: skip step 3)
  int max_iterations = 40;         ///< radius-scaling iterations (step 2) and floater rounds (step 3)
  std::int64_t cycle_steps = 500;  ///< cycles after each radius change
  PorosityReduction reduction;     ///< step 4 (off by default)
  double progress_seconds = 0.0;   ///< progress lines on stderr as stages end and this often within them (0: none)
  bool progress() const { return progress_seconds > 0.0; }
};

/// The insertion attempts of genesis step 4 that placed no ball, by the first reason met (insert_balls).
struct InsertionRejections {
  std::int64_t near_contact = 0;  ///< the direction within `angle` of a contact vector of p1
  std::int64_t inside_ball = 0;   ///< the point x_1 + R_1 d inside another ball
  std::int64_t beyond_wall = 0;   ///< that point beyond a wall
  std::int64_t too_small = 0;     ///< the void takes a radius below r_min
  std::int64_t too_large = 0;     ///< it takes one above r_max (not counted when fill_large gives it r_max)
};

/// What insert_balls did.
struct InsertionOutcome {
  std::int64_t attempts = 0, inserted = 0;
  std::int64_t filled_large = 0;  ///< of the inserted, balls of r_max in voids that take more (fill_large)
  InsertionRejections rejected;
};

/// What genesis reached, for the sample's provenance and chapter 4 tables.
struct PackingReport {
  std::int64_t balls = 0;         ///< final number of balls (inserted ones included)
  double porosity_packed = 0.0;   ///< after step 1
  double porosity = 0.0;          ///< final
  double mean_stress = 0.0;       ///< final sigma_m [Pa]
  int stress_iterations = 0;
  std::int64_t floaters_initial = 0, floaters_final = 0;
  double unbalanced_ratio = 0.0;
  // Step 4 (set only when it ran):
  bool reduced = false;
  double porosity_before_insertion = 0.0;  ///< after step 3
  double porosity_after_insertion = 0.0;   ///< right after the insertions, before any cycling
  std::int64_t inserted = 0, insertion_attempts = 0;
  std::int64_t floaters_after_insertion = 0;  ///< floaters among all balls right after the insertions
  std::int64_t floaters_locked = 0;           ///< floaters left by step 3's treatment, grown with the others locked
  // (appended after genesis checkpoint format 5, whose reports end above; only step 4 sets them)
  std::int64_t filled_large = 0;
  InsertionRejections rejected;
};

/// Number of balls of a uniform radius distribution filling volume V at porosity n:
/// N = V (1 - n) / (4/3 pi E[R^3]), E[R^3] = (Rmax^4 - Rmin^4) / (4 (Rmax - Rmin)) (physics.md 8).
/// ball_count_exact is N unrounded (any size: parse_scene bounds it), ball_count_for_porosity rounded.
double ball_count_exact(double volume, double porosity, double rmin, double rmax);
std::int64_t ball_count_for_porosity(double volume, double porosity, double rmin, double rmax);

/// Where a genesis stands at the end of one of its stages (steps 1-3): 1 packed and settled, 2
/// stress installed, 3 floater rounds (`round` of them done, `floaters` left).
struct GenesisStage {
  int stage = 0;  ///< 0: nothing done yet
  int round = 0;
  PackingReport rep;
  std::vector<Index> floaters;
};

/// Genesis checkpoints: `save` is called at the end of every stage with the simulation as it then
/// is; `load`, called first, fills the stage and the simulation from an earlier save and returns
/// true, or returns false to start from the beginning. Either may be empty.
struct GenesisCheckpoint {
  std::function<void(const GenesisStage&, const Simulation&)> save;
  std::function<bool(GenesisStage&, Simulation&)> load;
};

/// Fill sim.balls (which must be empty) by genesis steps 1-3 inside sim.walls, then step 4 when
/// spec.reduction.on. Porosities are one minus ball volume over region volume (overlaps ignored).
/// With checkpoints, a genesis resumed from a stage ends bit-identical to one never interrupted.
PackingReport pack_balls(Simulation& sim, const PackingSpec& spec, const GenesisCheckpoint& ck = {});

/// Genesis step 4 (thesis 4.4) on a finished genesis sample (as pack_balls leaves it: at sigma0,
/// at rest, inside its walls), under the genesis conditions (walls still, no friction, damping
/// 0.7), which are given back at the end:
///  a. insert_balls with the stream seeded by spec.seed ^ "insert" (apart from the placement's);
///  b. the balls re-sorted along the Morton curve (the pair list restarts: no bonds yet, and no
///     shear force without friction), then step 3's floater rounds with sigma0 held;
///  c. if floaters remain: every other ball is locked (fixed, at rest) while, round by round,
///     the floaters grow as in step 3 and are cycled, and a grown ball whose floater_contacts-th
///     strongest contact (the third by default) overlaps by more than twice the sigma0 overlap
///     sigma0 pi R^2 / (K_n/2) shrinks until that contact is left at this overlap ("if [the
///     contact forces] are too high, their radii are reduced"); rounds end when none is a
///     floater and none needs shrinking;
///  d. all balls released at rest, and step 2 installs sigma0 again.
/// Rounds in b and c and the budget of each radius servo (step 2: 4 x rounds x cycle_steps steps)
/// follow spec.reduction.max_iterations when it is set, spec.max_iterations otherwise.
/// Floaters left at the end are counted (rep.floaters_final), not removed. Fills rep's step-4
/// fields and its final balls, porosity, mean stress, floaters and unbalanced ratio.
void reduce_porosity(Simulation& sim, const PackingSpec& spec, PackingReport& rep);

/// Mean stress sigma_m = tr(sigma)/3 of the ball-ball contacts in a volume, from the average
/// stress sigma_ij = (1/V) sum_c (l_i F_j + l_j F_i)/2, compression positive [Pa].
double mean_contact_stress(const Simulation& sim, double volume);

/// Balls with fewer than `min_contacts` contacts (ball-ball and ball-wall).
std::vector<Index> floaters(const Simulation& sim, int min_contacts);

/// A direction of insertion from two draws of `rng`: thesis eq 4.3, theta and phi uniform in [0, 2 pi),
/// d = (sin theta cos phi, cos theta cos phi, sin phi), a unit vector but NOT uniform on the sphere (it
/// crowds toward the poles +-z, E[d_z^2] = 1/2; physics.md 17 #7), or with `uniform`, z = 2 u_1 - 1,
/// phi = 2 pi u_2, d = (sqrt(1 - z^2) cos phi, sqrt(1 - z^2) sin phi, z), E[d_z^2] = 1/3.
Vec3 insertion_direction(Rng& rng, bool uniform);

/// Genesis step 4a, the thesis' insertion (4.4), balls held where they are: repeat
///  - pick a ball p1 uniformly among all balls (those inserted so far included) from `rng`;
///  - draw a direction d (insertion_direction);
///  - contact vectors: unit vectors from p1 to every ball that touches it (centre distance at most
///    (R_1 + R_j)(1 + 1e-9), so balls inserted against p1 count); if the angle between d and any
///    contact vector is at most `angle`, reject;
///  - otherwise the new ball sits in that void against p1, centre x_1 + (R_1 + r) d, with the
///    largest r that overlaps no ball and no wall; each neighbour j bounds r linearly,
///    |x_1 + (R_1 + r) d - x_j| >= r + R_j  <=>  A r + B >= 0 with A = 2 (R_1 - R_j - d.w),
///    B = |w - R_1 d|^2 - R_j^2, w = x_j - x_1; a plane (discs and rectangles taken as their whole
///    plane) and the cylinder bound it in closed form; accepted when r lies in [r_min, r_max]
///    (thesis: "smaller particles"), given r_max when r is larger and fill_large is set (the ball
///    then touches p1 alone), rejected otherwise (also when the point x_1 + R_1 d is already inside
///    a ball or beyond a wall); each rejection is counted by its reason;
/// until the porosity (ball volume over `volume`) is at most the target, `count` balls were
/// inserted or `max_attempts` were made. New balls are appended (zero velocity, friction off, free)
/// and the pair list is marked for a rebuild.
InsertionOutcome insert_balls(Simulation& sim, const PorosityReduction& spec, double volume, Rng& rng);

/// Reorder balls along a Morton (Z-order) curve for memory locality; returns the permutation.
std::vector<Index> spatial_sort(Balls& balls);

}  // namespace bpm

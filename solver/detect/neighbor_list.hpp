// SPDX-License-Identifier: MIT
// Contact detection: a cell grid finds all ball pairs closer than R_A + R_B + skin (Verlet list);
// the list is rebuilt only when some ball has moved more than half the skin since the last
// build, so the cost per step grows linearly with the number of balls.
#pragma once
#include <vector>

#include "bond/parallel_bond.hpp"
#include "contact/smooth_joint.hpp"
#include "core/balls.hpp"
#include "core/types.hpp"

namespace bpm {

/// Cells of edge h along a length: floor(length / h) + 1, or 1 where that is not finite (a length
/// beyond the largest double, an infinite h).
double cells_along(double length, double h);
/// Edge of a cell grid over a box of this extent for `points` points: at least h, grown until the
/// grid has at most 8 cells per point + 64, so that its memory follows the points, not the box.
double grid_edge(const Vec3& extent, double h, std::size_t points);

/// Candidate pair of the Verlet list together with the state of its linear contact.
struct Pair {
  Index a = 0, b = 0;          ///< ball ids, a < b
  Index bond = -1;             ///< index into Simulation::bonds, -1 if none
  Index joint = -1;            ///< index into Simulation::joint_contacts, -1 if none
  std::uint8_t touching = 0;   ///< linear contact active (overlap >= 0), or joint contact loaded, at the last step
  Vec3 n_prev = Vec3::Zero();  ///< contact normal of the last step (valid if touching or bonded)
  Vec3 Fs = Vec3::Zero();      ///< shear force of the linear contact, on B [N]
};

/// Pair list plus the per-ball index (CSR) used to gather pair forces without data races.
struct NeighborList {
  double skin = 0.0;                  ///< [m]
  std::vector<Vec3> x_ref;            ///< positions at the last build
  std::vector<double> R_ref;          ///< radii at the last build
  std::vector<Index> ball_start;      ///< CSR: entries of ball i are [ball_start[i], ball_start[i+1])
  std::vector<Index> ball_entry;      ///< pair index * 2 + (1 if the ball is B of the pair)
  std::int64_t builds = 0;
  bool force_rebuild = true;

  /// True when some ball's displacement plus radius growth since the last build exceeds skin/2
  /// (or a rebuild was forced): no pair outside the list can have come into contact.
  bool needs_rebuild(const Balls& balls) const;

  /// Rebuild only the per-ball index of an existing pair list.
  void index(std::size_t n_balls, const std::vector<Pair>& pairs);

  /// Rebuild pairs from the current positions, carrying the state of pairs that persist and
  /// keeping every pair that still holds an intact bond, or a joint contact in range, even if it
  /// moved apart. `fresh_pairs`, if given, receives the indices of the pairs new to the list.
  void rebuild(const Balls& balls, std::vector<Pair>& pairs, const std::vector<ParallelBond>& bonds,
               std::vector<Index>* fresh_pairs = nullptr);
};

}  // namespace bpm

// SPDX-License-Identifier: MIT
// Quiet (absorbing) boundary (docs/physics.md 18.3; Lysmer & Kuhlemeyer 1969): viscous dashpots on
// the balls of a boundary, normal coefficient rho V_P A_i and tangential rho V_S A_i, with A_i the
// ball's share of the boundary's area, so that a plane wave reaching it leaves instead of coming back.
#pragma once
#include <vector>

#include "core/types.hpp"

namespace bpm {

struct Dashpot {
  Index ball = 0;
  Vec3 normal = Vec3::UnitZ();  ///< outward normal of the boundary at the ball
  double cn = 0.0, cs = 0.0;    ///< rho V_P A_i and rho V_S A_i [N s/m]
};

struct QuietBoundary {
  std::vector<Dashpot> dashpots;
  std::vector<std::int32_t> of_ball;  ///< index into dashpots per ball, -1 for none (empty when off)

  bool on() const { return !dashpots.empty(); }
  void index(std::size_t balls) {
    of_ball.assign(dashpots.empty() ? 0 : balls, -1);
    for (std::size_t k = 0; k < dashpots.size(); ++k) of_ball[dashpots[k].ball] = static_cast<std::int32_t>(k);
  }
};

/// Central-difference velocity update of a ball with a dashpot: v_new = v + (F + F_d) hv / m, where
/// the dashpot force F_d = -C (v + v_new)/2 takes the mean of the two half-step velocities (the
/// trapezoidal rule, stable for any coefficient), C = cn n n^T + cs (I - n n^T). Solved per
/// direction in closed form; `work` gets the energy the dashpot takes out, -F_d . v_mean hv.
inline Vec3 dashpot_velocity(const Dashpot& d, const Vec3& v, const Vec3& F, double hv, double m, double& work) {
  const Vec3& n = d.normal;
  const double an = 0.5 * d.cn * hv / m, as = 0.5 * d.cs * hv / m;
  const double vn = v.dot(n), Fn = F.dot(n);
  const Vec3 vt = v - vn * n, Ft = F - Fn * n;
  const double vn_new = ((1.0 - an) * vn + Fn * hv / m) / (1.0 + an);
  const Vec3 vt_new = ((1.0 - as) * vt + Ft * (hv / m)) / (1.0 + as);
  const double mn = 0.5 * (vn + vn_new);
  const Vec3 mt = 0.5 * (vt + vt_new);
  work = (d.cn * mn * mn + d.cs * mt.squaredNorm()) * hv;
  return vn_new * n + vt_new;
}

}  // namespace bpm

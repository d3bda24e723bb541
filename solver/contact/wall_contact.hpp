// SPDX-License-Identifier: MIT
// Contact of a ball with a rigid, frictionless wall (physics.md 7; thesis eqs 3.7-3.8): a normal force
// F_n = K U_n along the wall's normal, K the series stiffness of the ball's k_n and the wall's (the ball's
// own when the wall has none); strain energy F_n^2 / (2 K); K for the critical time step (physics.md 6).
#pragma once
#include "contact/linear_contact.hpp"

namespace bpm {

struct WallContactStep {
  double K;       ///< contact stiffness [N/m]
  double Fn;      ///< normal force, compression positive [N]
  Vec3 F;         ///< force on the ball [N]
  double strain;  ///< strain energy [J]
};

/// Stiffness of the contact of a ball (normal stiffness kn_ball) with a wall of normal stiffness kn_wall.
inline double wall_contact_stiffness(double kn_ball, double kn_wall) {
  return series(kn_ball, kn_wall > 0.0 ? kn_wall : kn_ball);
}

/// The contact at overlap Un > 0, n the unit normal from the wall to the ball's centre.
[[gnu::always_inline]] inline WallContactStep wall_contact(double kn_ball, double kn_wall, double Un, const Vec3& n) {
  const double K = wall_contact_stiffness(kn_ball, kn_wall);
  const double fn = K * Un;
  return {K, fn, fn * n, 0.5 * fn * fn / K};
}

}  // namespace bpm

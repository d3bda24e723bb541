// SPDX-License-Identifier: MIT
// A plane, or a disc of a radius about a point of it, that cuts the ball assembly: a pair lies
// across it when its two centres are on opposite sides and its contact point projects inside the
// disc (physics.md 9). Used by the cut planes of the bond exclusions (thesis 6.1) and by the
// smooth joints (thesis 5.1).
#pragma once
#include "core/types.hpp"

namespace bpm {

struct CutPlane {
  Vec3 point = Vec3::Zero();    ///< a point of the plane; the disc centre [m]
  Vec3 normal = Vec3::UnitZ();  ///< unit normal
  double radius = 0.0;          ///< disc radius; 0: the whole plane [m]

  /// True if balls centred at xa and xb, touching at xc, lie across the cut.
  bool crossed_by(const Vec3& xa, const Vec3& xb, const Vec3& xc) const {
    const double da = (xa - point).dot(normal), db = (xb - point).dot(normal);
    if ((da > 0.0) == (db > 0.0)) return false;
    const Vec3 r = xc - point;
    return radius <= 0.0 || (r - r.dot(normal) * normal).norm() <= radius;
  }
};

}  // namespace bpm

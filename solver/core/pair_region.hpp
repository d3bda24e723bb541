// SPDX-License-Identifier: MIT
// A region of ball pairs, as the scene's [[bonds.exclude]] (where no parallel bond is installed: thesis
// 5.2.2 Fig 5.6 weak region, 6.1 joints) and [monitors.joint_zone] (the contacts of a joint, 6.3) give it:
//  - a sphere, box, or slab of a thickness about a plane (optionally a disc of a radius about its point:
//    a thick joint of finite size), judged by the contact point of the pair;
//  - cut: a plane (optionally a disc of a radius about its point), judged by the two ball centres
//    lying on opposite sides.
#pragma once
#include <cmath>

#include "core/contact_point.hpp"
#include "core/cut_plane.hpp"
#include "core/types.hpp"

namespace bpm {

struct PairRegion {
  enum class Kind { Sphere, Box, Slab, Cut } kind = Kind::Sphere;
  Vec3 point = Vec3::Zero();   ///< sphere centre, slab or cut plane point [m]
  Vec3 normal = Vec3::UnitZ(); ///< slab / cut plane unit normal
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< box corners [m]
  double radius = 0.0;         ///< sphere radius; slab, cut: disc radius (0: infinite plane) [m]
  double thickness = 0.0;      ///< slab thickness [m]

  /// True if the pair of balls at xa and xb, of radii Ra and Rb, lies in the region, judged at its contact
  /// point x_A + (R_A - U_n/2) n (physics.md 2.1; for coincident centres, x_A).
  bool contains_pair(const Vec3& xa, const Vec3& xb, double Ra, double Rb) const {
    const Vec3 l = xb - xa;
    const double d = l.norm();
    return contains(xa, xb, d > 0.0 ? contact_point(xa, Ra, Ra + Rb - d, l / d) : xa);
  }

  /// True if the pair of balls at xa and xb, touching at xc, lies in the region.
  bool contains(const Vec3& xa, const Vec3& xb, const Vec3& xc) const {
    switch (kind) {
      case Kind::Sphere: return (xc - point).norm() <= radius;
      case Kind::Box: return (xc.array() >= lo.array()).all() && (xc.array() <= hi.array()).all();
      case Kind::Slab: {
        const Vec3 rel = xc - point;
        const double h = rel.dot(normal);
        return std::abs(h) <= 0.5 * thickness && (radius == 0.0 || (rel - h * normal).norm() <= radius);
      }
      case Kind::Cut: return CutPlane{point, normal, radius}.crossed_by(xa, xb, xc);
    }
    return false;
  }
};

}  // namespace bpm

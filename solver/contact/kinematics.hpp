// SPDX-License-Identifier: MIT
// Contact geometry and relative motion at the contact point (physics.md 2.1, 2.3, 2.4).
#pragma once
#include <cmath>

#include "core/contact_point.hpp"
#include "core/types.hpp"

namespace bpm {

/// Geometry and kinematics of one ball pair A-B over one step; the normal points from A to B.
struct ContactKinematics {
  Vec3 n;          ///< unit normal A -> B
  double d;        ///< centre distance [m]
  double Un;       ///< overlap RA + RB - d [m] (negative: gap)
  Vec3 xc;         ///< contact point x_A + (R_A - Un/2) n [m]
  double dn;       ///< overlap increment -V.n dt [m]
  Vec3 dUs;        ///< shear displacement increment (V - V_n n) dt [m]
  Vec3 dtheta;     ///< relative rotation (w_B - w_A) dt [rad]
  Vec3 tilt;       ///< rotation of the contact plane over the step, n_old x n [rad] (zero for a new contact)
  Vec3 spin;       ///< half-step spin of the pair about n, dt/2 ((w_A + w_B).n) n [rad]
};

[[gnu::always_inline]] inline ContactKinematics contact_kinematics(const Vec3& xa, const Vec3& xb, double Ra, double Rb,
                                            const Vec3& va, const Vec3& vb, const Vec3& wa,
                                            const Vec3& wb, double dt, const Vec3& n_old) {
  ContactKinematics k;
  const Vec3 l = xb - xa;
  k.d = l.norm();
  k.n = k.d > 0.0 ? Vec3(l / k.d) : Vec3(0.0, 0.0, 1.0);  // guard coincident centres
  k.Un = Ra + Rb - k.d;
  k.xc = contact_point(xa, Ra, k.Un, k.n);
  const Vec3 V = (vb + wb.cross(k.xc - xb)) - (va + wa.cross(k.xc - xa));
  // Split the relative motion over the step with the mid-step normal (second order).
  const Vec3 nm = n_old.squaredNorm() > 0.0 ? Vec3((n_old + k.n).normalized()) : k.n;
  const double Vn = V.dot(nm);
  k.dn = -Vn * dt;
  k.dUs = (V - Vn * nm) * dt;
  k.dUs -= k.dUs.dot(k.n) * k.n;
  k.dtheta = (wb - wa) * dt;
  k.tilt = n_old.cross(k.n);
  k.spin = (0.5 * dt * (wa + wb).dot(k.n)) * k.n;
  return k;
}

/// Carry a vector lying in the contact plane with the plane from n_old to n (k.tilt) and with the
/// pair's spin about n (k.spin), then re-project onto the plane and restore its magnitude
/// (physics.md 2.4; removes the O(dtheta^2) drift of the two small rotations). The contact's shear
/// force and the bond's shear force and bending moment all turn with the one rotation of k.
[[gnu::always_inline]] inline void rotate_with_contact_plane(Vec3& v, const ContactKinematics& k) {
  const double mag2 = v.squaredNorm();
  if (mag2 == 0.0) return;
  v -= v.cross(k.tilt);
  v -= v.cross(k.spin);
  v -= v.dot(k.n) * k.n;
  const double new2 = v.squaredNorm();
  if (new2 > 0.0) v *= std::sqrt(mag2 / new2);
}

}  // namespace bpm

// SPDX-License-Identifier: MIT
// Parallel bond of Potyondy & Cundall (2004), 3-D: a disc of radius R_bar in the contact plane,
// acting in parallel with the linear contact (physics.md section 4; thesis eq 3.13).
//   geometry      A = pi R^2, I = pi R^4/4, J = pi R^4/2                      (P&C eq 9)
//   increments    dFn = kn A dn, dFs = -ks A dUs, dMt = -ks J dth_t, dMb = -kn I dth_b (P&C eq 10-11)
//   peak stresses sigma = -Fn/A + beta |Mb| R/I,  tau = |Fs|/A + beta |Mt| R/J   (P&C eq 12)
#pragma once
#include <cmath>

#include "contact/kinematics.hpp"
#include "core/crack.hpp"
#include "core/types.hpp"

namespace bpm {

struct ParallelBond {
  Index a = 0, b = 0;    ///< ball ids, a < b
  double R = 0.0;        ///< bond radius R_bar [m]
  double kn = 0.0;       ///< normal stiffness per unit area k_n_bar [Pa/m]
  double ks = 0.0;       ///< shear stiffness per unit area k_s_bar [Pa/m]
  double sigma_c = 0.0;  ///< tensile strength [Pa]
  double tau_c = 0.0;    ///< shear strength [Pa]
  double Fn = 0.0;       ///< normal force, compression positive [N]
  Vec3 Fs = Vec3::Zero();  ///< shear force on B [N]
  double Mt = 0.0;       ///< twisting moment on B about n [N m]
  Vec3 Mb = Vec3::Zero();  ///< bending moment on B [N m]
  std::uint8_t intact = 1;

  double area() const { return M_PI * R * R; }
  double I() const { return 0.25 * M_PI * R * R * R * R; }
  double J() const { return 0.5 * M_PI * R * R * R * R; }

  /// Maximum tensile stress at the bond periphery (tension positive) [Pa].
  double tensile_stress(double beta) const { return -Fn / area() + beta * Mb.norm() * R / I(); }
  /// Maximum shear stress at the bond periphery [Pa].
  double shear_stress(double beta) const { return Fs.norm() / area() + beta * std::abs(Mt) * R / J(); }

  /// Strain energy held by the bond, four terms (physics.md section 12) [J].
  double strain_energy() const {
    return 0.5 * (Fn * Fn / (kn * area()) + Fs.squaredNorm() / (ks * area()) + Mt * Mt / (ks * J()) +
                  Mb.squaredNorm() / (kn * I()));
  }

  /// Incremental force-displacement update over one step (physics.md 4.2).
  void update(const ContactKinematics& k, const Vec3& n_old) {
    rotate_with_contact_plane(Fs, n_old, k.n, k.spin_n);
    rotate_with_contact_plane(Mb, n_old, k.n, k.spin_n);
    const double A = area();
    const double dth_t = k.dtheta.dot(k.n);
    const Vec3 dth_b = k.dtheta - dth_t * k.n;
    Fn += kn * A * k.dn;
    Fs -= ks * A * k.dUs;
    Mt -= ks * J() * dth_t;
    Mb -= kn * I() * dth_b;
  }

  /// Break the bond: delete its forces and stiffness (physics.md 4.3).
  void break_now() {
    intact = 0;
    Fn = 0.0, Mt = 0.0;
    Fs.setZero(), Mb.setZero();
  }
};

}  // namespace bpm

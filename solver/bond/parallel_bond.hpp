// SPDX-License-Identifier: MIT
// Parallel bond of Potyondy & Cundall (2004), 3-D: a disc of radius R_bar in the contact plane,
// acting in parallel with the linear contact (physics.md section 4; thesis eq 3.13).
//   geometry      A = pi R^2, I = pi R^4/4, J = pi R^4/2                      (P&C eq 9)
//   increments    dFn = kn A dn, dFs = -ks A dUs, dMt = -ks J dth_t, dMb = -kn I dth_b (P&C eq 10-11)
//   peak stresses sigma = -Fn/A + beta |Mb| R/I,  tau = |Fs|/A + beta |Mt| R/J   (P&C eq 12)
//   time step     k = max(kn, ks) A, ks A at the lever arms, max(kn I, ks J) against rotation (physics.md 6)
#pragma once
#include <algorithm>
#include <cmath>

#include "contact/kinematics.hpp"
#include "contact/pair_step.hpp"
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

  /// The disc's A, I and J (P&C eq 9), worked out once for the several uses of one step.
  struct Section {
    double A, I, J;
  };
  Section section() const { return {area(), I(), J()}; }

  /// Maximum tensile stress at the bond periphery (tension positive) [Pa].
  double tensile_stress(double beta, const Section& c) const { return -Fn / c.A + beta * Mb.norm() * R / c.I; }
  /// Maximum shear stress at the bond periphery [Pa].
  double shear_stress(double beta, const Section& c) const { return Fs.norm() / c.A + beta * std::abs(Mt) * R / c.J; }

  /// Strain energy held by the bond, four terms (physics.md section 12) [J].
  double strain_energy() const { return strain_energy(section()); }
  double strain_energy(const Section& c) const {
    return 0.5 * (Fn * Fn / (kn * c.A) + Fs.squaredNorm() / (ks * c.A) + Mt * Mt / (ks * c.J) +
                  Mb.squaredNorm() / (kn * c.I));
  }

  /// Incremental force-displacement update over one step (physics.md 4.2).
  [[gnu::always_inline]] void update(const ContactKinematics& k, const Section& c) {
    rotate_with_contact_plane(Fs, k);
    rotate_with_contact_plane(Mb, k);
    const double dth_t = k.dtheta.dot(k.n);
    const Vec3 dth_b = k.dtheta - dth_t * k.n;
    Fn += kn * c.A * k.dn;
    Fs -= ks * c.A * k.dUs;
    Mt -= ks * c.J * dth_t;
    Mb -= kn * c.I * dth_b;
  }

  /// Stiffness for the critical time step (physics.md 6).
  StepStiffness step_stiffness() const { return step_stiffness(section()); }
  StepStiffness step_stiffness(const Section& c) const {
    return {std::max(kn, ks) * c.A, ks * c.A, std::max(kn * c.I, ks * c.J)};
  }

  /// The bond's part of its pair's step with kinematics k: the update, then the failure check; an intact
  /// bond adds its force, moment, stiffness and (when `ledger`) strain energy, a broken one its crack.
  [[gnu::always_inline]] void step(const ContactKinematics& k, double beta, bool ledger, PairStep& s) {
    const Section c = section();
    update(k, c);
    const double sigma = tensile_stress(beta, c);
    const double tau = shear_stress(beta, c);
    const bool tension = sigma >= sigma_c;
    if (tension || tau >= tau_c) {
      s.broke = true;
      s.crack = Crack{0, 0.0, k.xc, k.n, R, 0, 0, tension ? CrackMode::Tension : CrackMode::Shear,
                      sigma, tau, Fn, Fs.norm(), Mt, Mb.norm(), strain_energy(c)};
      break_now();
      return;
    }
    s.F += Fn * k.n + Fs;
    s.M = Mt * k.n + Mb;
    s.intact = true;
    if (ledger) s.bond_strain = strain_energy(c);
    s.k += step_stiffness(c);
  }

  /// Break the bond: delete its forces and stiffness (physics.md 4.3).
  void break_now() {
    intact = 0;
    Fn = 0.0, Mt = 0.0;
    Fs.setZero(), Mb.setZero();
  }
};

}  // namespace bpm

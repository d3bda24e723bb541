// SPDX-License-Identifier: MIT
// Linear contact model with Coulomb slip (thesis eqs 3.3-3.5, 3.12; physics.md 2.2, 2.5).
// Normal force absolute F_n = K_n U_n; shear force incremental F_s <- F_s - K_s dU_s, capped at mu F_n.
#pragma once
#include "contact/kinematics.hpp"

namespace bpm {

/// Series stiffness of two springs (thesis eq 3.7-3.8).
inline double series(double k1, double k2) { return (k1 > 0.0 && k2 > 0.0) ? k1 * k2 / (k1 + k2) : 0.0; }

struct LinearContactResult {
  double Fn;      ///< normal force, compression positive [N]
  bool slipped;   ///< Coulomb limit reached this step
  double slip_work;  ///< frictional work of this step, <F_s>.(F_s* - F_s)/K_s [J]
  double slip;       ///< slip distance of this step, |F_s* - F_s|/K_s [m]
};

/// Update the stored shear force Fs (on B) of an existing or new contact; returns F_n.
/// `is_new` starts the shear force at zero; otherwise Fs is carried with the contact plane first.
[[gnu::always_inline]] inline LinearContactResult linear_contact(double Kn, double Ks, double mu, const ContactKinematics& k,
                                          const Vec3& n_old, bool is_new, Vec3& Fs) {
  LinearContactResult r;
  r.Fn = Kn * k.Un;
  if (is_new) Fs.setZero();
  else rotate_with_contact_plane(Fs, n_old, k.n, k.spin_n);
  const Vec3 F_old = Fs;
  const Vec3 trial = Fs - Ks * k.dUs;
  const double limit = mu * r.Fn;
  const double t2 = trial.squaredNorm();
  r.slipped = t2 > limit * limit;
  if (!r.slipped) {
    Fs = trial;
    r.slip_work = r.slip = 0.0;
  } else {
    Fs = (t2 > 0.0 && limit > 0.0) ? Vec3(trial * (limit / std::sqrt(t2))) : Vec3::Zero();
    // physics.md section 12: E_mu += <F_s> . (F_s* - F_s)/K_s
    r.slip_work = Ks > 0.0 ? 0.5 * (F_old + Fs).dot(trial - Fs) / Ks : 0.0;
    r.slip = Ks > 0.0 ? (trial - Fs).norm() / Ks : 0.0;
  }
  return r;
}

}  // namespace bpm

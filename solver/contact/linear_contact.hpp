// SPDX-License-Identifier: MIT
// Linear contact model with Coulomb slip (thesis eqs 3.3-3.5, 3.12; physics.md 2.2, 2.5).
// Normal force absolute F_n = K_n U_n; shear force incremental F_s <- F_s - K_s dU_s, capped at mu F_n.
// Its part of a pair's step (linear_contact_step): forces while the balls overlap, the strain energy
// 1/2 (F_n^2/K_n + |F_s|^2/K_s), the stiffness max(K_n, K_s) for the time step with K_s at the lever arms,
// and the shear strain energy lost when the balls part.
#pragma once
#include <algorithm>

#include "contact/kinematics.hpp"
#include "contact/pair_step.hpp"
#include "core/balls.hpp"

namespace bpm {

/// Series stiffness of two springs (thesis eq 3.7-3.8).
inline double series(double k1, double k2) { return (k1 > 0.0 && k2 > 0.0) ? k1 * k2 / (k1 + k2) : 0.0; }

struct LinearContactResult {
  double Fn;      ///< normal force, compression positive [N]
  bool slipped;   ///< Coulomb limit reached this step
  double slip_work;  ///< frictional work of this step, <F_s>.(F_s* - F_s)/K_s [J]
  double slip;       ///< slip distance of this step, |F_s* - F_s|/K_s [m]
  Vec3 slip_vector;  ///< B's slip against A over this step, -(F_s* - F_s)/K_s [m]
};

/// Update the stored shear force Fs (on B) of an existing or new contact; returns F_n.
/// `is_new` starts the shear force at zero; otherwise Fs is carried with the contact plane first. The slip
/// terms are computed only when `ledger` (zero otherwise).
[[gnu::always_inline]] inline LinearContactResult linear_contact(double Kn, double Ks, double mu, const ContactKinematics& k,
                                          bool is_new, bool ledger, Vec3& Fs) {
  LinearContactResult r;
  r.Fn = Kn * k.Un;
  if (is_new) Fs.setZero();
  else rotate_with_contact_plane(Fs, k);
  const Vec3 F_old = Fs;
  const Vec3 trial = Fs - Ks * k.dUs;
  const double limit = mu * r.Fn;
  const double t2 = trial.squaredNorm();
  r.slipped = t2 > limit * limit;
  r.slip_work = r.slip = 0.0;
  r.slip_vector.setZero();
  if (!r.slipped) {
    Fs = trial;
  } else {
    Fs = (t2 > 0.0 && limit > 0.0) ? Vec3(trial * (limit / std::sqrt(t2))) : Vec3::Zero();
    if (!ledger) return r;
    // physics.md section 12: E_mu += <F_s> . (F_s* - F_s)/K_s
    r.slip_work = Ks > 0.0 ? 0.5 * (F_old + Fs).dot(trial - Fs) / Ks : 0.0;
    r.slip = Ks > 0.0 ? (trial - Fs).norm() / Ks : 0.0;
    r.slip_vector = Ks > 0.0 ? Vec3((Fs - trial) / Ks) : Vec3::Zero();
  }
  return r;
}

/// Stiffness for the critical time step (physics.md 6): max(K_n, K_s), and K_s at the lever arms.
inline StepStiffness linear_contact_stiffness(double Kn, double Ks) { return {std::max(Kn, Ks), Ks, 0.0}; }

/// The linear contact of pair a-b when its balls are apart: the shear strain energy it held is lost (when
/// `ledger`) and its state is cleared. `touching` and `Fs` are the pair's contact state.
[[gnu::always_inline]] inline void linear_contact_open(const Balls& balls, Index a, Index b, bool ledger,
                                                       std::uint8_t& touching, Vec3& Fs, PairStep& s) {
  if (ledger && touching) s.lost = 0.5 * Fs.squaredNorm() / series(balls.ks[a], balls.ks[b]);
  touching = 0;
  Fs.setZero();
}

/// The linear contact's part of the step of pair a-b with kinematics k: `touching` and `Fs` are the pair's
/// contact state (whether it touched at the last step, its shear force on B); the ledger's terms only
/// when `ledger` (each costs divisions).
[[gnu::always_inline]] inline void linear_contact_step(const Balls& balls, Index a, Index b, const ContactKinematics& k,
                                                       bool ledger, std::uint8_t& touching, Vec3& Fs, PairStep& s) {
  if (k.Un < 0.0) {
    if (touching) linear_contact_open(balls, a, b, ledger, touching, Fs, s);
    return;
  }
  const double Kn = series(balls.kn[a], balls.kn[b]);
  const double Ks = series(balls.ks[a], balls.ks[b]);
  const double mu = std::min(balls.mu[a], balls.mu[b]);
  const LinearContactResult r = linear_contact(Kn, Ks, mu, k, !touching, ledger, Fs);
  s.F = r.Fn * k.n + Fs;
  if (ledger) {
    s.slip_work = r.slip_work, s.slip = r.slip, s.slip_vector = r.slip_vector;
    s.strain = 0.5 * (r.Fn * r.Fn / Kn + (Ks > 0.0 ? Fs.squaredNorm() / Ks : 0.0));
  }
  s.touching = true, s.held = k.Un;
  s.k += linear_contact_stiffness(Kn, Ks);
  touching = 1;
}

}  // namespace bpm

// SPDX-License-Identifier: MIT
// Which laws act on a ball pair, and the sum of their steps: the one place a pair law is registered.
//   a pair across a smooth joint   its joint contact alone (physics.md 9)
//   any other pair                  the linear contact while the balls overlap (physics.md 2), and in
//                                   parallel its parallel bond while intact (physics.md 4); nothing
//                                   while the balls are apart and unbonded
// A law's step (contact/*.hpp, bond/*.hpp) fills its part of the PairStep; Simulation::force_loop turns
// the sum into the pair's force and moments, ledger terms, time-step stiffness and cracks.
#pragma once
#include <vector>

#include "bond/parallel_bond.hpp"
#include "contact/linear_contact.hpp"
#include "contact/smooth_joint.hpp"
#include "detect/neighbor_list.hpp"

namespace bpm {

/// The laws of the model and their state, as the force loop hands them to a pair.
struct PairLaws {
  std::vector<ParallelBond>& bonds;
  std::vector<JointContact>& joint_contacts;
  const std::vector<SmoothJoint>& joints;
  double moment_factor;  ///< beta of the bond's peak stresses (P&C eq 12)
};

/// Pair p over the step dt that led to the positions; the ledger's terms when `ledger`.
[[gnu::always_inline]] inline PairStep pair_step(Pair& p, const Balls& balls, const PairLaws& laws, double dt,
                                                 bool ledger) {
  PairStep s;
  const Index a = p.a, b = p.b;
  if (p.joint >= 0) {
    JointContact& jc = laws.joint_contacts[p.joint];
    jc.step(laws.joints[jc.joint], balls, a, b, dt, ledger, s);
    p.touching = s.touching;
    return s;
  }
  ParallelBond* pb = (p.bond >= 0 && laws.bonds[p.bond].intact) ? &laws.bonds[p.bond] : nullptr;
  const double sumR = balls.R[a] + balls.R[b];
  if (!pb && (balls.x[b] - balls.x[a]).squaredNorm() > sumR * sumR) {  // apart and unbonded
    linear_contact_open(balls, a, b, ledger, p.touching, p.Fs, s);
    return s;
  }
  // Increments over the step that led to the present positions (velocities at t - dt/2).
  const ContactKinematics k = contact_kinematics(balls.x[a], balls.x[b], balls.R[a], balls.R[b], balls.v[a], balls.v[b],
                                                 balls.w[a], balls.w[b], dt,
                                                 (p.touching || pb) ? p.n_prev : Vec3::Zero());
  s.acting = true, s.xc = k.xc, s.n = k.n, s.Un = k.Un;
  linear_contact_step(balls, a, b, k, ledger, p.touching, p.Fs, s);
  if (pb) pb->step(k, laws.moment_factor, ledger, s);
  p.n_prev = k.n;
  return s;
}

/// The stiffness of pair p's laws for the critical time step as its balls stand (Simulation::
/// estimate_critical_dt): the same laws as pair_step, without stepping them.
inline StepStiffness pair_stiffness(const Pair& p, const Balls& balls, const PairLaws& laws, double d) {
  StepStiffness s;
  const Index a = p.a, b = p.b;
  if (p.joint >= 0) {
    if (joint_in_range(d, balls.R[a], balls.R[b])) s = laws.joint_contacts[p.joint].step_stiffness();
    return s;
  }
  if (balls.R[a] + balls.R[b] - d >= 0.0) {
    s += linear_contact_stiffness(series(balls.kn[a], balls.kn[b]), series(balls.ks[a], balls.ks[b]));
  }
  if (p.bond >= 0 && laws.bonds[p.bond].intact) s += laws.bonds[p.bond].step_stiffness();
  return s;
}

}  // namespace bpm

// SPDX-License-Identifier: MIT
// Local damping (physics.md 5, thesis eqs 3.14-3.16) and the critical time step (physics.md 6).
#include <catch2/catch.hpp>
#include <cstdio>

#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

/// Ball B on a bond-only spring to a fixed ball A (a small gap keeps the linear contact open).
struct Oscillator {
  Simulation s;
  double k = 0.0, m = 0.0;
  explicit Oscillator(double alpha) {
    thesis_material(s, alpha);
    s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;
    add_ball(s, Vec3(0, 0, 0), R, true);
    add_ball(s, Vec3(2 * R + 1e-6, 0, 0), R);
    s.prepare();
    REQUIRE(s.install_bonds(1e-2) == 1);
    k = s.bonds[0].kn * s.bonds[0].area();
    m = s.balls.mass[1];
  }
};
}  // namespace

TEST_CASE("local damping removes 1 - ((1-a)/(1+a))^2 of the stored energy per cycle", "[damping]") {
  for (double alpha : {0.1, 0.05236, 0.00785}) {
    Oscillator o(alpha);
    const double T = 2 * M_PI * std::sqrt(o.m / o.k);
    o.s.timestep.fixed = true, o.s.timestep.value = T / 4000;
    o.s.prepare();
    o.s.balls.v[1] = Vec3(1e-3, 0, 0);  // amplitude ~2e-8 m, far from the 1e-6 gap
    const double x0 = o.s.balls.x[1].x();
    std::vector<double> peaks;  // successive maxima of the displacement
    double prev2 = 0, prev1 = 0;
    for (int step = 0; step < 4000 * 6; ++step) {
      o.s.cycle();
      const double u = o.s.balls.x[1].x() - x0;
      if (step > 2 && prev1 > prev2 && prev1 >= u && prev1 > 0) peaks.push_back(prev1);
      prev2 = prev1, prev1 = u;
    }
    REQUIRE(peaks.size() >= 5);
    const double exact = 1.0 - std::pow((1 - alpha) / (1 + alpha), 2);
    for (std::size_t c = 1; c < peaks.size(); ++c) {
      const double loss = 1.0 - std::pow(peaks[c] / peaks[c - 1], 2);  // stored energy ~ u_max^2
      CHECK(loss == Approx(exact).epsilon(5e-3));
    }
    // Q = 2 pi W / dW ~ pi / (2 alpha) for small alpha (thesis eq 3.16)
    if (alpha < 0.01) CHECK(2 * M_PI / exact == Approx(M_PI / (2 * alpha)).epsilon(0.02));
  }
}

TEST_CASE("time step estimate sqrt(m/k) is stable at 0.8 and 1.0 and blows up at 1.5", "[timestep]") {
  auto make = [](Simulation& s) {
    thesis_material(s);
    s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;
    add_ball(s, Vec3(0, 0, 0), R);
    add_ball(s, Vec3(2 * R + 1e-6, 0, 0), R);
    s.prepare();
    s.install_bonds(1e-2);
  };
  Simulation probe;
  make(probe);
  const double k = probe.bonds[0].kn * probe.bonds[0].area();
  const double dt_tr = std::sqrt(probe.balls.mass[0] / k);
  // The estimate is the minimum over translation and rotation, so never above sqrt(m/k).
  CHECK(probe.estimate_critical_dt() <= dt_tr * (1 + 1e-12));
  CHECK(probe.estimate_critical_dt() > 0.3 * dt_tr);
  for (double f : {0.8, 1.0, 1.5}) {
    Simulation s;
    make(s);
    s.timestep.fixed = true, s.timestep.value = f * dt_tr;
    s.prepare();
    s.balls.v[0] = Vec3(-1e-3, 0, 0), s.balls.v[1] = Vec3(1e-3, 0, 0);
    const double e0 = s.kinetic_energy();
    bool blew_up = false;
    std::string message;
    try {
      for (int step = 1; step <= 10000; ++step) {
        s.cycle();
        if (step % 100 == 0) s.check_finite();
      }
    } catch (const InstabilityError& e) {
      blew_up = true;
      message = e.what();
    }
    if (f < 1.2) {
      CHECK(!blew_up);
      CHECK(s.kinetic_energy() < 2 * e0);  // bounded oscillation
    } else {
      CHECK(blew_up);
      CHECK(message.find("step") != std::string::npos);
      CHECK(message.find("time step") != std::string::npos);
    }
  }
}

TEST_CASE("undamped bonded cluster conserves energy over 100,000 steps at the automatic step", "[energy]") {
  // Four bonded balls of unequal size, a tetrahedron whose balls sit 1 um apart so that only the
  // bonds act (a linear contact switching on and off between steps costs O(dt) energy per event).
  Simulation s;
  thesis_material(s);
  s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;
  const double g = 1.002;  // centre distances stretched by 0.2 %: gaps of about 1 um
  add_ball(s, Vec3(0, 0, 0), R);
  add_ball(s, g * Vec3(2 * R, 0, 0), R);
  add_ball(s, g * Vec3(R, std::sqrt(3.0) * R, 0), R);
  const double r4 = 0.8 * R;
  const Vec3 c(R, std::sqrt(3.0) * R / 3, 0);
  const double h = std::sqrt(std::pow(R + r4, 2) - c.squaredNorm());
  add_ball(s, g * (c + Vec3(0, 0, h)), r4);
  s.prepare();
  REQUIRE(s.install_bonds(1e-2) == 6);
  s.prepare();
  Rng rng(3);
  for (std::size_t i = 0; i < s.balls.size(); ++i) {
    s.balls.v[i] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 2e-3;
    s.balls.w[i] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 5.0;
  }
  // Energy at whole steps: kinetic from the mean of the two half-step velocities, strain from
  // the positions and forces of that step.
  auto total = [&](const std::vector<Vec3>& x, const std::vector<Vec3>& v_before, const std::vector<Vec3>& w_before) {
    double ek = 0.0;
    for (std::size_t i = 0; i < s.balls.size(); ++i) {
      const Vec3 v = 0.5 * (v_before[i] + s.balls.v[i]), w = 0.5 * (w_before[i] + s.balls.w[i]);
      ek += 0.5 * s.balls.mass[i] * v.squaredNorm() + 0.5 * s.balls.inertia[i] * w.squaredNorm();
    }
    std::vector<Vec3> now = s.balls.x;
    s.balls.x = x;
    const double es = bpm::test::strain_energy(s);
    s.balls.x = now;
    return ek + es;
  };
  const int n = 100000;
  std::vector<double> E;
  E.reserve(n);
  std::int64_t touching = 0;
  for (int step = 0; step < n; ++step) {
    const std::vector<Vec3> x = s.balls.x, v = s.balls.v, w = s.balls.w;
    s.cycle();
    touching += s.n_contacts;
    E.push_back(total(x, v, w));
  }
  REQUIRE(touching == 0);
  const int W = n / 5;  // mean over the first and the last fifth
  double first = 0, last = 0, lo = E[0], hi = E[0];
  for (int k = 0; k < W; ++k) first += E[k] / W, last += E[n - 1 - k] / W;
  for (double e : E) lo = std::min(lo, e), hi = std::max(hi, e);
  const double drift = std::abs(last - first) / first, swing = (hi - lo) / first;
  std::printf("energy conservation, 100000 steps at dt = %.3e s (safety 0.8): secular drift %.2e, "
              "oscillation %.2e of the total\n", s.dt, drift, swing);
  CHECK(drift < 1e-4);
  CHECK(swing < 0.3);  // leapfrog's O((omega dt)^2) oscillation of the measured energy
}

TEST_CASE("each law's time-step stiffness, by hand: linear contact, parallel bond, smooth joint, wall", "[timestep]") {
  // Ball 1 is free between fixed balls 0 and 2 (overlap u with each): its critical step is
  // min(sqrt(m / sum k), sqrt(I / sum (k_lever (R - U_n/2)^2 + k_rot))) over the laws of its two pairs
  // (physics.md 6). The estimate from the balls as they stand and the force loop's must both give it.
  const double u = 1e-6;
  enum class Laws { Contacts, Bonded, Joint, Wall };
  for (Laws laws : {Laws::Contacts, Laws::Bonded, Laws::Joint, Laws::Wall}) {
    Simulation s;
    thesis_material(s);
    s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;
    add_ball(s, Vec3(0, 0, 0), R, true);
    add_ball(s, Vec3(2 * R - u, 0, 0), R);
    add_ball(s, Vec3(4 * R - 2 * u, 0, 0), R, true);
    if (laws == Laws::Wall) {
      Wall w;
      w.point = Vec3(0, 0, -R + u), w.normal = Vec3::UnitZ(), w.kn = 2.0 * s.balls.kn[1];
      s.walls.push_back(w);
    }
    s.prepare();
    if (laws == Laws::Bonded) REQUIRE(s.install_bonds(1e-2) == 2);
    if (laws == Laws::Joint) {
      SmoothJoint j;
      j.plane.point = Vec3(3 * R, 0, 0), j.plane.normal = Vec3::UnitX(), j.mu = 0.5;
      s.joints.push_back(j);
      REQUIRE(s.install_joints() == 1);
    }
    const double kn = s.balls.kn[1], ks = s.balls.ks[1], la = R - 0.5 * u;
    const double Kn = 0.5 * kn, Ks = 0.5 * ks;  // two equal balls in series
    double k = 0.0, krot = 0.0;
    for (int pair = 0; pair < 2; ++pair) {
      if (laws == Laws::Joint && pair == 1) {  // the pair across x = 3R: its joint contact alone
        const JointContact& jc = s.joint_contacts[0];
        const double kj = std::max(jc.kn, jc.ks) * M_PI * jc.R * jc.R;
        k += kj, krot += kj * la * la;
        continue;
      }
      k += std::max(Kn, Ks), krot += Ks * la * la;
      if (laws == Laws::Bonded) {
        const ParallelBond& b = s.bonds[pair];
        const double A = M_PI * b.R * b.R, I = 0.25 * M_PI * std::pow(b.R, 4), J = 2.0 * I;
        k += std::max(b.kn, b.ks) * A;
        krot += b.ks * A * la * la + std::max(b.kn * I, b.ks * J);
      }
    }
    if (laws == Laws::Wall) k += kn * s.walls[0].kn / (kn + s.walls[0].kn);
    const double expected = std::min(std::sqrt(s.balls.mass[1] / k), std::sqrt(s.balls.inertia[1] / krot));
    CHECK(s.estimate_critical_dt() == Approx(expected).epsilon(1e-12));
    s.prepare();
    s.cycle();  // step 0: the force loop measures the stiffness too, for the next cycle's estimate
    s.cycle();
    CHECK(s.dt_critical == Approx(expected).epsilon(1e-9));  // the balls moved by one step's motion
  }
}

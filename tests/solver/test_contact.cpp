// SPDX-License-Identifier: MIT
// Linear contact model against analytic results (physics.md 1, 2).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "contact/linear_contact.hpp"
#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;
}

TEST_CASE("two equal balls stay in contact for half the period 2 pi sqrt(m*/Kn)", "[contact]") {
  Simulation s;
  thesis_material(s);
  const Index a = add_ball(s, Vec3(0, 0, 0), R), b = add_ball(s, Vec3(2 * R + 1e-10, 0, 0), R);
  const double v0 = 0.005;
  s.balls.v[a] = Vec3(v0, 0, 0), s.balls.v[b] = Vec3(-v0, 0, 0);
  const double Kn = 0.5 * s.balls.kn[a], mstar = 0.5 * s.balls.mass[a];
  const double T = 2 * M_PI * std::sqrt(mstar / Kn);
  s.timestep.fixed = true, s.timestep.value = T / 2000;
  s.prepare();
  std::int64_t touching_steps = 0;
  for (int k = 0; k < 4000; ++k) {
    s.cycle();
    touching_steps += s.n_contacts;
  }
  const double duration = touching_steps * s.dt;
  CHECK(duration == Approx(T / 2).epsilon(2e-3));  // within two steps of 1000
  // Elastic and undamped: the balls leave with the speed they came with (0.1 %).
  CHECK(s.balls.v[a].x() == Approx(-v0).epsilon(1e-3));
  CHECK(s.balls.v[b].x() == Approx(v0).epsilon(1e-3));
}

TEST_CASE("a bonded pair oscillates with the compression and tension half periods", "[contact][bond]") {
  Simulation s;
  thesis_material(s);
  s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;  // unbreakable
  const Index a = add_ball(s, Vec3(0, 0, 0), R), b = add_ball(s, Vec3(2 * R, 0, 0), R);
  s.prepare();
  REQUIRE(s.install_bonds(1e-6) == 1);
  const double Kn = 0.5 * s.balls.kn[a], mstar = 0.5 * s.balls.mass[a];
  const double kbA = s.bonds[0].kn * s.bonds[0].area();
  const double T = M_PI * std::sqrt(mstar / (Kn + kbA)) + M_PI * std::sqrt(mstar / kbA);
  s.timestep.fixed = true, s.timestep.value = T / 4000;
  s.prepare();
  s.balls.v[a] = Vec3(1e-3, 0, 0), s.balls.v[b] = Vec3(-1e-3, 0, 0);
  // Times at which the gap crosses zero going into compression.
  std::vector<double> crossings;
  double prev = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.cycle();
    const double Un = 2 * R - (s.balls.x[b] - s.balls.x[a]).norm();
    if (prev < 0.0 && Un >= 0.0) crossings.push_back(s.time);
    prev = Un;
  }
  REQUIRE(crossings.size() >= 3);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  CHECK(period == Approx(T).epsilon(1e-3));
}

TEST_CASE("a ball bounces off a plane wall elastically", "[contact][wall]") {
  Simulation s;
  thesis_material(s);
  const Index a = add_ball(s, Vec3(0, 0, R + 1e-10), R);
  Wall w;
  w.name = "floor";
  w.point = Vec3::Zero(), w.normal = Vec3::UnitZ();
  s.walls.push_back(w);
  const double v0 = 0.01;
  s.balls.v[a] = Vec3(0, 0, -v0);
  const double K = 0.5 * s.balls.kn[a];  // wall stiffness equal to the ball's: series kn/2
  const double half = M_PI * std::sqrt(s.balls.mass[a] / K);
  s.timestep.fixed = true, s.timestep.value = half / 1000;
  s.prepare();
  std::int64_t in_contact = 0;
  double peak_force = 0.0;
  for (int k = 0; k < 3000; ++k) {
    s.cycle();
    in_contact += s.walls[0].n_contacts;
    peak_force = std::max(peak_force, s.walls[0].force.norm());
  }
  CHECK(in_contact * s.dt == Approx(half).epsilon(3e-3));
  CHECK(s.balls.v[a].z() == Approx(v0).epsilon(1e-3));
  // Peak force of a linear spring: K * v0 / omega.
  CHECK(peak_force == Approx(K * v0 * std::sqrt(s.balls.mass[a] / K)).epsilon(2e-3));
}

TEST_CASE("shear force grows with K_s and saturates at mu F_n; slip work is mu F_n x slip", "[contact]") {
  const double Kn = 1e7, Ks = 5e6, mu = 0.5;
  ContactKinematics k{};
  k.n = Vec3::UnitZ(), k.Un = 1e-6, k.dn = 0.0, k.dUs = Vec3(1e-8, 0, 0);
  k.tilt = Vec3::Zero(), k.spin = Vec3::Zero();  // the plane stands still (Eigen leaves vectors unset)
  Vec3 Fs = Vec3::Zero();
  const double limit = mu * Kn * k.Un;  // 5 N
  double work = 0.0, u = 0.0;
  for (int step = 1; step <= 300; ++step) {
    const LinearContactResult r = linear_contact(Kn, Ks, mu, k, step == 1, true, Fs);
    u += 1e-8;
    work += r.slip_work;
    const double expected = std::min(Ks * u, limit);
    REQUIRE(Fs.norm() == Approx(expected).epsilon(1e-9));
    REQUIRE(Fs.x() < 0.0);  // opposes the motion of B relative to A
    REQUIRE(r.slipped == (Ks * u > limit * (1 + 1e-12)));
  }
  const double slip = u - limit / Ks;
  CHECK(work == Approx(limit * slip).epsilon(1e-6));
}

TEST_CASE("rigid rotation of a touching pair rotates the forces and makes none", "[contact][bond]") {
  // Exact rigid-body kinematics about a generic axis through the pair centre.
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  const double Omega = 100.0, dt = (M_PI / 2) / Omega / 1000;  // 90 degrees in 1000 steps
  const double d = 2 * R - 1e-6;
  const Vec3 e0 = Vec3(1, -0.5, 0.0).normalized();
  auto pos = [&](double t, double sign) {
    return Eigen::AngleAxisd(Omega * t, axis) * (sign * 0.5 * d * e0);
  };
  const Vec3 w = Omega * axis;
  // Initial in-plane shear force and bond state.
  Vec3 Fs = (axis - axis.dot(e0) * e0).normalized() * 2.0;
  ParallelBond pb;
  pb.R = R, pb.kn = 7.78e13, pb.ks = pb.kn / 1.9;
  pb.Fn = 3.0, pb.Mt = 1e-4;
  pb.Fs = e0.cross(axis).normalized() * 1.5;
  pb.Mb = (axis - axis.dot(e0) * e0).normalized() * 2e-4;
  const Vec3 Fs0 = Fs, bFs0 = pb.Fs, Mb0 = pb.Mb;
  Vec3 n_old = e0;
  const double Kn = 1e7, Ks = 5e6;
  double Fn = 0.0;
  for (int step = 1; step <= 1000; ++step) {
    const double t = step * dt;
    const Vec3 xa = pos(t, -1), xb = pos(t, 1);
    const ContactKinematics k = contact_kinematics(xa, xb, R, R, w.cross(xa), w.cross(xb), w, w, dt, n_old);
    Fn = linear_contact(Kn, Ks, 0.6, k, false, false, Fs).Fn;
    pb.update(k, pb.section());
    n_old = k.n;
  }
  const Eigen::AngleAxisd rot(M_PI / 2, axis);
  CHECK(Fn == Approx(Kn * 1e-6).epsilon(1e-9));
  CHECK(Fs.norm() == Approx(Fs0.norm()).epsilon(1e-9));
  CHECK((Fs - rot * Fs0).norm() < 1e-5 * Fs0.norm());
  CHECK(pb.Fn == Approx(3.0).epsilon(1e-9));
  CHECK(pb.Mt == Approx(1e-4).epsilon(1e-9));
  CHECK((pb.Fs - rot * bFs0).norm() < 1e-5 * bFs0.norm());
  CHECK((pb.Mb - rot * Mb0).norm() < 1e-5 * Mb0.norm());
  // An unloaded unbonded pair gains no shear force at all.
  Vec3 zero = Vec3::Zero();
  n_old = e0;
  for (int step = 1; step <= 1000; ++step) {
    const double t = step * dt;
    const Vec3 xa = pos(t, -1), xb = pos(t, 1);
    const ContactKinematics k = contact_kinematics(xa, xb, R, R, w.cross(xa), w.cross(xb), w, w, dt, n_old);
    linear_contact(Kn, Ks, 0.6, k, step == 1, false, zero);
    n_old = k.n;
  }
  CHECK(zero.norm() < 1e-12);
}

// SPDX-License-Identifier: MIT
// Parallel bond (Potyondy & Cundall 2004) against analytic results (physics.md 4): failure in
// tension from force and bending, in shear from force and twist, and the bending stiffness.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

struct BondedPair {
  Simulation s;
  Index a, b;
  BondedPair() {
    thesis_material(s);
    a = add_ball(s, Vec3(0, 0, 0), R, true);
    b = add_ball(s, Vec3(2 * R, 0, 0), R, true);
    s.timestep.fixed = true, s.timestep.value = 1e-8;
    s.prepare();
    REQUIRE(s.install_bonds(1e-6) == 1);
  }
  const ParallelBond& bond() const { return s.bonds[0]; }
  /// Cycle until the bond breaks; returns the number of steps taken.
  int run_to_break(int max_steps) {
    for (int k = 1; k <= max_steps; ++k) {
      s.cycle();
      if (!s.cracks.empty()) return k;
    }
    return -1;
  }
};
}  // namespace

TEST_CASE("bond geometry and stiffness follow the micro-parameters", "[bond]") {
  BondedPair p;
  const ParallelBond& pb = p.bond();
  CHECK(pb.R == Approx(R));
  CHECK(pb.kn == Approx(38.9e9 / (2 * R)));
  CHECK(pb.ks == Approx(pb.kn / 1.9));
  // physics.md 3: equal-ball pair, kn_bar A = pi/2 lambda^2 R Ec_bar; Kn = 2 R Ec.
  CHECK(pb.kn * pb.area() == Approx(0.5 * M_PI * R * 38.9e9));
  CHECK(0.5 * p.s.balls.kn[0] == Approx(2 * R * 37.9e9));
}

TEST_CASE("a bond pulled apart breaks in tension when kn_bar u reaches sigma_c", "[bond]") {
  BondedPair p;
  const double u_star = 156e6 / p.bond().kn;  // separation at failure
  const double du = u_star / 1000;
  p.s.balls.v[p.b] = Vec3(du / p.s.dt, 0, 0);
  const int k = p.run_to_break(2000);
  REQUIRE(k > 0);
  REQUIRE(p.s.cracks.size() == 1);
  const Crack& c = p.s.cracks[0];
  CHECK(c.mode == CrackMode::Tension);
  CHECK(c.sigma >= 156e6);
  CHECK(c.sigma == Approx(156e6).epsilon(2e-3));
  CHECK(k * du == Approx(u_star).epsilon(2e-3));
  CHECK(c.x.x() == Approx(R).margin(u_star));
  CHECK(!p.bond().intact);
  CHECK(p.bond().Fn == 0.0);
}

TEST_CASE("bending moment = kn_bar I theta and a bent bond breaks in tension at kn_bar R theta = sigma_c", "[bond]") {
  BondedPair p;
  const double theta_star = 156e6 / (p.bond().kn * R);
  const double dth = theta_star / 1000;
  const double w = dth / p.s.dt;
  p.s.balls.w[p.a] = Vec3(0, -0.5 * w, 0), p.s.balls.w[p.b] = Vec3(0, 0.5 * w, 0);
  for (int k = 1; k <= 500; ++k) p.s.cycle();
  CHECK(p.bond().Mb.norm() == Approx(p.bond().kn * p.bond().I() * 500 * dth).epsilon(1e-9));
  CHECK(p.bond().Mb.y() < 0.0);  // restoring moment on B
  CHECK(p.bond().Fs.norm() < 1e-9 * p.bond().kn * p.bond().area() * R);  // no shear from pure bending
  const int k = p.run_to_break(1000);
  REQUIRE(k > 0);
  CHECK(p.s.cracks[0].mode == CrackMode::Tension);
  CHECK((500 + k) * dth == Approx(theta_star).epsilon(2e-3));
}

TEST_CASE("tension from separation and bending adds up: -Fn/A + |Mb| R / I", "[bond]") {
  BondedPair p;
  // Equal rates of u and R theta: failure at u = sigma_c / (2 kn_bar).
  const double u_star = 156e6 / (2 * p.bond().kn);
  const double du = u_star / 1000;
  p.s.balls.v[p.b] = Vec3(du / p.s.dt, 0, 0);
  const double w = du / R / p.s.dt;
  p.s.balls.w[p.a] = Vec3(0, 0, -0.5 * w), p.s.balls.w[p.b] = Vec3(0, 0, 0.5 * w);
  const int k = p.run_to_break(3000);
  REQUIRE(k > 0);
  CHECK(p.s.cracks[0].mode == CrackMode::Tension);
  CHECK(k * du == Approx(u_star).epsilon(3e-3));
}

TEST_CASE("a bond sheared breaks in shear when ks_bar s reaches tau_c", "[bond]") {
  BondedPair p;
  const double s_star = 156e6 / p.bond().ks;
  const double ds = s_star / 1000;
  p.s.balls.v[p.b] = Vec3(0, 0, ds / p.s.dt);
  const int k = p.run_to_break(2000);
  REQUIRE(k > 0);
  const Crack& c = p.s.cracks[0];
  CHECK(c.mode == CrackMode::Shear);
  CHECK(c.tau == Approx(156e6).epsilon(2e-3));
  // The normal tilts by s/d (0.8 %): the shear displacement in the tilting plane lags by O(tilt^2).
  CHECK(k * ds == Approx(s_star).epsilon(3e-3));
  CHECK(c.sigma < 0.05 * 156e6);
}

TEST_CASE("a twisted bond breaks in shear at ks_bar R theta = tau_c", "[bond]") {
  BondedPair p;
  const double theta_star = 156e6 / (p.bond().ks * R);
  const double dth = theta_star / 1000;
  const double w = dth / p.s.dt;
  p.s.balls.w[p.a] = Vec3(-0.5 * w, 0, 0), p.s.balls.w[p.b] = Vec3(0.5 * w, 0, 0);
  for (int k = 1; k <= 400; ++k) p.s.cycle();
  CHECK(std::abs(p.bond().Mt) == Approx(p.bond().ks * p.bond().J() * 400 * dth).epsilon(1e-9));
  const int k = p.run_to_break(1000);
  REQUIRE(k > 0);
  CHECK(p.s.cracks[0].mode == CrackMode::Shear);
  CHECK((400 + k) * dth == Approx(theta_star).epsilon(2e-3));
}

TEST_CASE("bond strengths are drawn per bond from a seeded normal distribution, never negative", "[bond]") {
  Simulation s;
  thesis_material(s);
  s.bond.sigma_c_sd = 35e6, s.bond.tau_c_sd = 35e6;
  s.bond_rng.reseed(42);
  std::vector<double> sig;
  for (int k = 0; k < 20000; ++k) sig.push_back(s.bond_rng.positive_normal(156e6, 35e6));
  double mean = 0, var = 0;
  for (double x : sig) mean += x;
  mean /= sig.size();
  for (double x : sig) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / (sig.size() - 1));
  CHECK(mean == Approx(156e6).epsilon(0.005));  // standard error 0.16 %
  CHECK(sd == Approx(35e6).epsilon(0.02));
  Rng r(1);
  for (int k = 0; k < 10000; ++k) REQUIRE(r.positive_normal(1.0, 2.0) > 0.0);
  Rng r1(9), r2(9);
  for (int k = 0; k < 100; ++k) REQUIRE(r1.normal() == r2.normal());
}

TEST_CASE("bond exclusions: unbonded sphere, box and slab regions, and planes no bond crosses", "[bond]") {
  // A simple cubic lattice of 5 x 5 x 5 touching balls holds 3 n^2 (n - 1) = 300 bonds.
  auto lattice_bonds = [](const std::vector<PairRegion>& ex) {
    Simulation s;
    thesis_material(s);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        for (int k = 0; k < 5; ++k) add_ball(s, Vec3(2 * R * i, 2 * R * j, 2 * R * k), R);
    s.prepare();
    return s.install_bonds(1e-6, ex);
  };
  CHECK(lattice_bonds({}) == 300);
  PairRegion cut;
  cut.kind = PairRegion::Kind::Cut, cut.point = Vec3(0, 0, 3 * R), cut.normal = Vec3::UnitZ();
  CHECK(lattice_bonds({cut}) == 300 - 25);  // every vertical bond between layers 1 and 2
  cut.point = Vec3(4 * R, 4 * R, 3 * R), cut.radius = 2.5 * R;
  CHECK(lattice_bonds({cut}) == 300 - 5);   // only those within the disc
  PairRegion slab;
  slab.kind = PairRegion::Kind::Slab, slab.point = Vec3(0, 0, 4 * R), slab.normal = Vec3::UnitZ(), slab.thickness = R;
  CHECK(lattice_bonds({slab}) == 300 - 40);  // the horizontal bonds of layer 2
  slab.point = Vec3(4 * R, 4 * R, 4 * R), slab.radius = 1.1 * R;
  CHECK(lattice_bonds({slab}) == 300 - 4);   // a disc: the four bonds of layer 2's centre ball
  slab.radius = 2.5 * R;
  CHECK(lattice_bonds({slab}) == 300 - 12);  // the layer-2 bonds whose midpoints lie within 2.5 R of it
  PairRegion sphere;
  sphere.kind = PairRegion::Kind::Sphere, sphere.point = Vec3(4 * R, 4 * R, 4 * R), sphere.radius = 1.1 * R;
  CHECK(lattice_bonds({sphere}) == 300 - 6);  // the six bonds of the centre ball
  PairRegion box;
  box.kind = PairRegion::Kind::Box, box.lo = Vec3(-R, -R, -R), box.hi = Vec3(9 * R, 9 * R, 0.5 * R);
  CHECK(lattice_bonds({box}) == 300 - 40);   // the horizontal bonds of layer 0
  CHECK(lattice_bonds({cut, sphere}) == 300 - 5 - 6 + 1);  // one bond is in both
}

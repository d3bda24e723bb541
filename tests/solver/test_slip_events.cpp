// SPDX-License-Identifier: MIT
// Slip events (Simulation::slip_events; docs/physics.md 13.5) on a hand-built slipping block: a bonded
// simple-cubic block of 6 x 6 x 6 balls clamped between two fixed layers, cut at mid-height by a smooth
// joint. The block is compressed and sheared by u0 with the joint held by friction; then the joint's
// friction is removed, and the upper half slides until the block is free of shear.
//  - The net slip D over the joint (the zone's slip vector per joint contact) is the offset the block held
//    elastically, within 2 %: with no friction the block ends free of shear strain.
//  - The geometric moment mu A D, mu = tau0 H / u the block's shear modulus measured in the sheared state
//    (tau0 the clamps' shear stress, H their distance, u the elastic offset) and A the block's section, is
//    the moment of the clamps' reactions, tau0 A H, within 2 %: a clamped body's stress change integrated
//    over it is its moment (physics.md 13.5).
//  - What the Hazzard-Young sum measures: for a ball set at rest, the forces on it from outside times their
//    contact points sum to the stress integrated over the region its outer contacts enclose (Love's
//    formula), worked here apart from the monitor. Over the joint's two layers (height t = 4R) the change is
//    mu A D t / H, over every free ball (12R) mu A D 12R / H, each within 2 %, and its xz and zx parts agree
//    within 2 %. (In this lattice force balance ties these sums to the clamps' reaction: they check the
//    static state the monitor's sum should reach, not the monitor.)
//  - The slip events' tensors, under both clustering rules: a double couple of the xz plane, the slip's
//    (M_xz the largest component of the largest event). Under the shared-ball rule the joint's contacts
//    share no ball, so the slide comes apart into many events. Under the source-area rule it is one event,
//    whose source balls are the two layers: its M0, the largest over its life, lies between their static
//    sum mu A D t / H and that times the slip's path over its net (the slide overshoots and slips back).
//  - A fast slip is seismic; the same joint sliding at the clamps' slow speed is aseismic: no event, and
//    the zone's fast slip stays 0 while its slip grows.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <functional>

#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::slab_zone;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;
constexpr int kN = 6, kNz = 8;      // layers of kN x kN balls; 0 and kNz - 1 are the clamps
constexpr double kSlipRate = 0.05;  // [m/s]: 5 x the clamps' speed

struct ClampedBlock {
  Simulation s;
  std::vector<Index> top;
  double zj = 0.0;  ///< the joint plane, between layers kNz/2 - 1 and kNz/2

  explicit ClampedBlock(double mu) {
    thesis_material(s, 0.7);
    s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;  // the block holds together
    for (int k = 0; k < kNz; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          const Index b = add_ball(s, Vec3(2 * R * i, 2 * R * j, 2 * R * k), R, k == 0 || k == kNz - 1);
          if (k == kNz - 1) top.push_back(b);
        }
    zj = 2 * R * (kNz / 2 - 0.5);
    s.prepare();
    REQUIRE(s.install_bonds(1e-6) > 0);
    SmoothJoint jt;
    jt.plane.point = Vec3(0, 0, zj), jt.plane.normal = Vec3::UnitZ();
    jt.mu = mu;
    s.joints.push_back(jt);
    REQUIRE(s.install_joints() == contacts());
    s.prepare();
    s.energy.on = true;
    slab_zone(s, Vec3(0, 0, zj), Vec3::UnitZ(), R);
    const double vs = 2500.0;  // [m/s], near the lattice's shear-wave speed
    s.slip_events.on = true;
    s.slip_events.shear_wave_speed = vs;
    s.slip_events.event_duration = 4.0 * R / vs;  // thesis eq 3.17; clustering by shared balls
    s.slip_rate = kSlipRate;
  }
  static int contacts() { return kN * kN; }  // one per upper ball of the joint
  void move_top(const Vec3& v, int steps) {
    for (Index i : top) s.balls.v[i] = v;
    for (int k = 0; k < steps; ++k) s.cycle();
    for (Index i : top) s.balls.v[i].setZero();
  }
  /// Force of the balls on the top clamp [N].
  Vec3 top_reaction() const {
    Vec3 f = Vec3::Zero();
    const auto& pf = s.pair_forces();
    for (std::size_t q = 0; q < s.pairs.size(); ++q) {
      const Pair& p = s.pairs[q];
      if (s.balls.fixed[p.b] && !s.balls.fixed[p.a] && s.balls.x[p.b].z() > zj) f += pf[q];
      if (s.balls.fixed[p.a] && !s.balls.fixed[p.b] && s.balls.x[p.a].z() > zj) f -= pf[q];
    }
    return f;
  }
  double area() const { return kN * kN * 4 * R * R; }
  double height() const { return 2 * R * (kNz - 1); }  // between the clamps' centres
  double inner() const { return 2 * R * (kNz - 2); }   // between the clamps' contacts
  double slab() const { return 4 * R; }  // between the outer contacts of the joint's two layers
  bool in_slab(Index i) const { return std::abs(s.balls.x[i].z() - zj) < 1.5 * R; }  // the joint's two layers
};

/// Love's formula (the mean stress of a ball set times its volume): the sum over the contacts between a
/// free ball of the set and a ball outside it of the force on the set's ball, times the contact point
/// x_A + (R_A - U_n/2) n, worked from the pair forces alone [N m].
Eigen::Matrix3d outer_force_moment(const Simulation& s, const std::function<bool(Index)>& in_set) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  const auto in = [&](Index i) { return !s.balls.fixed[i] && in_set(i); };
  for (std::size_t q = 0; q < s.pairs.size(); ++q) {
    const Pair& p = s.pairs[q];
    if (in(p.a) == in(p.b)) continue;
    const Vec3 l = s.balls.x[p.b] - s.balls.x[p.a];
    const double d = l.norm(), Un = s.balls.R[p.a] + s.balls.R[p.b] - d;
    const Vec3 xc = s.balls.x[p.a] + (s.balls.R[p.a] - 0.5 * Un) * l / d;
    const Vec3 f = in(p.b) ? Vec3(s.pair_forces()[q]) : Vec3(-s.pair_forces()[q]);  // pair forces act on B
    M += f * xc.transpose();
  }
  return M;
}
}  // namespace

TEST_CASE("a clamped block whose joint loses its friction slips by its elastic offset, seismically: mu A D",
          "[slip_events][heavy]") {
  const bool source_area = GENERATE(false, true);
  ClampedBlock b(10.0);
  if (source_area) b.s.slip_events.clustering = AcousticEmission::Clustering::SourceArea;
  b.move_top(Vec3(0, 0, -0.01), 2000);  // compress: the joint must carry a normal force to slip
  const double dt = b.s.dt, x0 = b.s.balls.x[b.top[0]].x();
  const double u0 = 1e-6;
  b.move_top(Vec3(0.01, 0, 0), static_cast<int>(std::lround(u0 / (0.01 * dt))));
  const double u = b.s.balls.x[b.top[0]].x() - x0;  // the clamp's offset
  for (int k = 0; k < 10000; ++k) b.s.cycle();  // to rest, sheared, the joint held
  // the clamp's shear and normal stress on the block: minus the balls' force on it, compression positive
  const double tau0 = -b.top_reaction().x() / b.area(), sigma = b.top_reaction().z() / b.area();
  // the offset the block holds elastically: the clamps' less what the joint slid while its normal force built up
  const int n = ClampedBlock::contacts();
  const double u_el = u - b.s.energy.zone.slip_vector.x() / n;
  const double mu_block = tau0 * b.height() / u_el;
  const double stuck_slip = b.s.energy.zone.slip;
  const Vec3 stuck_vector = b.s.energy.zone.slip_vector;
  REQUIRE(b.s.slip_events.closed.empty());
  REQUIRE(tau0 > 0.0);
  REQUIRE(tau0 < 10.0 * sigma);  // held by friction 10

  const auto slab = [&](Index i) { return b.in_slab(i); };
  const auto every = [](Index) { return true; };
  const Eigen::Matrix3d slab0 = outer_force_moment(b.s, slab), every0 = outer_force_moment(b.s, every);
  b.s.joints[0].mu = 0.0;  // the friction goes
  for (int k = 0; k < 20000; ++k) b.s.cycle();
  b.s.slip_events.close_all();
  const JointZone& z = b.s.energy.zone;
  const Vec3 net = (z.slip_vector - stuck_vector) / n;  // per joint contact: the upper half's slip
  const double D = net.x(), path = (z.slip - stuck_slip) / n;
  const double tau1 = -b.top_reaction().x() / b.area();
  const double mu_AD = mu_block * b.area() * D;
  const Eigen::Matrix3d love_slab = outer_force_moment(b.s, slab) - slab0, love_all = outer_force_moment(b.s, every) - every0;
  const double slab_static = mu_AD * b.slab() / b.height();  // the stress drop tau0 over the two layers
  const auto& events = b.s.slip_events.closed;
  REQUIRE(!events.empty());
  const AEEvent* big = &events[0];
  double slips = 0.0;
  for (const AEEvent& e : events) big = e.M0 > big->M0 ? &e : big, slips += static_cast<double>(e.cracks);
  std::printf("clamped block (%s rule): offset %.4e m (held elastically %.4e m), tau0 %.4e Pa, sigma_n %.4e Pa, mu %.4e Pa; "
              "after the slip tau %.3e Pa, D %.4e m (%.4f of it; y, z %.1e %.1e; path %.4f), fast slip %.4f of the net; "
              "mu A D %.4e N m, clamps' moment %.4e N m; Love's sum, xz (zx): two layers %.4e (%.4e) = %.4f x mu A D t/H, "
              "every free ball %.4e (%.4e) = %.4f x mu A D 12R/H; %zu events, %.0f slips, the largest M0 %.4e N m = %.3f x "
              "mu A D t/H\n",
              source_area ? "source-area" : "shared-ball", u, u_el, tau0, sigma, mu_block, tau1, D, D / u_el, net.y(),
              net.z(), path / u_el, z.fast_slip_vector.x() / n / D, mu_AD, (tau0 - tau1) * b.area() * b.height(),
              -love_slab(0, 2), -love_slab(2, 0), -love_slab(0, 2) / slab_static, -love_all(0, 2), -love_all(2, 0),
              -love_all(0, 2) / (mu_AD * b.inner() / b.height()), events.size(), slips, big->M0, big->M0 / slab_static);
  CHECK(std::abs(tau1) < 0.02 * tau0);        // free of shear
  CHECK(D == Approx(u_el).epsilon(0.02));      // the joint took the offset
  // the clamps' moment is mu A D: (tau0 - tau1) A H against tau0 H / u A D
  CHECK((tau0 - tau1) * b.area() * b.height() == Approx(mu_AD).epsilon(0.02));
  CHECK(std::abs(net.y()) + std::abs(net.z()) < 1e-3 * D);  // along the clamps' offset
  CHECK(z.fast_slip_vector.x() > 0.9 * D * n);  // seismic
  // Love: the force-change sum is the stress drop integrated over the region the outer contacts enclose
  CHECK(-love_slab(0, 2) == Approx(slab_static).epsilon(0.02));
  CHECK(love_slab(2, 0) == Approx(love_slab(0, 2)).epsilon(0.02));  // symmetric: no factor 1/2 from symmetrising
  CHECK(-love_all(0, 2) == Approx(mu_AD * b.inner() / b.height()).epsilon(0.02));
  double largest = 0.0;
  for (double m : big->tensor) largest = std::max(largest, std::abs(m));
  std::printf("  largest event: M_xx %.3e M_yy %.3e M_zz %.3e M_xy %.3e M_xz %.3e M_yz %.3e N m\n", big->tensor[0],
              big->tensor[1], big->tensor[2], big->tensor[3], big->tensor[4], big->tensor[5]);
  CHECK(std::abs(big->tensor[4]) == largest);  // a double couple of the slip's plane
  if (source_area) {  // one event over the two layers: their static sum, or more while the slide overshoots
    CHECK(events.size() == 1);
    CHECK(big->M0 >= slab_static);
    CHECK(big->M0 <= path / u_el * slab_static);
  } else {
    CHECK(events.size() > 1);  // no two contacts share a ball
  }
}

TEST_CASE("the same joint sliding at the clamps' slow speed is aseismic: no event, no fast slip",
          "[slip_events][heavy]") {
  ClampedBlock b(0.3);
  b.move_top(Vec3(0, 0, -0.01), 2000);
  for (Index i : b.top) b.s.balls.v[i] = Vec3(0.01, 0, 0);  // 0.01 m/s, a fifth of the slip rate
  for (int k = 0; k < 15000; ++k) b.s.cycle();
  b.s.slip_events.close_all();
  const JointZone& z = b.s.energy.zone;
  std::printf("slow slide: slip %.4e m over %d contacts, fast slip %.3e m, %zu events\n", z.slip, kN * kN, z.fast_slip,
              b.s.slip_events.closed.size());
  REQUIRE(z.slip > 1e-6 * kN * kN);  // it slid (the clamp travelled 0.01 m/s x 15,000 steps, 3 um)
  CHECK(z.fast_slip == 0.0);
  CHECK(b.s.slip_events.closed.empty());
}

TEST_CASE("slip-event keys: refused without the joint zone or the acoustic-emission monitor, or at a rate <= 0",
          "[slip_events][scene]") {
  const auto error_of = [&](const std::string& monitors) {
    try {
      const Scene scene = parse_scene(bpm::test::two_ball_scene(monitors, true), "scene.toml");
      Simulation sim;
      build_simulation(scene, sim);
      return sim.slip_events.on ? std::string() : std::string("off");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
  };
  const std::string zone = "[monitors.joint_zone]\nshape = \"slab\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
                           "thickness = 1.0e-4\n";
  const std::string ae = "[monitors.acoustic_emission]\nshear_wave_speed = 2500.0\n";
  const auto slip = [](const char* rate) { return std::string("[monitors.slip_events]\nslip_rate = ") + rate + "\n"; };
  const std::string head = "[monitors]\nenergy = true\n";
  CHECK(error_of(head + zone + ae + slip("0.05")).empty());
  CHECK_THAT(error_of(head + ae + slip("0.05")),
             Catch::Contains("monitors.slip_events") && Catch::Contains("needs [monitors.joint_zone]"));
  CHECK_THAT(error_of(head + zone + slip("0.05")),
             Catch::Contains("monitors.slip_events") && Catch::Contains("needs [monitors.acoustic_emission]"));
  CHECK_THAT(error_of(head + zone + ae + slip("0.0")),
             Catch::Contains("monitors.slip_events.slip_rate") && Catch::Contains("allowed > 0"));
  CHECK_THAT(error_of(head + zone + ae + "[monitors.slip_events]\n"),
             Catch::Contains("monitors.slip_events.slip_rate") && Catch::Contains("required"));
}

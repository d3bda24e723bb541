// SPDX-License-Identifier: MIT
// The energy ledger's joint zone (monitor/energy_ledger.hpp; thesis 6.3) against hand-worked pairs: a
// sliding contact's friction is mu F_n x slip and all of it is the zone's, a contact outside the zone
// adds none, a ball rolling on another without slip rolls R* w dt a step and does no friction work,
// and the scene keys are refused with their reasons.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "contact/linear_contact.hpp"
#include "driver/build.hpp"
#include "helpers.hpp"
#include "io/scene.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::slab_zone;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

/// Ball A fixed at the origin, ball B fixed (driven) above it with overlap `overlap`, moving at v and
/// spinning at w; the joint zone a slab of thickness R about the plane z = `zone_z`.
struct DrivenPair {
  Simulation s;
  DrivenPair(const Vec3& v, const Vec3& w, double overlap, double zone_z) {
    thesis_material(s, 0.0);
    add_ball(s, Vec3::Zero(), R, true);
    add_ball(s, Vec3(0, 0, 2 * R - overlap), R, true);
    s.balls.v[1] = v, s.balls.w[1] = w;
    s.timestep.fixed = true, s.timestep.value = 1e-8;
    s.prepare();
    s.energy.on = true;
    slab_zone(s, Vec3(0, 0, zone_z), Vec3::UnitZ(), R);
  }
  double Fn() const { return series(s.balls.kn[0], s.balls.kn[1]) * (2 * R - (s.balls.x[1] - s.balls.x[0]).norm()); }
};
}  // namespace

TEST_CASE("joint zone: a sliding contact's friction is all the zone's, mu F_n x its slip", "[energy][joint_zone]") {
  const double overlap = 1e-6, v = 0.1;  // B slides 1 nm a step over A: 10 um, 0.04 R, in 10,000 steps
  DrivenPair p(Vec3(v, 0, 0), Vec3::Zero(), overlap, R);
  const int steps = 10000;
  double mu_fn_slip = 0.0, slip_before = 0.0;
  for (int k = 0; k < steps; ++k) {
    p.s.cycle();
    mu_fn_slip += 0.6 * p.Fn() * (p.s.energy.zone.slip - slip_before);
    slip_before = p.s.energy.zone.slip;
  }
  const JointZone& z = p.s.energy.zone;
  const double elastic = 0.6 * p.Fn() / series(p.s.balls.ks[0], p.s.balls.ks[1]);
  std::printf("sliding pair: friction %.6e J (zone %.6e, mu F_n slip %.6e), slip %.6e m of %.6e travelled "
              "(elastic %.3e), rolling %.3e m, %lld of %lld slipping\n",
              p.s.energy.friction, z.friction, mu_fn_slip, z.slip, steps * v * 1e-8, elastic, z.rolling,
              static_cast<long long>(z.slipping), static_cast<long long>(z.contacts));
  REQUIRE(p.s.energy.friction > 0.0);
  CHECK(z.friction == p.s.energy.friction);  // the one contact is in the zone
  // (F_n read after each step: it falls by up to 2e-5 of itself a step as B moves away; measured 2e-5)
  CHECK(z.friction == Approx(mu_fn_slip).epsilon(1e-4));
  // It slips by what B travels less the shear spring's final stretch (the normal tilts 0.02 rad; measured 1e-4).
  CHECK(z.slip == Approx(steps * v * 1e-8 - elastic).epsilon(1e-3));
  CHECK(z.rolling == 0.0);  // neither ball spins
  CHECK(z.contacts == 1);
  CHECK(z.slipping == 1);
}

TEST_CASE("joint zone: a contact outside the zone adds nothing to it", "[energy][joint_zone]") {
  DrivenPair p(Vec3(0.1, 0, 0), Vec3(0, 3e3, 0), 1e-6, 3 * R);  // the contact point at z = R, the zone at 3R +- R/2
  for (int k = 0; k < 2000; ++k) p.s.cycle();
  REQUIRE(p.s.energy.friction > 0.0);
  const JointZone& z = p.s.energy.zone;
  CHECK(z.friction == 0.0);
  CHECK(z.slip == 0.0);
  CHECK(z.rolling == 0.0);
  CHECK(z.contacts == 0);
}

TEST_CASE("joint zone: a ball rolling on another without slip rolls R* w dt a step and does no friction work",
          "[energy][joint_zone]") {
  // B's contact point stands still when v = w h, h = B's centre to the contact point (Luding 2008: the
  // rolling velocity R* |w_B - w_A| of two balls of radius R is R/2 |w|).
  const double overlap = 1e-6, v = 0.5, h = R - 0.5 * overlap;
  DrivenPair p(Vec3(v, 0, 0), Vec3(0, v / h, 0), overlap, R);
  const int steps = 1000;  // B rolls 5 um, 0.02 R
  for (int k = 0; k < steps; ++k) p.s.cycle();
  const JointZone& z = p.s.energy.zone;
  const double rolled = steps * 0.5 * R * (v / h) * 1e-8;
  std::printf("rolling pair: rolling %.6e m (R* w t %.6e), slip %.3e m, friction %.3e J\n", z.rolling, rolled, z.slip,
              z.friction);
  CHECK(z.rolling == Approx(rolled).epsilon(1e-9));  // w is normal to the x-z plane the contact normal turns in
  CHECK(z.slip == 0.0);
  CHECK(z.friction == 0.0);
  CHECK(p.s.energy.friction == 0.0);
}

TEST_CASE("joint zone keys: refused without the ledger, or where no pair lies in it", "[joint_zone][scene]") {
  const auto error_of = [&](const std::string& monitors) {
    try {
      const Scene scene = parse_scene(bpm::test::two_ball_scene(monitors, true), "scene.toml");
      Simulation sim;
      build_simulation(scene, sim);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string zone = "[monitors.joint_zone]\nshape = \"slab\"\npoint = [0.0, 0.0, Z]\nnormal = [0.0, 0.0, 1.0]\n"
                           "thickness = 1.0e-4\n";
  const auto with = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  const auto at = [&](const char* z) { return with(zone, "Z", z); };
  CHECK(error_of("[monitors]\nenergy = true\n" + at("0.0")).empty());
  CHECK_THAT(error_of("[monitors]\n" + at("0.0")),
             Catch::Contains("monitors.joint_zone") && Catch::Contains("needs energy = true"));
  CHECK_THAT(error_of("[monitors]\nenergy = true\n" + at("1.0e-3")),
             Catch::Contains("monitors.joint_zone misses the sample"));
  CHECK_THAT(error_of("[monitors]\nenergy = true\n" + with(at("0.0"), "slab", "ring")),
             Catch::Contains("monitors.joint_zone.shape") && Catch::Contains("\"ring\""));
  CHECK_THAT(error_of("[monitors]\nenergy = true\n" + with(at("0.0"), "1.0e-4", "-1e-4")),
             Catch::Contains("monitors.joint_zone.thickness") && Catch::Contains("allowed > 0"));
}

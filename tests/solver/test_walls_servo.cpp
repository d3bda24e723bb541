// SPDX-License-Identifier: MIT
// Walls and the stress servo (physics.md 7).
#include <catch2/catch.hpp>
#include <cmath>

#include "contact/linear_contact.hpp"
#include "genesis/packing.hpp"
#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

Wall plane(const std::string& name, const Vec3& p, const Vec3& n) {
  Wall w;
  w.name = name, w.point = p, w.normal = n.normalized();
  return w;
}
/// One ball between a fixed floor and a servo-controlled top wall of 1 mm^2 loaded area.
void one_ball_column(Simulation& s, const Servo& servo) {
  thesis_material(s, 0.7);
  add_ball(s, Vec3(0, 0, R), R);
  s.walls.push_back(plane("bottom", Vec3::Zero(), Vec3::UnitZ()));
  Wall top = plane("top", Vec3(0, 0, 2 * R + 1e-6), -Vec3::UnitZ());
  top.area = 1e-6;
  top.servo = servo;
  s.walls.push_back(top);
}
}  // namespace

TEST_CASE("finite walls act only over their extent; the cylinder pushes inward", "[wall]") {
  Wall disc = plane("d", Vec3::Zero(), Vec3::UnitZ());
  disc.shape = WallShape::Disc, disc.radius = 1e-3;
  double Un;
  Vec3 n = Vec3::Zero();
  CHECK(disc.touch(Vec3(0.5e-3, 0, 1e-4), R, Un, n));
  CHECK(Un == Approx(R - 1e-4));
  CHECK(!disc.touch(Vec3(1.5e-3, 0, 1e-4), R, Un, n));
  Wall rect = plane("r", Vec3::Zero(), Vec3::UnitZ());
  rect.shape = WallShape::Rectangle, rect.u_axis = Vec3::UnitX(), rect.half_u = 1e-3, rect.half_v = 2e-3;
  CHECK(rect.touch(Vec3(0.9e-3, 1.9e-3, 1e-4), R, Un, n));
  CHECK(n == Vec3::UnitZ());
  CHECK(!rect.touch(Vec3(0.9e-3, 2.3e-3, 1e-4), R, Un, n));  // 0.32 mm from the rim
  REQUIRE(rect.touch(Vec3(0.9e-3, 1.9e-3, -1e-5), R, Un, n));  // behind the face: a plate, its back face
  CHECK(Un == Approx(R - 1e-5));
  CHECK(n == -Vec3::UnitZ());
  REQUIRE(rect.touch(Vec3(0.9e-3, 2.1e-3, -1e-5), R, Un, n));  // behind, beside the rim: the rim
  CHECK(Un == Approx(R - std::hypot(1e-4, 1e-5)).epsilon(1e-12));
  CHECK(!rect.touch(Vec3(0.9e-3, 1.9e-3, -R - 1e-9), R, Un, n));  // more than R behind
  Wall cyl;
  cyl.shape = WallShape::Cylinder, cyl.radius = 1e-3, cyl.normal = Vec3::UnitZ();
  REQUIRE(cyl.touch(Vec3(0.9e-3, 0, 5.0), R, Un, n));
  CHECK(Un == Approx(R - 1e-4));
  CHECK((n - Vec3(-1, 0, 0)).norm() < 1e-12);
  CHECK(!cyl.touch(Vec3(0, 0.5e-3, 0), R, Un, n));
}

TEST_CASE("a ball beside a rectangle's or disc's face touches its rim, the overlap growing from zero", "[wall]") {
  // A ball centre h in front of the plane and e beyond the rim: overlap R - sqrt(e^2 + h^2), normal from the
  // rim point to the centre; at e = 0 the face's R - h, so a ball that crosses the rim meets no jump.
  Wall rect = plane("r", Vec3::Zero(), Vec3::UnitZ());
  rect.shape = WallShape::Rectangle, rect.u_axis = Vec3::UnitX(), rect.half_u = 1e-3, rect.half_v = 2e-3;
  Wall disc = plane("d", Vec3::Zero(), Vec3::UnitZ());
  disc.shape = WallShape::Disc, disc.radius = 1e-3;
  const double h = 1e-4;
  double Un, before = 0.0;
  Vec3 n;
  for (double e : {0.0, 1e-6, 5e-5, 1e-4, 2e-4}) {
    const double expect = R - std::hypot(e, h);
    REQUIRE(rect.touch(Vec3(0.3e-3, 2e-3 + e, h), R, Un, n));  // beside the long edge
    CHECK(Un == Approx(expect).epsilon(1e-12));
    CHECK((n - Vec3(0, e, h) / std::hypot(e, h)).norm() < 1e-12);
    REQUIRE(rect.touch(Vec3(-1e-3 - e, 0.0, h), R, Un, n));  // beside the short edge, u < 0
    CHECK(Un == Approx(expect).epsilon(1e-12));
    CHECK((n - Vec3(-e, 0, h) / std::hypot(e, h)).norm() < 1e-12);
    REQUIRE(disc.touch(Vec3(0.6e-3, 0.8e-3, 0) * (1.0 + e / 1e-3) + Vec3(0, 0, h), R, Un, n));
    CHECK(Un == Approx(expect).epsilon(1e-12));
    CHECK((n - Vec3(0.6 * e, 0.8 * e, h) / std::hypot(e, h)).norm() < 1e-12);
    if (e > 0.0) CHECK(Un < before);
    before = Un;
  }
  // beside the rim, across the plate's plane: R - sqrt(e^2 + z^2) on both sides, no jump at z = 0
  for (double z : {2e-4, 5e-5, 1e-9, -1e-9, -5e-5, -2e-4}) {
    REQUIRE(rect.touch(Vec3(0.3e-3, 2e-3 + 1e-4, z), R, Un, n));
    CHECK(Un == Approx(R - std::hypot(1e-4, z)).epsilon(1e-12));
    CHECK((n - Vec3(0, 1e-4, z) / std::hypot(1e-4, z)).norm() < 1e-12);
  }
  // beside a corner: the distance to the corner
  REQUIRE(rect.touch(Vec3(1e-3 + 6e-5, -2e-3 - 8e-5, h), R, Un, n));
  CHECK(Un == Approx(R - std::sqrt(6e-5 * 6e-5 + 8e-5 * 8e-5 + h * h)).epsilon(1e-12));
  CHECK(!rect.touch(Vec3(1e-3 + 2e-4, -2e-3 - 2e-4, h), R, Un, n));  // 0.3 mm from the corner
}

TEST_CASE("a cylinder moved along its velocity presses a ball as a curved jaw, its stress over its stated area",
          "[wall]") {
  // A fixed ball at the origin touching, from inside, a cylinder of radius 3R about the z axis through
  // (-2R, 0, 0), whose surface at x = R the ball meets; the cylinder moves at -x, into the ball. The
  // overlap is the cylinder's displacement |d|, the force on it k |d| along +x (k the ball-wall series
  // stiffness), its stress k |d| / A, and the work it does on the ball, the ledger's boundary work,
  // k d^2 / 2 (the contact's strain energy).
  Simulation s;
  thesis_material(s, 0.7);
  add_ball(s, Vec3::Zero(), R, true);
  Wall jaw;
  jaw.name = "jaw", jaw.shape = WallShape::Cylinder, jaw.normal = Vec3::UnitZ();
  jaw.point = Vec3(-2.0 * R, 0.0, 0.0), jaw.radius = 3.0 * R, jaw.height = 2.0 * R, jaw.area = 1.0e-7;
  jaw.velocity = Vec3(-1.0e-3, 0.0, 0.0);
  s.walls.push_back(jaw);
  s.energy.on = true;
  s.timestep.fixed = true, s.timestep.value = 1.0e-8;  // a fixed ball alone sets no step
  s.prepare();
  for (int k = 0; k < 10000; ++k) s.cycle();
  const Wall& w = s.walls[0];
  const double d = -w.displacement.x(), k = series(s.balls.kn[0], s.balls.kn[0]);
  CHECK(d == Approx(10000 * 1.0e-3 * 1.0e-8).epsilon(1e-9));
  // The force is the last cycle's, two or three steps behind d: 1e-4 of it each.
  CHECK(w.force.x() == Approx(k * d).epsilon(5e-4));
  CHECK(std::abs(w.force.y()) < 1e-12 * k * d);
  CHECK(w.stress == Approx(w.normal_force / 1.0e-7).epsilon(1e-12));
  CHECK(w.normal_force == Approx(w.force.norm()).epsilon(1e-12));
  CHECK(s.energy.boundary == Approx(0.5 * k * d * d).epsilon(1e-3));
}

TEST_CASE("servo on a one-ball column reaches the target stress within 1 % without overshoot", "[servo]") {
  Simulation s;
  one_ball_column(s, Servo{true, 1e6, 0.5, 0.05, 0});
  s.prepare();
  double max_stress = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.cycle();
    max_stress = std::max(max_stress, s.walls[1].stress);
  }
  CHECK(s.walls[1].stress == Approx(1e6).epsilon(0.01));
  CHECK(max_stress < 1.01e6);
  // The fixed wall sees the same force: the ball is in equilibrium.
  CHECK(s.walls[0].normal_force == Approx(1.0).epsilon(0.01));
}

TEST_CASE("cylinder servo holds 10 MPa within 1 % while platens compress a bonded sample", "[servo][slow]") {
  Simulation s;
  thesis_material(s, 0.7);
  s.bond.sigma_c_sd = s.bond.tau_c_sd = 35e6;
  const double rc = 1.0e-3, h = 2.0e-3;
  Wall cyl;
  cyl.name = "cylinder", cyl.shape = WallShape::Cylinder, cyl.radius = rc, cyl.normal = Vec3::UnitZ();
  cyl.height_from[0] = "top", cyl.height_from[1] = "bottom";
  s.walls.push_back(cyl);
  Wall top = plane("top", Vec3(0, 0, 0.5 * h), -Vec3::UnitZ());
  top.area_from = "cylinder";
  Wall bottom = plane("bottom", Vec3(0, 0, -0.5 * h), Vec3::UnitZ());
  bottom.area_from = "cylinder";
  s.walls.push_back(top), s.walls.push_back(bottom);
  PackingSpec ps;
  ps.region.kind = Region::Kind::Cylinder, ps.region.radius = rc, ps.region.height = h;
  ps.rmin = 0.08e-3, ps.rmax = 0.12e-3, ps.porosity = 0.40, ps.seed = 5;
  ps.stages = 6, ps.steps_per_stage = 300;
  pack_balls(s, ps);
  s.install_bonds(1e-6);
  s.prepare();
  s.walls[0].servo = Servo{true, 10e6, 0.5, 0.5};
  // Confine first, then load axially at 0.02 m/s per platen.
  for (int k = 0; k < 3000; ++k) s.cycle();
  s.walls[1].velocity = Vec3(0, 0, -0.02), s.walls[2].velocity = Vec3(0, 0, 0.02);
  s.walls[1].ramp_steps = s.walls[2].ramp_steps = 500;
  s.walls[1].ramp_start = s.walls[2].ramp_start = s.step;
  double worst = 0.0, axial = 0.0;
  for (int k = 0; k < 6000; ++k) {
    s.cycle();
    worst = std::max(worst, std::abs(s.walls[0].stress - 10e6) / 10e6);
    axial = s.walls[1].stress;
  }
  INFO("largest confinement error " << worst << ", axial stress " << axial);
  CHECK(worst < 0.01);
  CHECK(axial > 10e6);  // the sample carries more than the confinement axially
}

TEST_CASE("a wall servo-controlled for N steps then moves at its ramped velocity", "[servo]") {
  Simulation s;
  one_ball_column(s, Servo{true, 1e6, 0.5, 0.05, 5000});
  s.walls[1].velocity = Vec3(0, 0, -0.01), s.walls[1].ramp_steps = 100, s.walls[1].ramp_start = 5000;
  s.prepare();
  for (int k = 0; k < 5000; ++k) s.cycle();
  CHECK(s.walls[1].stress == Approx(1e6).epsilon(0.01));  // the servo phase reached its target
  for (int k = 0; k < 50; ++k) s.cycle();
  CHECK(s.walls[1].v_now.z() == Approx(-0.01 * 49 / 100.0).epsilon(1e-12));  // half-way up the ramp
  for (int k = 0; k < 100; ++k) s.cycle();
  CHECK(s.walls[1].v_now.z() == Approx(-0.01).epsilon(1e-12));
  CHECK(s.walls[1].stress > 1.5e6);  // now loading past the servo target
}

TEST_CASE("a slowing platen falls to its factor after a window of many cracks and recovers linearly", "[wall]") {
  Simulation s;
  thesis_material(s);
  add_ball(s, Vec3(0, 0, 0), 1e-4);
  Wall w;
  w.name = "top", w.point = Vec3(0, 0, 1e-3), w.normal = -Vec3::UnitZ(), w.velocity = Vec3(0, 0, -0.1);
  w.slow.on = true, w.slow.cracks = 3, w.slow.window = 10, w.slow.factor = 0.05, w.slow.recover = 40;
  s.walls.push_back(w);
  s.timestep.fixed = true, s.timestep.value = 1e-8;
  s.prepare();
  auto speed = [&] { return -s.walls[0].v_now.z(); };
  for (int k = 0; k < 15; ++k) s.cycle();
  CHECK(speed() == Approx(0.1));
  for (int k = 0; k < 3; ++k) s.cracks.push_back(Crack{});  // three bonds break in the window of steps 10-20
  while (s.step < 21) s.cycle();
  CHECK(speed() == Approx(0.005));  // from step 20: the factor
  while (s.step < 31) s.cycle();     // a quiet window: a quarter of the way back (window / recover)
  CHECK(speed() == Approx(0.1 * (0.05 + 0.25)));
  for (int k = 0; k < 2; ++k) s.cracks.push_back(Crack{});  // two cracks: under the threshold
  while (s.step < 61) s.cycle();
  CHECK(speed() == Approx(0.1));  // 0.3, 0.55, 0.8, then capped at full speed
}

TEST_CASE("a ball driven across a rectangle's rim or round it meets a force without a jump; the stress takes its "
          "normal share", "[wall]") {
  // A fixed ball driven at 1 m/s past a 2 x 2 mm rectangle: h = 1e-4 m in front of it from 3e-4 m beyond its
  // rim onto its face, or 1e-4 m beyond the rim from 3e-4 m behind the plate's plane to in front of it. The
  // overlap changes by at most v dt a step, so the force by at most k v dt; a face acting on the centres its
  // outline covers, and only in front, jumped by k (R - h) as the centre crossed the rim, or by about k R as
  // it crossed the plane.
  const bool across = GENERATE(true, false);
  Simulation s;
  thesis_material(s, 0.7);
  const double h = 1e-4;
  add_ball(s, across ? Vec3(0.0, 1e-3 + 3e-4, h) : Vec3(0.0, 1e-3 + 1e-4, -3e-4), R, true);
  s.balls.v[0] = across ? Vec3(0.0, -1.0, 0.0) : Vec3(0.0, 0.0, 1.0);
  Wall rect = plane("r", Vec3::Zero(), Vec3::UnitZ());
  rect.shape = WallShape::Rectangle, rect.u_axis = Vec3::UnitX(), rect.half_u = 1e-3, rect.half_v = 1e-3;
  rect.area = 1e-6;
  s.walls.push_back(rect);
  s.timestep.fixed = true, s.timestep.value = 1.0e-8;
  s.prepare();
  const double k = series(s.balls.kn[0], s.balls.kn[0]), step = 1.0 * 1.0e-8;
  double before = 0.0, largest_jump = 0.0, edge_share = -1.0;
  for (int n = 0; n < 40000; ++n) {
    s.cycle();
    const Wall& w = s.walls[0];
    largest_jump = std::max(largest_jump, std::abs(w.force.norm() - before));
    before = w.force.norm();
    CHECK(w.normal_force == Approx(-w.force.dot(w.normal)).epsilon(1e-12).margin(1e-15));
    if (n == 20000) edge_share = w.normal_force / w.force.norm();  // half way: on the rim
  }
  CHECK(largest_jump <= 1.001 * k * step);
  if (across) {
    CHECK(before == Approx(k * (R - h)).epsilon(1e-9));           // on the face at the end
    CHECK(edge_share == Approx(h / std::hypot(1e-4, h)).epsilon(1e-3));
  } else {
    CHECK(before == Approx(k * (R - std::hypot(1e-4, 1e-4))).epsilon(1e-3));  // 1e-4 in front at the end
    CHECK(edge_share == Approx(-1e-4 / std::hypot(1e-4, 1e-4)).epsilon(1e-3));  // 1e-4 behind: pushed back
  }
}

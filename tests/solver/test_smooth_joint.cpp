// SPDX-License-Identifier: MIT
// Smooth-joint contact model (Mas Ivars et al. 2011; physics.md 9) against analytic results: a
// block on an inclined joint sticks or slides with g (sin theta - mu cos theta), the joint normal
// from dip and dip direction, which pairs join, dilation, bonded-joint failure, the energy budget
// of a slide, checkpoints, and the scene keys.
#include <omp.h>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "helpers.hpp"
#include "driver/run.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::two_ball_scene;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;
constexpr double kDeg = M_PI / 180.0;
// Gravity of the block tests: large so that a slide takes thousands of steps, not millions;
// the analytic acceleration g (sin theta - mu cos theta) scales with it.
constexpr double kG = 1e5;

/// A free bonded block of 3 x 3 x 2 balls on a fixed bonded base of 10 x 5 balls (simple cubic,
/// touching), the joint plane between them; the whole lattice tilted by theta about y, so the
/// joint dips at theta and the block slides along `down` under vertical gravity.
struct InclinedBlock {
  Simulation s;
  std::vector<Index> block;
  Vec3 down;  ///< down-dip unit vector in the joint plane

  InclinedBlock(double theta, double mu) {
    thesis_material(s, 0.7);
    s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;  // the block and base hold together
    const Eigen::AngleAxisd tilt(theta, Vec3::UnitY());
    for (int i = -2; i < 8; ++i)
      for (int j = -1; j < 4; ++j) add_ball(s, tilt * Vec3(2 * R * i, 2 * R * j, -R), R, true);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 2; ++k) block.push_back(add_ball(s, tilt * Vec3(2 * R * i, 2 * R * j, R + 2 * R * k), R));
    s.gravity = Vec3(0, 0, -kG);
    down = tilt * Vec3::UnitX();
    s.prepare();
    REQUIRE(s.install_bonds(1e-6) > 0);
    SmoothJoint j;
    j.plane.point = Vec3::Zero(), j.plane.normal = tilt * Vec3::UnitZ();
    j.mu = mu;
    s.joints.push_back(j);
    REQUIRE(s.install_joints() == 9);  // one per bottom ball of the block
    s.prepare();
  }
  double weight() const { return static_cast<double>(block.size()) * s.balls.mass[block[0]] * kG; }
  Vec3 centroid() const {
    Vec3 c = Vec3::Zero();
    for (Index i : block) c += s.balls.x[i];
    return c / static_cast<double>(block.size());
  }
  Vec3 velocity() const {
    Vec3 v = Vec3::Zero();
    for (Index i : block) v += s.balls.v[i];
    return v / static_cast<double>(block.size());
  }
  /// Least-squares slope of the down-dip velocity over `steps` cycles [m/s^2].
  double acceleration(int steps) {
    double st = 0, sv = 0, stt = 0, stv = 0;
    for (int k = 0; k < steps; ++k) {
      s.cycle();
      const double t = s.time, v = velocity().dot(down);
      st += t, sv += v, stt += t * t, stv += t * v;
    }
    return (steps * stv - st * sv) / (steps * stt - st * st);
  }
};

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "scene.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a block on a joint dipping at theta sticks when tan theta < mu", "[smooth_joint]") {
  const double theta = 15 * kDeg, mu = 0.4;  // tan theta = 0.268
  InclinedBlock b(theta, mu);
  const Vec3 x0 = b.centroid();
  for (int k = 0; k < 3000; ++k) b.s.cycle();  // settle onto the joint, damped
  b.s.damping = 0.0;
  double u_first = 0.0, u_second = 0.0;  // largest down-dip displacement in each half of the window
  for (int k = 0; k < 6000; ++k) {
    b.s.cycle();
    double& u = k < 3000 ? u_first : u_second;
    u = std::max(u, std::abs((b.centroid() - x0).dot(b.down)));
  }
  const double u_max = std::max(u_first, u_second);
  // Static shear displacement of the joint: the block's weight along the dip over 9 k_s A.
  const JointContact& jc = b.s.joint_contacts[0];
  const double u_el = b.weight() * std::sin(theta) / (9 * jc.ks * jc.area());
  std::printf("block at 15 deg, mu 0.4: largest down-dip displacement %.3e m, elastic joint shear %.3e m (%.2f x)\n",
              u_max, u_el, u_max / u_el);
  // Sticking: the displacement stays at the elastic scale (joint shear plus the rolling of the
  // balls on it, which the spring sees at the contact point) and does not grow: a slide would
  // move on as t^2.
  std::printf("  first half %.3e m, second half %.3e m\n", u_first, u_second);
  CHECK(u_max < 10 * u_el);
  CHECK(u_second < 1.1 * u_first);
  CHECK(std::abs(b.velocity().dot(b.down)) * b.s.time < 10 * u_el);
}

TEST_CASE("a block on a joint dipping at theta slides with g (sin theta - mu cos theta) when tan theta > mu",
          "[smooth_joint]") {
  const double theta = 30 * kDeg, mu = 0.4;  // tan theta = 0.577
  InclinedBlock b(theta, 1.0);
  for (int k = 0; k < 3000; ++k) b.s.cycle();  // settle, held by friction 1.0
  b.s.joints[0].mu = mu;
  b.s.damping = 0.0;
  const Vec3 x0 = b.centroid();
  const std::int64_t builds = b.s.neighbors.builds;
  const double a = b.acceleration(8000);
  const double a_exact = kG * (std::sin(theta) - mu * std::cos(theta));
  const double slid = (b.centroid() - x0).dot(b.down);
  std::printf("block at 30 deg, mu 0.4: acceleration %.8g m/s^2, analytic %.8g (relative %+.2e), slid %.3f R\n", a,
              a_exact, a / a_exact - 1, slid / R);
  CHECK(a == Approx(a_exact).epsilon(0.02));
  // It slid far enough for new pairs with the base balls ahead: they joined the joint, and no
  // pair across it has a linear contact.
  REQUIRE(slid > 0.8 * R);
  CHECK(b.s.neighbors.builds > builds);
  CHECK(b.s.joint_contacts.size() > 9);
  for (const Pair& p : b.s.pairs) {
    const bool across = b.s.balls.fixed[p.a] != b.s.balls.fixed[p.b];
    REQUIRE(across == (p.joint >= 0));
  }
}

TEST_CASE("joint normal from dip and dip direction; only pairs across the joint disc join it", "[smooth_joint]") {
  // physics.md 9: n = (sin dip sin dd, sin dip cos dd, cos dip), x east, y north, z up: normal to
  // the strike line (azimuth dd - 90) and to the dip line (azimuth dd, plunging at dip).
  for (double dip : {0.0, 27.0, 63.0, 90.0})
    for (double dd : {0.0, 45.0, 130.0, 300.0}) {
      const Vec3 n = joint_normal(dip * kDeg, dd * kDeg);
      const double p = dip * kDeg, d = dd * kDeg;
      const Vec3 strike(std::sin(d - M_PI / 2), std::cos(d - M_PI / 2), 0.0);
      const Vec3 dip_line(std::cos(p) * std::sin(d), std::cos(p) * std::cos(d), -std::sin(p));
      CHECK(n.norm() == Approx(1.0).epsilon(1e-12));
      CHECK(std::abs(n.dot(strike)) < 1e-12);
      CHECK(std::abs(n.dot(dip_line)) < 1e-12);
      CHECK(n.z() >= -1e-15);
    }
  // The scene keys give the same normal.
  const Scene sc = parse_scene(two_ball_scene("[[joints]]\ntype = \"plane\"\ncentre = [0.0, 0.0, 0.0]\ndip = 63.0\n"
                                           "dip_direction = 130.0\nmu = 0.2\n"),
                               "scene.toml");
  REQUIRE(sc.joints.size() == 1);
  CHECK((sc.joints[0].plane.normal - joint_normal(63 * kDeg, 130 * kDeg)).norm() < 1e-15);

  // Pairs: across inside the disc, across outside it, and side by side (same side).
  Simulation s;
  thesis_material(s);
  const Index a0 = add_ball(s, Vec3(0, 0, -R), R), b0 = add_ball(s, Vec3(0, 0, R), R);        // across, inside
  const Index a1 = add_ball(s, Vec3(8 * R, 0, -R), R), b1 = add_ball(s, Vec3(8 * R, 0, R), R);  // across, outside
  const Index c0 = add_ball(s, Vec3(0, 6 * R, R), R), c1 = add_ball(s, Vec3(2 * R, 6 * R, R), R);  // same side
  s.prepare();
  REQUIRE(s.install_bonds(1e-6) == 3);
  SmoothJoint j;
  j.plane.point = Vec3::Zero(), j.plane.normal = -Vec3::UnitZ(), j.plane.radius = 3 * R;  // normal against A -> B
  j.mu = 0.2;
  s.joints.push_back(j);
  CHECK(s.install_joints() == 1);
  for (const Pair& p : s.pairs) {
    INFO("pair " << p.a << "-" << p.b);
    if (p.a == a0 && p.b == b0) {
      REQUIRE(p.joint >= 0);
      CHECK(p.bond == -1);  // its parallel bond is deleted
      CHECK((s.joint_contacts[p.joint].n - Vec3::UnitZ()).norm() < 1e-15);  // oriented from A to B
    } else {
      CHECK(p.joint == -1);
      CHECK(p.bond >= 0);
      CHECK(((p.a == a1 && p.b == b1) || (p.a == c0 && p.b == c1)));
    }
  }
  CHECK(s.bonds.size() == 2);
}

TEST_CASE("a pair new to the Verlet list joins the joint and pushes along the joint normal only", "[smooth_joint]") {
  Simulation s;
  thesis_material(s);
  // B comes down along -z onto A across the joint z = 0.8 R; at touch their line of centres is
  // 30 degrees off the joint normal z, along which a linear contact would push.
  const Vec3 touch = 2 * R * Vec3(std::sin(30 * kDeg), 0, std::cos(30 * kDeg));
  const Index a = add_ball(s, Vec3::Zero(), R, true);
  const Index b = add_ball(s, touch + 3 * R * Vec3::UnitZ(), R, true);
  const double speed = 0.5;
  s.balls.v[b] = Vec3(0, 0, -speed);
  SmoothJoint j;
  j.plane.point = Vec3(0, 0, 0.8 * R);
  j.mu = 0.2, j.kn = 1e14, j.ks = 5e13;
  s.joints.push_back(j);
  s.timestep.fixed = true, s.timestep.value = 1e-7;
  s.prepare();
  CHECK(s.install_joints() == 0);  // not yet in the list
  int steps = 0;
  double gap = 0.0;  // at the positions of the last force pass
  while (s.pairs.empty() && steps < 100000) gap = (s.balls.x[b] - s.balls.x[a]).norm() - 2 * R, s.cycle(), ++steps;
  REQUIRE(s.pairs.size() == 1);
  REQUIRE(s.pairs[0].joint >= 0);
  // It joined with the gap it had.
  CHECK(gap > 0.0);
  CHECK(s.joint_contacts[0].Un == Approx(-gap).epsilon(1e-9));
  const int joined_at = steps;
  while (s.pair_forces()[0].norm() == 0.0 && steps < 100000) s.cycle(), ++steps;
  for (int k = 0; k < 200; ++k) s.cycle(), ++steps;
  const Vec3 F = s.pair_forces()[0];
  const JointContact& jc = s.joint_contacts[0];
  REQUIRE(jc.Fn() > 0.0);
  CHECK((F - jc.Fn() * Vec3::UnitZ()).norm() < 1e-12 * F.norm());  // along n_j, no shear
  CHECK(s.pairs[0].Fs.norm() == 0.0);                              // no linear contact
  // F_n = k_n A U_n, U_n = -gap at joining plus the approach along n_j since.
  const double Un = -gap + (steps - joined_at) * speed * s.dt;
  CHECK(jc.Fn() == Approx(j.kn * jc.area() * Un).epsilon(1e-9));
}

TEST_CASE("dilation: the normal force grows by k_n A tan psi per unit slip", "[smooth_joint]") {
  SmoothJoint j;
  j.mu = 0.3, j.dilation = 10 * kDeg;
  JointContact jc;
  jc.n = Vec3::UnitZ(), jc.R = R, jc.kn = 7.78e13, jc.ks = 4.1e13, jc.Un = 1e-6;
  const double knA = jc.kn * jc.area(), ksA = jc.ks * jc.area();
  const double Fn0 = jc.Fn();
  const Vec3 du(2e-9, 1e-9, 0.0);  // shear only
  double u = 0.0;
  int slipping = 0;
  for (int k = 0; k < 2000; ++k) {
    const SmoothJointStep r = jc.update(j, du);
    u += du.norm();
    slipping += r.slip_work != 0.0;
  }
  REQUIRE(slipping > 1000);
  const double slip = u - jc.Fs.norm() / ksA;  // total shear displacement less its elastic part
  const double rate = (jc.Fn() - Fn0) / slip;
  std::printf("dilation 10 deg: dF_n/slip %.10e N/m, k_n A tan psi %.10e N/m (relative %+.2e)\n", rate,
              knA * std::tan(j.dilation), rate / (knA * std::tan(j.dilation)) - 1);
  CHECK(rate == Approx(knA * std::tan(j.dilation)).epsilon(1e-6));
  // On the slip limit of the normal force before the last step's dilation (1e-3 below F_n now).
  CHECK(jc.Fs.norm() == Approx(j.mu * jc.Fn()).epsilon(1e-3));
  CHECK((jc.Fs.normalized() + du.normalized()).norm() < 1e-12);  // opposing the slip
  // Without dilation the normal force stays.
  JointContact flat = jc;
  flat.Un = 1e-6, flat.Fs.setZero();
  j.dilation = 0.0;
  for (int k = 0; k < 2000; ++k) flat.update(j, du);
  CHECK(flat.Fn() == Fn0);
}

TEST_CASE("a bonded joint breaks in tension at -F_n/A = sigma_c and in shear at c + sigma tan phi", "[smooth_joint]") {
  const double sigma_c = 20e6, c = 30e6, phi = 35 * kDeg;
  auto pair = [&](Simulation& s) {
    thesis_material(s);
    add_ball(s, Vec3(0, 0, -R), R, true);
    add_ball(s, Vec3(0, 0, R), R, true);
    s.timestep.fixed = true, s.timestep.value = 1e-8;
    s.prepare();
    REQUIRE(s.install_bonds(1e-6) == 1);
    SmoothJoint j;
    j.plane.normal = joint_normal(20 * kDeg, 0.0);  // inclined to the line of centres
    j.mu = 0.5, j.bonded = true, j.sigma_c = sigma_c, j.cohesion = c, j.friction_angle = phi;
    s.joints.push_back(j);
    REQUIRE(s.install_joints() == 1);
    REQUIRE(s.joint_contacts[0].bonded);
    s.prepare();
  };
  SECTION("tension") {
    Simulation s;
    pair(s);
    const JointContact& jc = s.joint_contacts[0];  // no list rebuild moves it: the balls move by < 1e-3 R
    const double u_star = sigma_c / jc.kn, du = u_star / 999.5;  // no step lands on u* itself
    s.balls.v[1] = jc.n * (du / s.dt);  // opening along the joint normal
    int k = 0;
    while (s.cracks.empty() && k < 2000) s.cycle(), ++k;
    REQUIRE(s.cracks.size() == 1);
    const Crack& cr = s.cracks[0];
    std::printf("bonded joint in tension: broke after %d increments of u*/999.5, sigma %.6e Pa\n", k, cr.sigma);
    CHECK(cr.mode == CrackMode::Tension);
    // Within one step's increment: at the first step where k_n u reaches sigma_c.
    CHECK(k * du >= u_star);
    CHECK((k - 1) * du < u_star);
    CHECK(cr.sigma >= sigma_c);
    CHECK(cr.sigma < sigma_c + jc.kn * du);
    CHECK(cr.energy == Approx(0.5 * cr.Fn * cr.Fn / (jc.kn * jc.area())).epsilon(1e-9));
    CHECK(!jc.bonded);
    s.cycle();
    CHECK(s.pair_forces()[0].norm() == 0.0);
  }
  SECTION("shear under compression") {
    Simulation s;
    pair(s);
    const JointContact& jc = s.joint_contacts[0];
    const double sigma_n = 10e6;  // compress to sigma_n, then shear
    const double un = sigma_n / jc.kn, dn = un / 200;
    s.balls.v[1] = -jc.n * (dn / s.dt);
    for (int k = 0; k < 200; ++k) s.cycle();
    REQUIRE(jc.Fn() / jc.area() == Approx(sigma_n).epsilon(1e-9));
    const double tau_c = c + sigma_n * std::tan(phi);
    const double s_star = tau_c / jc.ks, ds = s_star / 999.5;
    const Vec3 t = jc.n.cross(Vec3::UnitY()).normalized();
    s.balls.v[1] = t * (ds / s.dt);
    int k = 0;
    while (s.cracks.empty() && k < 2000) s.cycle(), ++k;
    REQUIRE(s.cracks.size() == 1);
    const Crack& cr = s.cracks[0];
    std::printf("bonded joint in shear: broke after %d increments of s*/999.5, tau %.6e Pa (c + sigma tan phi %.6e)\n", k,
                cr.tau, tau_c);
    CHECK(cr.mode == CrackMode::Shear);
    CHECK(k * ds >= s_star);
    CHECK((k - 1) * ds < s_star);
    CHECK(cr.tau >= tau_c);
    CHECK(cr.tau < tau_c + jc.ks * ds);
    // Unbonded now, forces kept: the normal force stays and the shear force drops to mu F_n.
    CHECK(!jc.bonded);
    CHECK(jc.Fn() / jc.area() == Approx(sigma_n).epsilon(1e-9));
    CHECK(jc.Fs.norm() == Approx(0.5 * jc.Fn()).epsilon(1e-12));
  }
}

TEST_CASE("energy ledger closes while a block slides on a joint; friction = mu N x slip", "[smooth_joint][energy]") {
  const double theta = 30 * kDeg, mu = 0.4;
  InclinedBlock b(theta, 1.0);
  for (int k = 0; k < 3000; ++k) b.s.cycle();
  b.s.joints[0].mu = mu;
  b.s.damping = 0.0;
  b.s.energy.on = true;
  // The joint zone: a slab R thick about the joint plane holds its 9 contacts, no other (at +-R from it).
  bpm::test::slab_zone(b.s, Vec3::Zero(), b.s.joints[0].plane.normal, R);
  const JointZone& zone = b.s.energy.zone;
  const Vec3 x0 = b.centroid();
  for (int k = 0; k < 8000; ++k) b.s.cycle();
  const EnergyLedger& e = b.s.energy;
  const double slid = (b.centroid() - x0).dot(b.down);
  const double friction = mu * b.weight() * std::cos(theta) * slid;
  std::printf("sliding block: body work %.5e J, kinetic %.4e, strain %.3e, friction %.5e (mu N slip %.5e, %+.3f %%), "
              "lost %.2e, residual %.2e of the body work\n",
              e.body, e.kinetic, e.contact_strain + e.bond_strain, e.friction, friction, 100 * (e.friction / friction - 1),
              e.lost_contact, e.residual() / e.body);
  REQUIRE(e.body > 0.0);
  CHECK(e.boundary == 0.0);  // the base stands still
  CHECK(e.friction == Approx(friction).epsilon(0.01));
  CHECK(std::abs(e.residual()) < 1e-4 * e.body);
  std::printf("sliding block's joint zone: friction %.5e J (%.2e of the ledger's less), slip %.5e m (9 x slid %.5e), rolling %.2e m, %lld contacts\n",
              zone.friction, 1 - zone.friction / e.friction, zone.slip, 9 * slid, zone.rolling, static_cast<long long>(zone.contacts));
  CHECK(zone.friction == Approx(e.friction).epsilon(1e-5));  // all but 2e-6 of it (inside the block) is on the joint
  CHECK(zone.slip == Approx(9 * slid).epsilon(0.01));         // each of its contacts slips as far as the block
  CHECK(zone.contacts == 9);
  CHECK(zone.rolling < 1e-3 * zone.slip);                     // the bonded block slides without turning
}

TEST_CASE("a jointed run resumes from its checkpoint bit-identically and threads do not matter", "[smooth_joint][checkpoint][slow]") {
  const std::string joint =
      "\n[[joints]]\ntype = \"disc\"\ncentre = [1.0e-3, 1.0e-3, 1.0e-3]\nradius = 0.8e-3\ndip = 60.0\n"
      "dip_direction = 90.0\nmu = 0.2\ndilation = 5.0\n";
  const std::string extra = "checkpoint_interval = 400\nsnapshot_interval = 500" + joint;
  const std::string fa = bpm::test::scratch("sj_ck_a.h5"), fb = bpm::test::scratch("sj_ck_b.h5");
  const Scene a = parse_scene(bpm::test::block_scene(fa, 0.09e-3, 0.15e-3, 0.7, 2000, extra, 0.5), "a");
  const Scene b = parse_scene(bpm::test::block_scene(fb, 0.09e-3, 0.15e-3, 0.7, 2000, extra, 0.5), "b");
  REQUIRE(a.joints.size() == 1);
  RunOptions fresh;
  fresh.fresh = true;
  REQUIRE(run_scene(a, fresh).complete);
  RunOptions kill = fresh;
  kill.abandon_at = 1300;
  REQUIRE(!run_scene(b, kill).complete);
  REQUIRE(std::filesystem::exists(checkpoint_path(b)));
  const RunResult r = run_scene(b, RunOptions{});
  CHECK(r.resumed);
  CHECK(r.complete);
  for (const char* name : {"/history/kinetic_energy", "/history/walls/top/stress", "/history/contacts",
                           "/snapshots/000004/position", "/snapshots/000004/velocity"}) {
    INFO(name);
    CHECK(bpm::test::read_dataset(fa, name) == bpm::test::read_dataset(fb, name));
  }
  // The same scene cycled on one and on two threads.
  const int threads = omp_get_max_threads();
  auto run = [&](int n) {
    omp_set_num_threads(n);
    Simulation s;
    build_simulation(a, s);
    for (int k = 0; k < 600; ++k) s.cycle();
    return s;
  };
  const Simulation one = run(1), two = run(2);
  omp_set_num_threads(threads);
  REQUIRE(!one.joint_contacts.empty());
  CHECK(std::memcmp(one.balls.x.data(), two.balls.x.data(), one.balls.x.size() * sizeof(Vec3)) == 0);
  CHECK(one.joint_contacts.size() == two.joint_contacts.size());
}

TEST_CASE("malformed [[joints]] entries are refused with the key, the value and the allowed range", "[smooth_joint][scene]") {
  using Catch::Matchers::Contains;
  const std::string ok = "[[joints]]\ntype = \"disc\"\ncentre = [0.0, 0.0, 0.0]\nradius = 6.0e-3\nnormal = [0.0, 0.0, 1.0]\nmu = 0.2\n";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = ok;
    const auto p = s.find(from);
    REQUIRE(p != std::string::npos);
    return two_ball_scene(s.replace(p, from.size(), to));
  };
  CHECK(error_of(two_ball_scene(ok)).empty());
  std::string e = error_of(with("mu = 0.2", "mu = -0.1"));
  CHECK_THAT(e, Contains("joints[0].mu") && Contains("-0.1") && Contains(">= 0"));
  e = error_of(with("mu = 0.2", "mu = 0.2\ndilation = 95.0"));
  CHECK_THAT(e, Contains("joints[0].dilation") && Contains("95") && Contains("[0, 90) [deg]"));
  e = error_of(with("radius = 6.0e-3", "radius = 0.0"));
  CHECK_THAT(e, Contains("joints[0].radius") && Contains("0") && Contains("> 0 [m]"));
  e = error_of(with("type = \"disc\"", "type = \"sphere\""));
  CHECK_THAT(e, Contains("joints[0].type") && Contains("\"sphere\"") && Contains("\"disc\", \"plane\""));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"));
  CHECK_THAT(e, Contains("joints[0].normal") && Contains("non-zero"));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 1.0]\ndip = 30.0"));
  CHECK_THAT(e, Contains("joints[0].normal") && Contains("dip"));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "dip = 27.0"));
  CHECK_THAT(e, Contains("joints[0].dip_direction") && Contains("missing"));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "dip = 120.0\ndip_direction = 0.0"));
  CHECK_THAT(e, Contains("joints[0].dip") && Contains("120") && Contains("[0, 90] [deg]"));
  e = error_of(with("mu = 0.2", "mu = 0.2\ntensile_strength = 1.0e6"));
  CHECK_THAT(e, Contains("joints[0].tensile_strength") && Contains("bonded = false"));
  e = error_of(with("mu = 0.2", "mu = 0.2\nbonded = true\ncohesion = 1.0e6"));
  CHECK_THAT(e, Contains("joints[0].tensile_strength") && Contains("missing") && Contains("> 0 [Pa]"));
  e = error_of(with("type = \"disc\"", "type = \"plane\""));
  CHECK_THAT(e, Contains("joints[0].radius") && Contains("not allowed") && Contains("\"disc\""));
  e = error_of(with("mu = 0.2", "mu = 0.2\nfriction = 0.3"));
  CHECK_THAT(e, Contains("joints[0].friction") && Contains("not a known key") && Contains("mu"));
  e = error_of(with("mu = 0.2", "mu = 0.2\nks = -1.0"));
  CHECK_THAT(e, Contains("joints[0].ks") && Contains("-1") && Contains("> 0 [Pa/m]"));
  // Without a parallel bond the stiffness has no default.
  e = error_of(two_ball_scene(ok, true));
  CHECK_THAT(e, Contains("joints[0].kn") && Contains("missing"));
  CHECK(error_of(two_ball_scene(ok + "kn = 1e14\nks = 5e13\n", true)).empty());
}

namespace {
/// Two balls touching across a joint whose normal is 45 deg off their centre line, undamped, spinning
/// and pressed together until they part (time-step safety factor `safety`): the energy at the start,
/// the residual's change at the end and its largest change on the way, relative to that energy.
struct SpinningPair {
  double e0, residual_end, residual_max;
  Simulation s;
};
SpinningPair spinning_pair(double safety) {
  Scene sc = parse_scene(two_ball_scene("[[joints]]\ntype = \"plane\"\ncentre = [0.0, 0.0, 0.0]\n"
                                     "normal = [0.7071067811865476, 0.0, 0.7071067811865476]\nmu = 10.0\n"
                                     "[monitors]\nenergy = true\n"),
                         "spin");
  sc.timestep.safety = safety;
  SpinningPair p{};
  Simulation& s = p.s;
  build_simulation(sc, s);
  REQUIRE(s.joint_contacts.size() == 1);
  s.damping = 0.0;
  s.balls.v[0] = Vec3(0.0, 0.0, 0.02), s.balls.v[1] = Vec3(0.0, 0.0, -0.02);
  s.balls.w[0] = Vec3(0.0, 300.0, 0.0), s.balls.w[1] = Vec3(200.0, -100.0, 50.0);
  s.prepare();
  p.e0 = s.kinetic_energy();
  s.cycle();  // the first step's increment is not a motion that happened: measure from after it
  const double r1 = s.energy.residual();
  for (int k = 0; k < 16000 / safety; ++k) {  // the same 1.2e-3 s at every safety factor
    s.cycle();
    p.residual_max = std::max(p.residual_max, std::abs(s.energy.residual() - r1) / p.e0);
  }
  p.residual_end = (s.energy.residual() - r1) / p.e0;
  return p;
}
}  // namespace

TEST_CASE("a spinning pair on an oblique joint keeps its energy: the springs see the contact point's motion", "[smooth_joint][energy]") {
  // The joint force acts at the contact point, so its moments work on the spins, and energy closes
  // only if the springs follow that point. Measured: the residual changes by 6.7e-3 of the initial
  // energy over the collision (7.0e-2 with the translation-only increment of physics.md 9).
  SpinningPair p = spinning_pair(0.8);
  const EnergyLedger& e = p.s.energy;
  std::printf("spinning pair on a 45 deg joint: initial %.4e J, kinetic %.4e, lost at parting %.3e, residual change %.2e of it\n",
              p.e0, e.kinetic, e.lost_contact, p.residual_end);
  CHECK(p.s.joint_contacts[0].Fn() == 0.0);  // they have parted
  CHECK(e.friction == 0.0);                  // mu 10: no slip
  CHECK(std::abs(p.residual_end) < 2e-2);
}

TEST_CASE("the spinning pair's energy error converges at first order in the time step", "[smooth_joint][energy][slow]") {
  // The collision lasts about 1.8e-7 s, 2.4 critical steps: 1 to 3 steps at the default safety 0.8.
  // While the balls touch, the residual (work and energies at staggered half steps) is O(dt); what
  // is left after parting is that transient sampled at the parting step, so its size at a given dt
  // depends on where that step falls (0.8: 6.7e-3, 0.4: 4.6e-2, 0.2: 1.1e-2, 0.1: 3e-5 of the
  // energy), but its peak halves with dt. Measured peaks: 0.8: 0.163, then 1.7e-2 at 0.1 and
  // 1.8e-3 at 0.01 (about 0.2 x safety).
  double previous = 0.0;
  for (double safety : {0.08, 0.04, 0.02, 0.01}) {
    const SpinningPair p = spinning_pair(safety);
    INFO("safety " << safety << ": peak residual " << p.residual_max << ", at the end " << p.residual_end);
    CHECK(std::abs(p.residual_end) <= p.residual_max);
    if (previous > 0.0) CHECK(previous / p.residual_max == Approx(2.0).epsilon(0.15));
    previous = p.residual_max;
  }
}

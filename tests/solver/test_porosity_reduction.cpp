// SPDX-License-Identifier: MIT
// Genesis step 4, the thesis' porosity reduction (thesis 4.4; packing.hpp): on a 326-ball packing
// in a box of six walls, insertion lowers the porosity toward its target without overlaps, each
// new ball fills its void (touches p1 and at least one more ball or wall), the whole step ends
// at sigma_0 with the floaters counted, pack_balls with the table is steps 1-3 then step 4 and
// gives the same balls for the same seed, and the scene keys are validated.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>

#include "genesis/packing.hpp"
#include "helpers.hpp"

using namespace bpm;
using bpm::test::thesis_material;

namespace {

constexpr double kSide = 2.0e-3;  // box edge [m]

/// Thesis material (scene damping 0.1; genesis runs at 0.7) in a box of six frictionless planes.
Simulation box() {
  Simulation s;
  thesis_material(s, 0.1);
  for (int c = 0; c < 3; ++c)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.name = std::string(1, "xyz"[c]) + (side ? "hi" : "lo");
      w.normal = Vec3::Zero();
      w.normal[c] = side ? -1.0 : 1.0;
      w.point = Vec3::Zero();
      w.point[c] = side ? kSide : 0.0;
      s.walls.push_back(w);
    }
  return s;
}

/// Steps 1-3 at sigma_0 = 1 MPa, radii 0.1-0.2 mm (326 balls; `rounds` floater rounds, each
/// with a radius-servo budget of 4 x 300 steps); step 4 inserts balls of 0.05 to 0.1 mm (half the
/// smallest radius to the smallest) toward porosity 0.37.
PackingSpec spec(bool reduce, int rounds) {
  PackingSpec ps;
  ps.region.kind = Region::Kind::Box, ps.region.lo = Vec3::Zero(), ps.region.hi = Vec3::Constant(kSide);
  ps.rmin = 1.0e-4, ps.rmax = 2.0e-4, ps.porosity = 0.36, ps.seed = 5;
  ps.stages = 4, ps.steps_per_stage = 200, ps.max_settle_steps = 2000;
  ps.sigma0 = 1e6, ps.max_iterations = rounds, ps.cycle_steps = 300;
  ps.reduction.on = reduce;
  ps.reduction.target_porosity = 0.37;
  ps.reduction.r_min = 0.5e-4, ps.reduction.r_max = 1.0e-4;
  ps.reduction.max_attempts = 300000;
  return ps;
}

/// Steps 1-3 once (3 floater rounds, to keep the tests short), for the tests that start from it.
const Simulation& packed() {
  static const Simulation s = [] {
    Simulation t = box();
    pack_balls(t, spec(false, 3));
    return t;
  }();
  return s;
}

double porosity(const Simulation& s) {
  double vs = 0.0;
  for (double r : s.balls.R) vs += 4.0 / 3.0 * M_PI * r * r * r;
  return 1.0 - vs / (kSide * kSide * kSide);
}

}  // namespace

TEST_CASE("insertion fills voids toward the target porosity without overlaps", "[porosity_reduction]") {
  Simulation s = packed();
  const std::size_t n0 = s.balls.size();
  const double before = porosity(s);
  Rng rng(11);
  const PorosityReduction pr = spec(true, 3).reduction;
  const InsertionOutcome out = insert_balls(s, pr, kSide * kSide * kSide, rng);
  const std::int64_t inserted = out.inserted, attempts = out.attempts;
  const double after = porosity(s);
  const InsertionRejections& no = out.rejected;  // every attempt placed a ball or was turned down for one reason
  CHECK(attempts == inserted + no.near_contact + no.inside_ball + no.beyond_wall + no.too_small + no.too_large);
  CHECK(out.filled_large == 0);
  REQUIRE(s.balls.size() == n0 + static_cast<std::size_t>(inserted));
  CHECK(s.neighbors.force_rebuild);
  // Right after placement, before any cycle: every new ball against every other ball and wall.
  double worst = 0.0;  // largest overlap of a new ball / its radius
  std::size_t filled = 0;  // new balls touching (gap < 1e-9 R) at least two balls or walls
  const Balls& b = s.balls;
  for (std::size_t i = n0; i < b.size(); ++i) {
    CHECK(b.R[i] >= pr.r_min);
    CHECK(b.R[i] <= pr.r_max);
    int touching = 0;
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (j == i) continue;
      const double overlap = b.R[i] + b.R[j] - (b.x[j] - b.x[i]).norm();
      worst = std::max(worst, overlap / b.R[i]);
      touching += overlap > -1e-9 * b.R[i];
    }
    for (const Wall& w : s.walls) {
      const double overlap = b.R[i] - (b.x[i] - w.point).dot(w.normal);
      worst = std::max(worst, overlap / b.R[i]);
      touching += overlap > -1e-9 * b.R[i];
    }
    filled += touching >= 2;
  }
  std::printf("porosity reduction, insertion: %zu balls, %lld inserted in %lld attempts (rejected: %lld near a "
              "contact, %lld inside a ball, %lld beyond a wall, %lld too small, %lld too large), porosity %.4f -> "
              "%.4f (target %.2f), largest overlap %.2e R, %zu of %lld touch two or more\n",
              n0, static_cast<long long>(inserted), static_cast<long long>(attempts),
              static_cast<long long>(no.near_contact), static_cast<long long>(no.inside_ball),
              static_cast<long long>(no.beyond_wall), static_cast<long long>(no.too_small),
              static_cast<long long>(no.too_large), before, after, pr.target_porosity, worst, filled,
              static_cast<long long>(inserted));
  CHECK(inserted > 0);
  CHECK(after <= before - 0.04);  // from about 0.42 (a box of ten diameters: loose at the walls)
  CHECK(after >= pr.target_porosity - 0.001);  // stops at the target, passing it by one ball at most
  CHECK(worst < 1e-9);
  CHECK(filled == static_cast<std::size_t>(inserted));  // the largest radius: against p1 and a limit

  // Same stream, same balls.
  Simulation again = packed();
  Rng rng2(11);
  REQUIRE(insert_balls(again, pr, kSide * kSide * kSide, rng2).inserted == inserted);
  CHECK(again.balls.x == s.balls.x);
  CHECK(again.balls.R == s.balls.R);

  // A count stops it too.
  Simulation counted = packed();
  PorosityReduction by_count = pr;
  by_count.target_porosity = 0.0, by_count.count = 25;
  Rng rng3(11);
  CHECK(insert_balls(counted, by_count, kSide * kSide * kSide, rng3).inserted == 25);
  CHECK(counted.balls.size() == n0 + 25);
}

TEST_CASE("insertion counts each rejection by its reason and fills a larger void only when asked",
          "[porosity_reduction]") {
  // One ball of 0.1 mm at the centre of the 2 mm box: every direction is open and the walls let a
  // new ball against it grow to (1 mm - 0.1 mm) / 2 = 0.45 mm, more than r_max.
  Simulation s = box();
  s.balls.resize(1);
  s.balls.x[0] = Vec3::Constant(0.5 * kSide);
  s.balls.set_radius(0, 1.0e-4, s.contact.Ec, s.contact.kn_ks);
  PorosityReduction pr = spec(true, 3).reduction;
  pr.target_porosity = 0.0, pr.count = 1, pr.max_attempts = 50;
  Simulation t = s;
  Rng rng(3);
  const InsertionOutcome rejected = insert_balls(t, pr, kSide * kSide * kSide, rng);
  CHECK(rejected.inserted == 0);
  CHECK(rejected.rejected.too_large == 50);
  CHECK(t.balls.size() == 1);
  pr.fill_large = true;
  Rng rng2(3);
  const InsertionOutcome filled = insert_balls(s, pr, kSide * kSide * kSide, rng2);
  REQUIRE(filled.inserted == 1);
  CHECK(filled.attempts == 1);
  CHECK(filled.filled_large == 1);
  CHECK(s.balls.R[1] == pr.r_max);
  CHECK((s.balls.x[1] - s.balls.x[0]).norm() == Approx(1.0e-4 + pr.r_max).epsilon(1e-12));
  // Two touching balls and an angle of 180 deg: every direction is near the contact.
  s.balls.resize(2);
  s.balls.x[1] = s.balls.x[0] + Vec3(2.0e-4, 0.0, 0.0);
  s.balls.set_radius(1, 1.0e-4, s.contact.Ec, s.contact.kn_ks);
  pr.angle = M_PI;
  Rng rng3(3);
  const InsertionOutcome closed = insert_balls(s, pr, kSide * kSide * kSide, rng3);
  CHECK(closed.inserted == 0);
  CHECK(closed.rejected.near_contact == 50);
}

TEST_CASE("insertion directions: thesis eq 4.3 crowds toward the poles, the uniform draw does not", "[porosity_reduction]") {
  // E[d_z^2] is 1/2 for eq 4.3 (d_z = sin phi, phi uniform) and 1/3 on the sphere; 200,000 draws
  // give a standard error of about 0.0008 on each mean, the tolerance 0.005 is six of them.
  for (const bool uniform : {false, true}) {
    Rng rng(17);
    constexpr int n = 200000;
    Vec3 sq = Vec3::Zero(), mean = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      const Vec3 d = insertion_direction(rng, uniform);
      REQUIRE(d.norm() == Approx(1.0).epsilon(1e-12));
      sq += d.cwiseProduct(d) / n, mean += d / n;
    }
    const double z2 = uniform ? 1.0 / 3.0 : 0.5, xy2 = 0.5 * (1.0 - z2);
    CHECK(sq.z() == Approx(z2).margin(0.005));
    CHECK(sq.x() == Approx(xy2).margin(0.005));
    CHECK(sq.y() == Approx(xy2).margin(0.005));
    CHECK(mean.norm() < 0.01);
  }
}

TEST_CASE("genesis step 4 ends at sigma_0 and counts its floaters", "[porosity_reduction][slow]") {
  Simulation s = packed();
  const PackingSpec ps = spec(true, 8);
  PackingReport r;
  reduce_porosity(s, ps, r);
  const double V = ps.region.volume();
  std::printf("porosity reduction, step 4: %lld balls (%lld inserted in %lld attempts), porosity %.4f after "
              "steps 1-3, %.4f after insertion, %.4f final; mean stress %.4g Pa; floaters %lld after insertion, "
              "%lld locked, %lld final\n",
              static_cast<long long>(r.balls), static_cast<long long>(r.inserted),
              static_cast<long long>(r.insertion_attempts), r.porosity_before_insertion, r.porosity_after_insertion,
              r.porosity, r.mean_stress, static_cast<long long>(r.floaters_after_insertion),
              static_cast<long long>(r.floaters_locked), static_cast<long long>(r.floaters_final));
  CHECK(r.reduced);
  CHECK(r.balls == static_cast<std::int64_t>(s.balls.size()));
  CHECK(r.balls == static_cast<std::int64_t>(packed().balls.size()) + r.inserted);
  CHECK(r.porosity_before_insertion == porosity(packed()));
  CHECK(r.porosity_after_insertion <= r.porosity_before_insertion - 0.04);
  CHECK(r.porosity == Approx(porosity(s)).epsilon(1e-12));
  CHECK(r.porosity < r.porosity_before_insertion - 0.03);  // the floaters' growth and the final radius scaling move it
  CHECK(mean_contact_stress(s, V) == Approx(ps.sigma0).epsilon(ps.stress_tolerance));
  CHECK(r.mean_stress == Approx(ps.sigma0).epsilon(ps.stress_tolerance));
  CHECK(r.floaters_final == static_cast<std::int64_t>(floaters(s, ps.floater_contacts).size()));
  CHECK(r.floaters_final < r.floaters_after_insertion);
  for (std::size_t i = 0; i < s.balls.size(); ++i) {  // released: free, at rest, friction back on
    REQUIRE(s.balls.fixed[i] == 0);
    REQUIRE(s.balls.v[i] == Vec3::Zero());
    REQUIRE(s.balls.mu[i] == 0.6);
  }
  CHECK(s.damping == 0.1);  // the scene's, given back
  CHECK(s.step == 0);
}

TEST_CASE("genesis with porosity_reduction is steps 1-3 then step 4, the same balls for the same seed",
          "[porosity_reduction][slow]") {
  // pack_balls with the table (3 rounds) against step 4 on a copy of steps 1-3 packed without it.
  Simulation s = box();
  const PackingSpec ps = spec(true, 3);
  const PackingReport r = pack_balls(s, ps);
  Simulation t = packed();
  PackingReport r2;
  reduce_porosity(t, ps, r2);
  CHECK(r.porosity_before_insertion == porosity(packed()));
  CHECK(r.inserted > 0);
  CHECK(r2.inserted == r.inserted);
  CHECK(r2.floaters_final == r.floaters_final);
  CHECK(r2.mean_stress == r.mean_stress);
  CHECK(t.balls.x == s.balls.x);
  CHECK(t.balls.R == s.balls.R);
}

TEST_CASE("porosity_reduction keys are validated; without the table nothing changes", "[porosity_reduction][scene]") {
  using Catch::Matchers::Contains;
  const std::string head = R"(
[run]
seed = 3
steps = 1
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.7
[balls]
source = "packing"
[balls.packing]
region = "box"
lo = [0.0, 0.0, 0.0]
hi = [2.0e-3, 2.0e-3, 2.0e-3]
rmin = 1.0e-4
rmax = 2.0e-4
porosity = 0.36
isotropic_stress = 1.0e6
)";
  const std::string tail = "[output]\nfile = \"out.h5\"\nprogress = false\n";
  const std::string table = "[balls.packing.porosity_reduction]\ntarget_porosity = 0.3\nr_insert_min = 5.0e-5\nr_insert_max = 1.0e-4\n";
  auto error_of = [&](const std::string& text) -> std::string {
    try {
      parse_scene(text, "scene.toml");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK_FALSE(parse_scene(head + tail, "scene.toml").balls.packing.reduction.on);

  const Scene s =
      parse_scene(head + table + "angle = 45.0\nmax_attempts = 5000\ncount = 7\nmax_iterations = 6\n"
                  "too_large = \"fill\"\ndirections = \"uniform\"\n" + tail, "scene.toml");
  const PorosityReduction& pr = s.balls.packing.reduction;
  CHECK(pr.on);
  CHECK(pr.target_porosity == 0.3);
  CHECK(pr.r_min == 5.0e-5);
  CHECK(pr.r_max == 1.0e-4);
  CHECK(pr.angle == Approx(M_PI / 4.0));
  CHECK(pr.max_attempts == 5000);
  CHECK(pr.count == 7);
  CHECK(pr.max_iterations == 6);
  CHECK(pr.fill_large);
  CHECK(pr.uniform_directions);
  const PorosityReduction defaults = parse_scene(head + table + tail, "scene.toml").balls.packing.reduction;
  CHECK(defaults.angle == Approx(M_PI / 3.0));
  CHECK(defaults.max_attempts == 1000000);
  CHECK(defaults.count == 0);
  CHECK(defaults.max_iterations == 40);  // the packing's
  CHECK_FALSE(defaults.fill_large);
  CHECK_FALSE(defaults.uniform_directions);

  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = table;
    return head + t.replace(t.find(from), from.size(), to) + tail;
  };
  std::string e = error_of(with("target_porosity = 0.3", "target_porosity = 1.2"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.target_porosity") && Contains("1.2") && Contains("(0, 1)"));
  e = error_of(with("target_porosity = 0.3\n", ""));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.target_porosity") && Contains("missing") && Contains("count"));
  e = error_of(with("r_insert_min = 5.0e-5", "r_insert_min = -1.0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.r_insert_min") && Contains("-1") && Contains("> 0 [m]"));
  e = error_of(with("r_insert_max = 1.0e-4", "r_insert_max = 1.0e-5"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.r_insert_max") && Contains("1e-05") &&
                    Contains(">= r_insert_min = 5e-05 [m]"));
  e = error_of(with("r_insert_max = 1.0e-4\n", ""));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.r_insert_max") && Contains("missing"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\nangle = 180.0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.angle") && Contains("180") && Contains("[0, 180) [deg]"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\nmax_attempts = 0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.max_attempts") && Contains("0") && Contains("[1, "));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\ncount = 0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.count") && Contains("[1, 50000000]"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\nmax_iterations = 0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.max_iterations") && Contains("[1, 10000]"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\ntoo_large = \"clamp\""));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.too_large") && Contains("clamp") && Contains("reject") &&
                    Contains("fill"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\ndirections = \"random\""));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.directions") && Contains("random") && Contains("eq_4_3") &&
                    Contains("uniform"));
  e = error_of(with("target_porosity = 0.3", "target_porosity = 0.3\nangel = 30.0"));
  CHECK_THAT(e, Contains("balls.packing.porosity_reduction.angel") && Contains("not a known key"));
  std::string no_stress = head + table + tail;
  no_stress.replace(no_stress.find("isotropic_stress = 1.0e6\n"), 25, "");
  e = error_of(no_stress);
  CHECK_THAT(e, Contains("balls.packing.isotropic_stress") && Contains("= 0") && Contains("> 0 [Pa]"));
}

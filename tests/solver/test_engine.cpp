// SPDX-License-Identifier: MIT
// Engine-level properties: contact detection, momentum balance, determinism across threads,
// checkpoint/restart, and stability on hard cases.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/every.hpp"
#include "genesis/packing.hpp"
#include "helpers.hpp"
#include "io/hdf5_file.hpp"
#include "driver/run.hpp"

using namespace bpm;
using bpm::test::block_scene;
using bpm::test::read_dataset;
using bpm::test::thesis_material;

namespace {

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(a[i].data(), b[i].data(), 3 * sizeof(double)) != 0) return false;
  return true;
}

void build(const std::string& text, Simulation& s) {
  const Scene sc = parse_scene(text, "test");
  build_simulation(sc, s);
}

}  // namespace

TEST_CASE("the Verlet list holds exactly the pairs a brute-force search finds", "[detect]") {
  Balls b;
  Rng rng(4);
  const int n = 600;
  b.resize(n);
  for (int i = 0; i < n; ++i) {
    b.x[i] = Vec3(rng.uniform(0, 4e-3), rng.uniform(0, 2e-3), rng.uniform(0, 3e-3));
    b.R[i] = rng.uniform(0.05e-3, 0.2e-3);
  }
  NeighborList nl;
  nl.skin = 0.05e-3;
  std::vector<Pair> pairs;
  nl.rebuild(b, pairs, {});
  std::set<std::pair<int, int>> expect, got;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((b.x[i] - b.x[j]).norm() < b.R[i] + b.R[j] + nl.skin) expect.insert({i, j});
  for (const Pair& p : pairs) got.insert({p.a, p.b});
  CHECK(got == expect);
  CHECK(got.size() == pairs.size());  // no duplicates
  for (std::size_t q = 1; q < pairs.size(); ++q)
    REQUIRE((pairs[q - 1].a < pairs[q].a || (pairs[q - 1].a == pairs[q].a && pairs[q - 1].b < pairs[q].b)));
  CHECK(!nl.needs_rebuild(b));
  b.x[7] += Vec3(0.49 * nl.skin, 0, 0);
  CHECK(!nl.needs_rebuild(b));
  b.x[7] += Vec3(0.02 * nl.skin, 0, 0);
  CHECK(nl.needs_rebuild(b));
}

TEST_CASE("cell grids stay small however sparse the balls, and take balls 1e308 m apart", "[detect]") {
  // at most 8 cells per ball + 64, 64-bit counts: a 1 m box of 1e-4 m cells would be 1e12 of them
  const double h = grid_edge(Vec3(1.0, 1.0, 1.0), 1e-4, 1);
  CHECK(cells_along(1.0, h) * cells_along(1.0, h) * cells_along(1.0, h) <= 72.0);
  CHECK(h >= 1e-4);
  CHECK(cells_along(std::numeric_limits<double>::infinity(), 1e-4) == 1.0);
  Balls b;
  b.resize(3);
  b.x = {Vec3(1e308, 0, 0), Vec3(-1e308, 0, 0), Vec3(-1e308 + 1e-4, 0, 0)};  // span: beyond the largest double
  b.R = {1e-4, 1e-4, 1e-4};
  NeighborList nl;
  std::vector<Pair> pairs;
  nl.rebuild(b, pairs, {});
  REQUIRE(pairs.size() == 1);
  CHECK((pairs[0].a == 1 && pairs[0].b == 2));
}

TEST_CASE("a packing of one ball in a box of 4e9 or 1e12 of its grid cells is built", "[genesis]") {
  // the packing's cell grid overflowed an int (SIGSEGV) or asked for 1e12 cells (length_error)
  for (const char* hi : {"0.16255", "1.0"}) {
    const std::string text = std::string(R"([run]
seed = 1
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
rmin = 1e-4
rmax = 1e-4
count = 1
lo = [0.0, 0.0, 0.0]
hi = [)") + hi + ", " + hi + ", " + hi + "]\n[output]\nfile = \"unused.h5\"\nprogress = false\n";
    Simulation s;
    build(text, s);
    CHECK(s.balls.size() == 1);
  }
}

TEST_CASE("a ball gone to infinity is an instability at the next list rebuild, not a crash", "[stability]") {
  Simulation s;
  thesis_material(s);
  bpm::test::add_ball(s, Vec3::Zero(), 1e-4);
  bpm::test::add_ball(s, Vec3(3e-4, 0, 0), 1e-4);
  s.prepare();
  s.balls.x[1].x() = std::numeric_limits<double>::infinity();
  s.neighbors.force_rebuild = true;
  CHECK_THROWS_AS(s.prepare(), InstabilityError);
}

TEST_CASE("contact and bond forces conserve linear and angular momentum exactly", "[contact][bond]") {
  Simulation s;
  build(block_scene(bpm::test::scratch("momentum.h5"), 0.1e-3, 0.15e-3, 0.0, 10), s);
  s.walls.clear();  // no external forces
  s.damping = 0.0;
  for (std::size_t i = 0; i < s.balls.size(); ++i) s.balls.w[i] = Vec3(1, -2, 3) * (double(i % 7) - 3.0);
  for (int k = 0; k < 20; ++k) s.cycle();
  const std::vector<Vec3> x = s.balls.x;  // forces of the next cycle act at these positions
  s.cycle();
  Vec3 F = Vec3::Zero(), L = Vec3::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < s.balls.size(); ++i) {
    F += s.balls.f[i];
    L += x[i].cross(s.balls.f[i]) + s.balls.m[i];
    scale = std::max(scale, s.balls.f[i].norm());
  }
  REQUIRE(scale > 0.0);
  CHECK(F.norm() < 1e-12 * scale * s.balls.size());
  CHECK(L.norm() < 1e-12 * scale * 2e-3 * s.balls.size());
}

TEST_CASE("results are bit-identical for 1 and 2 threads, genesis included", "[determinism]") {
  const int threads = omp_get_max_threads();
  // Balls small enough for several blocks of balls and of pairs: below two blocks the loops run on one
  // thread whatever the thread count, and this test could not fail. A 2-thread run whose sums depended on
  // which thread finished first would differ from the 1-thread run, so no second 2-thread run is needed.
  auto run = [](int nthreads) {
    omp_set_num_threads(nthreads);
    Simulation s;
    build(block_scene(bpm::test::scratch("det.h5"), 0.06e-3, 0.1e-3, 0.7, 10), s);
    for (int k = 0; k < 400; ++k) s.cycle();
    return s;
  };
  const Simulation a = run(2), c = run(1);
  omp_set_num_threads(threads);
  REQUIRE(a.balls.size() > 2048);  // two blocks of balls and at least two of pairs
  REQUIRE(a.pairs.size() > 4096);
  CHECK(same_bits(a.balls.x, c.balls.x));
  CHECK(same_bits(a.balls.w, c.balls.w));
  CHECK(a.walls[1].stress == c.walls[1].stress);
  CHECK(a.cracks.size() == c.cracks.size());
}

TEST_CASE("a timer is due once per period of the clock it is given, never for a period of 0", "[output]") {
  using clock = Every::clock;
  const clock::time_point t0 = clock::now();
  Every every(1.0), never(0.0);
  CHECK_FALSE(every.due(t0));                                 // not before a period has passed
  CHECK(every.due(t0 + std::chrono::milliseconds(1500)));     // 1.5 s on
  CHECK_FALSE(every.due(t0 + std::chrono::milliseconds(2000)));  // 0.5 s after it last was
  CHECK(every.due(t0 + std::chrono::milliseconds(2600)));     // 1.1 s after
  CHECK_FALSE(never.due(t0 + std::chrono::hours(24)));
}

TEST_CASE("a run resumed from its checkpoint ends bit-identical to one never interrupted", "[checkpoint]") {
  // with the energy ledger and its joint zone (a slab across the block's middle), whose sums the checkpoint carries
  const std::string extra = "checkpoint_interval = 400\nsnapshot_interval = 500\n[monitors]\nenergy = true\n"
                            "[monitors.joint_zone]\nshape = \"slab\"\npoint = [1.0e-3, 1.0e-3, 1.0e-3]\n"
                            "normal = [1.0, 0.0, 1.0]\nthickness = 3.0e-4\n";
  const std::string fa = bpm::test::scratch("ck_a.h5"), fb = bpm::test::scratch("ck_b.h5");
  const Scene a = parse_scene(block_scene(fa, 0.09e-3, 0.15e-3, 0.7, 2000, extra), "a");
  const Scene b = parse_scene(block_scene(fb, 0.09e-3, 0.15e-3, 0.7, 2000, extra), "b");
  auto same_as_uninterrupted = [&] {
    for (const char* name : {"/history/time", "/history/kinetic_energy", "/history/walls/top/stress", "/history/cracks",
                             "/snapshots/000004/position", "/snapshots/000004/velocity", "/cracks/time",
                             "/history/energy/friction", "/history/energy/joint_zone/friction",
                             "/history/energy/joint_zone/slip", "/history/energy/joint_zone/rolling",
                             "/history/energy/joint_zone/contacts", "/history/energy/joint_zone/slipping"}) {
      INFO(name);
      CHECK(read_dataset(fa, name) == read_dataset(fb, name));
    }
  };
  RunOptions fresh;
  fresh.fresh = true;
  REQUIRE(run_scene(a, fresh).complete);
  RunOptions kill = fresh;
  kill.abandon_at = 1300;  // dies after the checkpoint at 1200 and a few more rows
  const RunResult k = run_scene(b, kill);
  REQUIRE(!k.complete);
  REQUIRE(std::filesystem::exists(checkpoint_path(b)));
  const RunResult r = run_scene(b, RunOptions{});
  CHECK(r.resumed);
  CHECK(r.complete);
  CHECK(!std::filesystem::exists(checkpoint_path(b)));
  same_as_uninterrupted();
  CHECK(read_dataset(fa, "/history/time").size() == 2000 / 20 + 1);
  // The zone's sums are not all zero: it saw friction (less than the whole ledger's) and rolling, before the
  // checkpoint and after it.
  const std::vector<double> zf = read_dataset(fa, "/history/energy/joint_zone/friction"),
                            f = read_dataset(fa, "/history/energy/friction"),
                            roll = read_dataset(fa, "/history/energy/joint_zone/rolling");
  CHECK(zf.back() > 0.0);
  CHECK(zf.back() < f.back());
  CHECK(roll[60] > 0.0);
  CHECK(roll.back() > roll[60]);
  // The wall time spans both processes: the first's up to its checkpoint at step 1200, then the second's.
  const double earlier = r.wall_seconds - r.process_seconds;
  CHECK(earlier > 0.0);
  CHECK(earlier <= k.wall_seconds);
}

TEST_CASE("hard cases stay stable at the automatic time step", "[stability]") {
  SECTION("radius ratio 15 and damping 0.00785 (Q200)") {
    Simulation s;
    build(block_scene(bpm::test::scratch("hard.h5"), 0.02e-3, 0.3e-3, 0.00785, 10), s);
    REQUIRE(s.balls.size() > 50);
    for (int k = 0; k < 4000; ++k) s.cycle();
    s.check_finite();
    CHECK(s.walls[1].stress > 0.0);
    // Bounded: kinetic energy below the work the platen has done (force x displacement).
    CHECK(s.kinetic_energy() < std::abs(s.walls[1].force.z() * s.walls[1].displacement.z()) + 1e-12);
  }
  SECTION("a loaded bonded block whose bonds all break at once") {
    Simulation s;
    build(block_scene(bpm::test::scratch("burst.h5"), 0.09e-3, 0.15e-3, 0.00785, 10), s);
    for (int k = 0; k < 2500; ++k) s.cycle();
    for (Wall& w : s.walls) w.velocity.setZero();
    const double stored = bpm::test::strain_energy(s) + s.kinetic_energy();
    const std::size_t intact = s.n_bonds_intact;
    REQUIRE(intact > 100);
    for (ParallelBond& pb : s.bonds) pb.sigma_c = pb.tau_c = 1.0;  // every bond fails next step
    const std::size_t before = s.cracks.size();
    for (int k = 0; k < 3000; ++k) s.cycle();
    s.check_finite();
    CHECK(s.cracks.size() - before == intact);
    CHECK(s.n_bonds_intact == 0);
    // No energy is created: walls are still, so kinetic energy stays below what was stored.
    CHECK(s.kinetic_energy() < stored);
  }
}

TEST_CASE("the blow-up guard stops a run whose integration creates energy", "[stability]") {
  auto pair = [](bool ledger) {
    Simulation s;
    bpm::test::thesis_material(s, 0.0);
    bpm::test::add_ball(s, Vec3(0, 0, 0), 1e-4);
    bpm::test::add_ball(s, Vec3(2e-4, 0, 0), 1e-4);
    s.timestep.fixed = true, s.timestep.value = 2e-9;  // a small step: the ledger closes to O(dt^2)
    s.prepare();
    s.install_bonds(1e-6);
    s.energy.on = ledger;
    s.balls.v[1] = Vec3(1e-3, 0, 0);  // a bonded pair ringing: energy kept, none created
    for (int k = 0; k < 200; ++k) s.cycle();
    s.check_energy();
    CHECK(s.guard_start > 0.0);
    return s;
  };
  SECTION("kinetic energy from nowhere, ledger off") {
    Simulation s = pair(false);
    s.balls.v[0] = Vec3(0, 0, 1.0);  // far more than the pair started with
    s.cycle();
    CHECK_THROWS_WITH(s.check_energy(), Catch::Contains("the kinetic energy") && Catch::Contains("created energy"));
  }
  SECTION("strain energy from nowhere, ledger on: its residual") {
    Simulation s = pair(true);
    s.balls.x[1] += Vec3(-2e-10, 0, 0);  // a bond compressed by nobody: 1e-13 J of strain, 10 times the budget
    s.cycle();
    CHECK_THROWS_WITH(s.check_energy(), Catch::Contains("the energy ledger's residual"));
  }
}

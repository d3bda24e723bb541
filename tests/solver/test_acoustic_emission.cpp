// SPDX-License-Identifier: MIT
// Acoustic emission (physics.md 13, 14): the clustering rule on synthetic crack sequences, the
// moment tensor of a known force change, and an opening crack in a bonded lattice.
#include <omp.h>

#include <sstream>

#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

Crack crack(Index a, Index b, double t) {
  Crack c{};
  c.a = a, c.b = b, c.time = t, c.step = static_cast<std::int64_t>(t * 1e9);
  c.x = Vec3(0.5 * (a + b), 0, 0), c.mode = CrackMode::Tension;
  return c;
}
}  // namespace

TEST_CASE("cracks sharing a ball within the event duration form one event; others do not", "[ae]") {
  Simulation s;
  thesis_material(s);
  for (int i = 0; i < 20; ++i) add_ball(s, Vec3(10 * R * i, 0, 0), R);  // far apart: no contacts
  s.prepare();
  s.ae.on = true, s.ae.event_duration = 1.0;
  auto feed = [&](std::vector<Crack> cs, double t) {
    const std::size_t first = s.cracks.size();
    for (const Crack& c : cs) s.cracks.push_back(c);
    s.time = t;
    s.ae.after_cycle(s.cycle_state(), first);
  };
  feed({crack(0, 1, 0.0)}, 0.0);
  feed({crack(1, 2, 0.5)}, 0.5);         // shares ball 1: joins, clock restarts
  feed({crack(5, 6, 0.6)}, 0.6);         // no shared ball: a second event
  feed({crack(2, 3, 1.4)}, 1.4);         // within 1.0 of the last crack (0.5): joins the first
  CHECK(s.ae.active_count() == 2);
  feed({}, 1.7);                          // 1.1 after t = 0.6: the second event closes
  REQUIRE(s.ae.closed.size() == 1);
  CHECK(s.ae.closed[0].cracks == 1);
  feed({crack(10, 11, 2.0), crack(12, 13, 2.0)}, 2.0);
  CHECK(s.ae.active_count() == 3);
  feed({crack(11, 12, 2.1)}, 2.1);       // bridges two events: they merge
  CHECK(s.ae.active_count() == 2);
  feed({}, 5.0);
  REQUIRE(s.ae.closed.size() == 3);
  CHECK(s.ae.closed[1].cracks == 3);     // 0-1, 1-2, 2-3
  CHECK(s.ae.closed[1].t_start == 0.0);
  CHECK(s.ae.closed[1].t_end == 1.4);
  CHECK(s.ae.closed[2].cracks == 3);     // 10-11, 12-13, 11-12
  CHECK(s.ae.closed[2].location.x() == Approx((10.5 + 12.5 + 11.5) / 3));
  feed({crack(3, 4, 6.0)}, 6.0);         // ball 3 again, but its event has closed: a new event
  feed({}, 8.0);
  CHECK(s.ae.closed.size() == 4);
  CHECK(s.ae.closed[3].cracks == 1);
}

TEST_CASE("Hazzard and Young's source area: a crack inside it joins, the area grows, the clock restarts, events merge", "[ae]") {
  // Balls apart (no contacts), crack points placed by hand; lengths in ball radii, V_S = 5 radii per
  // unit time, so that an event's duration is 2 r_S / V_S = 0.4 r_S.
  Simulation s;
  thesis_material(s);
  const std::vector<Vec3> at = {{0, 0, 0}, {3, 0, 0}, {1.5, 3, 0}, {1.5, 6, 0}, {9, 0, 0}, {12, 0, 0}, {7, 3, 0}};
  for (const Vec3& x : at) add_ball(s, R * x, R);
  s.prepare();
  auto run = [&](AcousticEmission::Clustering rule) {
    s.ae = AcousticEmission{};
    s.ae.on = true, s.ae.clustering = rule, s.ae.shear_wave_speed = 5 * R, s.ae.event_duration = 1.0;
    s.cracks.clear();
    std::vector<std::size_t> open;  // active events after each crack
    auto feed = [&](Index a, Index b, Vec3 x, double t) {
      Crack c = crack(a, b, t);
      c.x = R * x;
      s.cracks.push_back(c);
      s.time = t;
      s.ae.after_cycle(s.cycle_state(), s.cracks.size() - 1);
      open.push_back(s.ae.active_count());
    };
    feed(0, 1, {1.5, 0, 0}, 0.0);    // an event: centroid (1.5, 0, 0), r_S = 1.5 + 1 = 2.5, T = 1.0
    feed(2, 3, {1.5, 2, 0}, 0.5);    // 2 from the centroid: inside, though it shares no ball
    feed(4, 5, {10.5, 0, 0}, 1.0);   // 9.06 from the new centroid (1.5, 1, 0): a second event
    feed(4, 6, {7, 0.5, 0}, 1.5);    // ball 4's event, and 5.52 < r_S = 6 from the first's: both merge
    return open;
  };
  SECTION("source area") {
    const std::vector<std::size_t> open = run(AcousticEmission::Clustering::SourceArea);
    CHECK(open == std::vector<std::size_t>{1, 1, 2, 1});
    // After the second crack: centroid (1.5, 1, 0), r_S = |(1.5, 6) - (1.5, 1)| + 1 = 6, T = 2.4, so
    // at t = 1.4 (past the first crack's T = 1.0) the event is still open; after the merge: centroid
    // (5.125, 0.625, 0), r_S = |(12, 0) - centroid| + 1 = 7.9031, T = 3.1612 from t = 1.5.
    const double rS = std::hypot(12 - 5.125, 0.625) + 1, T = 0.4 * rS;
    s.time = 1.5 + 0.999 * T;
    s.ae.after_cycle(s.cycle_state(), s.cracks.size());
    CHECK(s.ae.closed.empty());
    s.time = 1.5 + 1.001 * T;
    s.ae.after_cycle(s.cycle_state(), s.cracks.size());
    REQUIRE(s.ae.closed.size() == 1);
    const AEEvent& e = s.ae.closed[0];
    CHECK(e.cracks == 4);
    CHECK(e.t_start == 0.0);
    CHECK(e.t_end == 1.5);
    CHECK(e.location.x() == Approx(5.125 * R).epsilon(1e-12));
    CHECK(e.location.y() == Approx(0.625 * R).epsilon(1e-12));
  }
  SECTION("shared ball, the same cracks") {
    // 2-3 and 4-5 share no ball with an open event: three events; 4-6 joins 4-5's, and at t = 1.5
    // the first, 1.5 > T = 1 after its crack, closes.
    const std::vector<std::size_t> open = run(AcousticEmission::Clustering::SharedBall);
    CHECK(open == std::vector<std::size_t>{1, 2, 3, 2});
    s.time = 10.0;
    s.ae.after_cycle(s.cycle_state(), s.cracks.size());
    REQUIRE(s.ae.closed.size() == 3);
    CHECK(s.ae.closed[0].cracks == 1);
    CHECK(s.ae.closed[1].cracks == 1);
    CHECK(s.ae.closed[2].cracks == 2);
  }
  SECTION("an open event's source radius and duration survive a checkpoint") {
    run(AcousticEmission::Clustering::SourceArea);
    Simulation r = s;
    r.ae = AcousticEmission{};
    std::stringstream ss;
    s.save_state(ss);
    r.load_state(ss);
    CHECK(r.ae.clustering == AcousticEmission::Clustering::SourceArea);
    r.time = s.time = 4.6;  // within T = 3.1612 of t = 1.5: open in both
    s.ae.after_cycle(s.cycle_state(), s.cracks.size());
    r.ae.after_cycle(r.cycle_state(), r.cracks.size());
    CHECK(s.ae.active_count() == 1);
    CHECK(r.ae.active_count() == 1);
    r.time = s.time = 4.7;
    s.ae.after_cycle(s.cycle_state(), s.cracks.size());
    r.ae.after_cycle(r.cycle_state(), r.cracks.size());
    REQUIRE(r.ae.closed.size() == 1);
    CHECK(r.ae.closed[0].cracks == 4);
  }
}

// A - B - C in a row (A, C fixed), bonds A-B and B-C stretched by the same tension T = kA u;
// then B-C is made to break at the next step and B swings back on A-B alone, undamped unless
// the caller sets s.damping, for `steps` cycles. The AE monitor must be configured by `setup`.
struct SwingingBall {
  Simulation s;
  double u = 2e-8, kA = 0.0, T = 0.0, gap = 1e-6;
  template <class Setup>
  SwingingBall(Setup setup, int steps) {
    thesis_material(s, 0.0);
    add_ball(s, Vec3(0, 0, 0), R, true);  // gap keeps the linear contacts open: bonds only
    add_ball(s, Vec3(2 * R + gap, 0, 0), R);
    add_ball(s, Vec3(4 * R + 2 * gap, 0, 0), R, true);
    s.prepare();
    REQUIRE(s.install_bonds(1e-2) == 2);
    kA = s.bonds[0].kn * s.bonds[0].area(), T = kA * u;
    const double m = s.balls.mass[1];
    s.timestep.fixed = true, s.timestep.value = 2 * M_PI * std::sqrt(m / (2 * kA)) / 2000;
    s.prepare();
    // Stretch both bonds by u: move C out by 2u quasi-statically (B follows to the middle).
    s.damping = 0.7;
    s.balls.v[2] = Vec3(2 * u / (20000 * s.dt), 0, 0);
    for (int k = 0; k < 20000; ++k) s.cycle();
    s.balls.v[2].setZero();
    for (int k = 0; k < 20000; ++k) s.cycle();
    CHECK(-s.bonds[0].Fn == Approx(T).epsilon(1e-3));
    s.damping = 0.0;
    s.ae.on = true, s.ae.event_duration = 1500 * s.dt;  // B's quarter period on one bond is 707 steps
    setup(s);
    s.bonds[1].sigma_c = s.bonds[1].tau_c = 1.0;  // B-C breaks at the next step
    for (int k = 0; k < steps; ++k) s.cycle();
    REQUIRE(s.cracks.size() == 1);
  }
  /// Strain energy of A-B at the break, all of which B's swing turns into kinetic energy.
  double released() const { return 0.5 * kA * u * u; }
};

TEST_CASE("a known force change gives the tensor M = dF d and M0 = |M| / sqrt(2)", "[ae]") {
  // The force B exerts on A changes by up to -2 T at the A-B contact, a distance 2R from the
  // crack, so M_xx = 2T x 2R and every other component vanishes.
  SwingingBall b([](Simulation&) {}, 2000);
  REQUIRE(b.s.ae.closed.size() == 1);
  const AEEvent& e = b.s.ae.closed[0];
  const double expect = 2 * b.T * (2 * R + b.gap);
  CHECK(e.tensor[0] == Approx(expect).epsilon(5e-3));
  for (int c = 1; c < 6; ++c) CHECK(std::abs(e.tensor[c]) < 1e-6 * expect);
  CHECK(e.M0 == Approx(expect / std::sqrt(2.0)).epsilon(5e-3));
  CHECK(e.Mw == Approx(2.0 / 3.0 * std::log10(e.M0) - 6.0));
  CHECK(e.kanamori == Approx(kanamori_energy(e.Mw)));
  CHECK(e.kinetic_sphere == 0.0);  // the measurement sphere is off
}

TEST_CASE("Kanamori energy: log10 E = 1.5 Mw + 4.8 in joules", "[ae]") {
  CHECK(kanamori_energy(-6.0) == Approx(6.31e-5).epsilon(1e-3));  // physics.md 14.5
  CHECK(kanamori_energy(-7.7) == Approx(1.78e-7).epsilon(1e-2));
}

TEST_CASE("kinetic-energy estimates: the whole sample and a sphere that holds the swinging ball", "[ae]") {
  // B starts at rest; its largest kinetic energy is the strain energy of A-B, 1/2 kA u^2.
  SwingingBall whole([](Simulation& s) { s.ae.p_wave_speed = 4 * R / s.ae.event_duration, s.ae.sphere_cap = 10 * R; }, 2000);
  REQUIRE(whole.s.ae.closed.size() == 1);
  const AEEvent& e = whole.s.ae.closed[0];
  CHECK(e.kinetic_whole == Approx(whole.released()).epsilon(5e-3));
  CHECK(e.kinetic_per_crack == Approx(e.kinetic_whole).epsilon(1e-12));  // one crack: the same window
  CHECK(e.kinetic_sphere == Approx(whole.released()).epsilon(5e-3));
  CHECK(e.kinetic_once == Approx(e.kinetic_whole).epsilon(1e-12));  // one event: the whole rise is its own
  CHECK(e.kinetic_sphere_once == Approx(whole.released()).epsilon(5e-3));
  // A sphere capped at half a radius around the crack point (x = 3R) leaves B (at 2R) out.
  SwingingBall small([](Simulation& s) { s.ae.p_wave_speed = 4 * R / s.ae.event_duration, s.ae.sphere_cap = 0.5 * R; }, 2000);
  CHECK(small.s.ae.closed[0].kinetic_sphere == 0.0);
  CHECK(small.s.ae.closed[0].kinetic_sphere_once == 0.0);
  CHECK(small.s.ae.closed[0].kinetic_whole == Approx(whole.released()).epsilon(5e-3));
}

TEST_CASE("dynamic damping: balls near an active event swing with the event's damping, others with the global one", "[ae]") {
  // Global alpha 0.7 loses 1 - (0.3/1.7)^2 = 97 % of B's energy per cycle; with event_damping 0
  // the swing inside the event window is undamped, and damping returns once the event closes.
  SwingingBall damped([](Simulation& s) { s.damping = 0.7; }, 2000);
  SwingingBall dynamic([](Simulation& s) { s.damping = 0.7, s.ae.event_damping = 0.0; }, 2000);
  const double full = damped.released();
  CHECK(dynamic.s.ae.closed[0].kinetic_whole == Approx(full).epsilon(5e-3));
  CHECK(damped.s.ae.closed[0].kinetic_whole < 0.7 * full);
  // After the event (closed at step ~1500), 10 more periods at alpha 0.7 leave almost nothing.
  for (int k = 0; k < 28000; ++k) dynamic.s.cycle();
  CHECK(dynamic.s.kinetic_energy() + bpm::test::strain_energy(dynamic.s) < 1e-3 * full);
}

TEST_CASE("an opening crack in a stretched bonded lattice has a positive isotropic part", "[ae]") {
  Simulation s;
  thesis_material(s, 0.0);
  const int n = 5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) add_ball(s, Vec3(2 * R * i, 2 * R * j, 2 * R * k), R, k == 0 || k == n - 1);
  s.prepare();
  REQUIRE(s.install_bonds(1e-6) > 0);
  s.timestep.fixed = true, s.timestep.value = 0.5 * s.estimate_critical_dt();
  s.prepare();
  // Pull the top layer up quasi-statically to about a third of the bond strength.
  const double strain = 0.3 * 156e6 / s.bonds[0].kn / (2 * R);
  const double lift = strain * 2 * R * (n - 1);
  s.damping = 0.7;
  for (std::size_t i = 0; i < s.balls.size(); ++i)
    if (s.balls.x[i].z() > 2 * R * (n - 1.5)) s.balls.v[i] = Vec3(0, 0, lift / (20000 * s.dt));
  for (int k = 0; k < 20000; ++k) s.cycle();
  for (std::size_t i = 0; i < s.balls.size(); ++i)
    if (s.balls.fixed[i]) s.balls.v[i].setZero();
  for (int k = 0; k < 20000; ++k) s.cycle();
  REQUIRE(s.cracks.empty());
  // Break the vertical bond at the lattice centre.
  const Vec3 c(2 * R * 2, 2 * R * 2, 2 * R * 1.5);
  int centre = -1;
  for (std::size_t q = 0; q < s.bonds.size(); ++q) {
    const Vec3 mid = 0.5 * (s.balls.x[s.bonds[q].a] + s.balls.x[s.bonds[q].b]);
    if ((mid - c).norm() < 0.5 * R) centre = static_cast<int>(q);
  }
  REQUIRE(centre >= 0);
  s.damping = 0.05;
  s.ae.on = true, s.ae.event_duration = 400 * s.dt;
  s.bonds[centre].sigma_c = s.bonds[centre].tau_c = 1.0;
  for (int k = 0; k < 800; ++k) s.cycle();
  REQUIRE(s.cracks.size() == 1);
  REQUIRE(s.ae.closed.size() == 1);
  const AEEvent& e = s.ae.closed[0];
  const double trace = e.tensor[0] + e.tensor[1] + e.tensor[2];
  CHECK(trace > 0.0);
  CHECK(e.tensor[2] > 0.0);  // the opening is along z
  CHECK(e.tensor[2] > std::abs(e.tensor[0]));
  CHECK(e.M0 > 0.0);
}

namespace {
/// Contact point of balls a and b at positions x, x_a + (R_a - U_n/2) n.
Vec3 contact_point(const Simulation& s, const std::vector<Vec3>& x, Index a, Index b) {
  const Vec3 l = x[b] - x[a];
  const double d = l.norm();
  return x[a] + (s.balls.R[a] - 0.5 * (s.balls.R[a] + s.balls.R[b] - d)) * (l / d);
}
}  // namespace

TEST_CASE("a burst over hundreds of balls: the event tensor is the contact-by-contact force-change sum, on 1 and 2 threads alike", "[ae]") {
  // A 14 x 14 x 10 bonded lattice with fixed faces, every bond carrying the same tension (an
  // equilibrium of the lattice); the bonds among the four middle layers are made weak and all
  // break in one cycle: one event of 784 source balls, whose tensor the monitor sums in blocks.
  // The test recomputes eq 3.18 the direct way every step: for each (source ball, outer ball)
  // contact, dF = F(t) - F(t0) at its contact point now, with F(t0) taken when the balls joined.
  const int threads = omp_get_max_threads();
  auto run = [](int nthreads, std::array<double, 6>* direct) {
    omp_set_num_threads(nthreads);
    Simulation s;
    thesis_material(s, 0.05);
    const int nx = 14, nz = 10;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < nx; ++j)
        for (int k = 0; k < nz; ++k)
          add_ball(s, Vec3(2 * R * i, 2 * R * j, 2 * R * k), R, i == 0 || j == 0 || k == 0 || i == nx - 1 || j == nx - 1 || k == nz - 1);
    s.prepare();
    REQUIRE(s.install_bonds(1e-6) > 0);
    s.timestep.fixed = true, s.timestep.value = 0.5 * s.estimate_critical_dt();
    s.prepare();
    std::size_t weak = 0;
    for (ParallelBond& b : s.bonds) {
      b.Fn = -5e6 * b.area();  // 5 MPa tension
      const auto layer = [&](Index i) { return std::lround(s.balls.x[i].z() / (2 * R)); };
      if (layer(b.a) >= 3 && layer(b.a) <= 6 && layer(b.b) >= 3 && layer(b.b) <= 6) b.sigma_c = b.tau_c = 1.0, ++weak;
    }
    s.ae.on = true, s.ae.event_duration = 100 * s.dt;
    s.cycle();
    REQUIRE(s.cracks.size() == weak);
    std::vector<std::uint8_t> source(s.balls.size(), 0);
    Vec3 xE = Vec3::Zero();
    for (const Crack& c : s.cracks) source[c.a] = source[c.b] = 1, xE += c.x / static_cast<double>(weak);
    std::size_t n_source = 0;
    for (auto f : source) n_source += f;
    REQUIRE(n_source == 784);
    // F(t0): the force each source ball exerts on each outer ball, at the end of the crack's cycle.
    std::map<std::pair<Index, Index>, Vec3> base;
    auto forces_now = [&] {
      std::map<std::pair<Index, Index>, Vec3> f;
      for (std::size_t k = 0; k < s.pairs.size(); ++k) {
        const Pair& p = s.pairs[k];
        const Vec3& onB = s.pair_forces()[k];
        if (onB.squaredNorm() == 0.0 || source[p.a] == source[p.b]) continue;
        if (source[p.a]) f[{p.a, p.b}] = onB;
        else f[{p.b, p.a}] = -onB;
      }
      return f;
    };
    base = forces_now();
    std::array<double, 6> best{};
    while (s.ae.closed.empty()) {
      const std::vector<Vec3> x = s.balls.x;  // the cycle's forces act at these positions
      s.cycle();
      const auto now = forces_now();
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      auto add = [&](const std::pair<Index, Index>& pq, const Vec3& dF) {
        M += dF * (contact_point(s, x, pq.first, pq.second) - xE).transpose();
      };
      for (const auto& [pq, F0] : base) add(pq, (now.count(pq) ? now.at(pq) : Vec3::Zero()) - F0);
      for (const auto& [pq, F] : now)
        if (!base.count(pq)) add(pq, F);
      M = 0.5 * (M + M.transpose()).eval();
      const std::array<double, 6> m{M(0, 0), M(1, 1), M(2, 2), M(0, 1), M(0, 2), M(1, 2)};
      if (scalar_moment(m) > scalar_moment(best)) best = m;
    }
    REQUIRE(s.ae.closed.size() == 1);
    if (direct) *direct = best;
    return s.ae.closed[0];
  };
  std::array<double, 6> direct{};
  const AEEvent two = run(2, &direct), one = run(1, nullptr);
  omp_set_num_threads(threads);
  CHECK(two.cracks == 14 * 14 * 3 + 4 * 2 * 14 * 13);  // vertical bonds across 3 gaps, horizontal ones in 4 layers
  REQUIRE(two.M0 > 0.0);
  INFO("M0 " << two.M0 << " N m, direct " << scalar_moment(direct));
  for (int c = 0; c < 6; ++c) {
    CHECK(std::abs(two.tensor[c] - direct[c]) <= 1e-9 * two.M0);
    CHECK(two.tensor[c] == one.tensor[c]);  // bit-identical
  }
  CHECK(two.tensor[2] > 0.0);  // an opening: the released tension pulls the outer layers apart
}

// `n` balls far apart (no contacts), T_ev = 1; feed() logs cracks at time t with the whole sample's
// kinetic energy set to `ek` by the last ball's speed, and runs the monitor's cycle.
struct KineticProbe {
  Simulation s;
  explicit KineticProbe(int n) {
    thesis_material(s);
    for (int i = 0; i < n; ++i) add_ball(s, Vec3(10 * R * i, 0, 0), R);
    s.prepare();
    s.ae.on = true, s.ae.event_duration = 1.0;
  }
  void feed(const std::vector<Crack>& cs, double t, double ek) {
    const Index last = static_cast<Index>(s.balls.size() - 1);
    s.balls.v[last] = Vec3(std::sqrt(2 * ek / s.balls.mass[last]), 0, 0);
    const std::size_t first = s.cracks.size();
    for (const Crack& c : cs) s.cracks.push_back(c);
    s.time = t;
    s.ae.after_cycle(s.cycle_state(), first);
  }
};

TEST_CASE("the per-breakage kinetic-energy sum counts overlapping windows twice; the per-event estimate does not", "[ae]") {
  // Two cracks of one event, 0.5 apart, T_ev = 1; the kinetic energy is set by a free ball's speed:
  // 0 at the first crack, 2 at the second, 3 at t = 0.8, 5 at t = 1.2 (after the first window).
  // Per event: max E_k - E_k before the first crack = 5. Per breakage: (3 - 0) + (5 - 2) = 6.
  KineticProbe p(4);
  Simulation& s = p.s;
  p.feed({crack(0, 1, 0.0)}, 0.0, 0.0);
  p.feed({crack(1, 2, 0.5)}, 0.5, 2.0);
  p.feed({}, 0.8, 3.0);
  p.feed({}, 1.2, 5.0);
  p.feed({}, 3.0, 0.0);
  REQUIRE(s.ae.closed.size() == 1);
  CHECK(s.ae.closed[0].cracks == 2);
  CHECK(s.ae.closed[0].kinetic_whole == Approx(5.0).epsilon(1e-12));
  CHECK(s.ae.closed[0].kinetic_per_crack == Approx(6.0).epsilon(1e-12));
}

TEST_CASE("concurrent events share each rise of the whole sample's kinetic energy: credited once, it is not counted twice", "[ae]") {
  // Events A (balls 0-1, t = 0) and B (balls 2-3, t = 0.3) share no ball, T_ev = 1; the kinetic
  // energy, set by a free ball's speed, is 0 before A, 2 before B's crack acts, 5 at t = 0.6. Each
  // event's own estimate sees its rise: A 5, B 3, together 8 of the 5 made. Credited once: the rise
  // to 2 goes to A, open alone; the rise from 2 to 5 is shared equally (no contacts: both M0 are 0).
  KineticProbe p(5);
  Simulation& s = p.s;
  p.feed({crack(0, 1, 0.0)}, 0.0, 0.0);
  p.feed({crack(2, 3, 0.3)}, 0.3, 2.0);
  p.feed({}, 0.6, 5.0);
  p.feed({}, 0.9, 1.0);
  p.feed({}, 3.0, 0.0);
  REQUIRE(s.ae.closed.size() == 2);
  const AEEvent &a = s.ae.closed[0], &b = s.ae.closed[1];
  CHECK(a.kinetic_whole == Approx(5.0).epsilon(1e-12));
  CHECK(b.kinetic_whole == Approx(3.0).epsilon(1e-12));
  CHECK(a.kinetic_once == Approx(2.0 + 1.5).epsilon(1e-12));
  CHECK(b.kinetic_once == Approx(1.5).epsilon(1e-12));
  // A later busy period starts from its own first crack: E_k 1 then, 4 at its peak.
  p.feed({crack(0, 1, 5.0)}, 5.0, 1.0);
  p.feed({}, 5.2, 4.0);
  p.feed({}, 8.0, 0.0);
  REQUIRE(s.ae.closed.size() == 3);
  CHECK(s.ae.closed[2].kinetic_once == Approx(3.0).epsilon(1e-12));
}

TEST_CASE("an active event survives a checkpoint: the resumed monitor closes it bit-identically", "[ae][checkpoint]") {
  // The swinging ball 200 steps after its crack (event open): the monitor's state goes through
  // save_state / load_state into a copy whose own monitor was reset, and both run to the close.
  SwingingBall b([](Simulation& s) { s.ae.p_wave_speed = 4 * R / s.ae.event_duration, s.ae.sphere_cap = 10 * R; }, 200);
  REQUIRE(b.s.ae.active_count() == 1);
  Simulation r = b.s;
  r.ae = AcousticEmission{};
  std::stringstream ss;
  b.s.save_state(ss);
  r.load_state(ss);
  for (int k = 0; k < 1800; ++k) b.s.cycle(), r.cycle();
  REQUIRE(b.s.ae.closed.size() == 1);
  REQUIRE(r.ae.closed.size() == 1);
  const AEEvent &x = b.s.ae.closed[0], &y = r.ae.closed[0];
  CHECK(x.tensor == y.tensor);
  CHECK(x.kinetic_whole == y.kinetic_whole);
  CHECK(x.kinetic_per_crack == y.kinetic_per_crack);
  CHECK(x.kinetic_sphere == y.kinetic_sphere);
  CHECK(x.kinetic_once == y.kinetic_once);
  CHECK(x.kinetic_sphere_once == y.kinetic_sphere_once);
  CHECK(x.kinetic_sphere_once > 0.0);
  CHECK(x.kinetic_per_crack > 0.0);
}

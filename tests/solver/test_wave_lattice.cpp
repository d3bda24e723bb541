// SPDX-License-Identifier: MIT
// Verification: waves in a simple cubic lattice of equal balls bonded by parallel bonds travel at the
// lattice's exact speeds (docs/physics.md 18.5), within 1 %.
//
// What is compared. Each lattice is a scene ([[balls.list]], a [[sources]] group driving its x = 0 plane
// with a Ricker pulse of peak wavelength 30 d); two receivers downstream record a velocity component
// every step, and the delay between their records, at the peak of their cross-correlation refined by a
// parabola through its three highest samples, gives the measured speed dx/delay. It is compared with
//   * the long-wave speed of 18.5, V_P = d sqrt(k_n/m) and V_S = d sqrt(k_s/(2m)) (free spins), within 1 %;
//   * the speed such a cross-correlation must give in the lattice, from the exact dispersion relation of
//     18.5 and the central-difference integration (predicted_delay), within 0.05 %.
// Which dispersive speed a cross-correlation measures: a zero-phase pulse of velocity spectrum V(w) has
// records dx apart cross-correlating as C(tau) = int |V|^2 cos(w tau - q(w) dx) dw. For weak dispersion,
// c(w) = V0 (1 - b w^2), its peak lies at the phase delay of w_eff, w_eff^2 = <w^4>/<w^2> (weights |V|^2):
// for the Ricker wavelet w_eff = sqrt(1.75) w_peak = 1.32 w_peak (wavelength 22.7 d), neither the phase
// nor the group speed at the peak frequency. predicted_delay finds the peak of that integral exactly.
// Why the tolerances hold: the dispersive speed differs from the long-wave one by -0.30 % (P, normal
// dispersion) and +0.29 % (S, anomalous: the bonds' bending stiffness stiffens short waves), leaving the
// 1 % comparison 0.7 % of room. Against the dispersive speed only windowing, sub-sample refinement and
// the source's near field remain; they come to 1e-5, and the 0.05 % bound detects errors in the
// dispersion itself (the S dispersion is mostly k_b's: k_b a third low moves the prediction by 0.07 %).
// The test fails with the locked-spin speed d sqrt(k_s/m), 41 % above V_S.
//
// Only the bonds act: the balls are 2e-5 R apart (bonds.gap = 1e-4 bonds them), a gap the wave, whose
// neighbours' relative displacements stay below 1 % of it, never closes, so no linear contact forms (the
// test checks it every step); the link stiffnesses are the bond's, k_n = kn_bar A, k_s = ks_bar A, with
// lever arm d/2 to the gap's middle, and the bending stiffness k_b = kn_bar I.
//
// P wave along x: a 3 x 3 cross-section; the links across x join balls moving together, so the result is
// that of an infinite lattice (18.5). Receivers: the mean u_x velocity of the planes i = 20 and 120.
// S wave along x polarised along y: one layer in z (the spin axis), wide in y; receivers: u_y of single
// balls on the centre line, i = 10 and 40. z-links join balls with the same u_y and the same spin about
// z, at a contact point on the spin axis, so they carry nothing in this mode (18.5): one layer is the
// infinite lattice along z (two layers gave records identical to the bit). The faces normal to y do
// matter (a narrow strip carries a flexural wave, 18.5 caveats): their rows lack a y-link, whose shear
// force, no longer cancelled, radiates from the source's corners from t = 0 (in a strip of 201 rows the
// measured S speed comes out 0.2 % low). No signal outruns V_P, the largest group velocity of the planar
// lattice (a Bloch-wave scan of its three branches over the Brillouin zone: long P waves along an axis),
// so the strip is wide enough that a front at 1.02 V_P from the corners reaches the centre line only
// after each receiver's window has closed (60 more rows change the records by 1e-11 of their peak within
// the windows, and a far end 36 d farther by 5e-11).
// Each window ends 2.8/f after the pulse's first arrival (its centre arrives 1.5/f after that and the
// wavelet is 2e-6 of its peak 1.3/f after the centre), before any reflection from the far end arrives.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <utility>
#include <vector>

#include "helpers.hpp"

using namespace bpm;

namespace {

constexpr double kR = 0.5e-3;         // ball radius [m]
constexpr double kGap = 2e-5 * kR;    // surface gap between neighbours [m]
constexpr double kD = 2.0 * kR + kGap;  // lattice spacing d [m]
constexpr double kRho = 2650.0;       // grain density [kg/m^3]
constexpr double kBondEc = 30e9;      // bond modulus: kn_bar = Ec/(2R) [Pa]
constexpr double kBondKnKs = 1.9;     // kn_bar/ks_bar (thesis Table 4.3)
constexpr double kWavelength = 30.0;  // Ricker peak wavelength, in spacings
constexpr double kAmplitude = 1e-4;   // source peak speed [m/s]: strains below 5e-8

/// Stiffnesses and inertia of the lattice as the solver builds it (physics.md 3, 4): ball mass and
/// moment of inertia, link normal, shear and bending stiffness [kg, kg m^2, N/m, N/m, N m/rad].
struct Links {
  double m = 4.0 / 3.0 * M_PI * kRho * kR * kR * kR;
  double I = 0.4 * m * kR * kR;
  double kn = kBondEc / (2.0 * kR) * M_PI * kR * kR;
  double ks = kn / kBondKnKs;
  double kb = kBondEc / (2.0 * kR) * 0.25 * M_PI * kR * kR * kR * kR;
  double vp() const { return kD * std::sqrt(kn / m); }
  double vs() const { return kD * std::sqrt(ks / (2.0 * m)); }
};

struct Lattice {
  int nx, ny, nz;
  Vec3 direction;    // of the source's pulse
  double frequency;  // Ricker peak frequency [Hz]
  double dt;         // fixed time step [s]
};

/// A scene of nx x ny x nz balls at spacing d from the origin, bonded to their axial neighbours; the
/// group "source" (the x = 0 plane) is driven by a Ricker pulse along `direction`.
std::string lattice_scene(const Lattice& L) {
  std::ostringstream s;
  s.precision(17);
  s << "[run]\nseed = 1\nsteps = 1\n[timestep]\nmode = \"fixed\"\nvalue = " << L.dt << "\n"
    << "[material]\ndensity = " << kRho << "\nEc = 30e9\nkn_ks = 1.9\nmu = 0.5\ndamping = 0.0\n"
    << "[material.parallel_bond]\nlambda = 1.0\nEc = " << kBondEc << "\nkn_ks = " << kBondKnKs
    << "\nsigma_c_mean = 1e12\ntau_c_mean = 1e12\n[balls]\nsource = \"list\"\n";
  for (int i = 0; i < L.nx; ++i)
    for (int j = 0; j < L.ny; ++j)
      for (int k = 0; k < L.nz; ++k)
        s << "[[balls.list]]\nx = [" << kD * i << ", " << kD * j << ", " << kD * k << "]\nradius = " << kR << "\n";
  s << "[bonds]\ninstall = \"touching\"\ngap = 1e-4\n"
    << "[[groups]]\nname = \"source\"\nshape = \"box\"\nlo = [" << -0.25 * kD << ", -10.0, -10.0]\nhi = [" << 0.25 * kD
    << ", 10.0, 10.0]\n"
    << "[[sources]]\nname = \"plane\"\ngroup = \"source\"\nwavelet = \"ricker\"\nfrequency = " << L.frequency
    << "\namplitude = " << kAmplitude << "\ndirection = [" << L.direction.x() << ", " << L.direction.y() << ", "
    << L.direction.z() << "]\n"
    << "[output]\nfile = \"" << test::scratch("lattice.h5") << "\"\nprogress = false\n";
  return s.str();
}

/// Ball index of lattice site (i, j, k), in the order lattice_scene lists them.
Index site(const Lattice& L, int i, int j, int k) { return static_cast<Index>((i * L.ny + j) * L.nz + k); }

/// Velocity component along `e`, averaged over each receiver's balls, every step up to n_steps.
struct Records {
  std::vector<std::vector<double>> v;
  std::int64_t max_contacts = 0;
  std::int64_t min_bonds = 0;
  std::size_t bonds = 0;
};

Records run_lattice(const Lattice& L, const std::vector<std::vector<Index>>& receivers, const Vec3& e,
                    std::int64_t n_steps) {
  Simulation s;
  build_simulation(parse_scene(lattice_scene(L), "lattice"), s);
  REQUIRE(s.sources.size() == 1);
  REQUIRE(s.sources[0].balls.size() == static_cast<std::size_t>(L.ny * L.nz));
  // the solver's stiffnesses and inertia are the ones the predictions use
  const Links k;
  REQUIRE(s.balls.mass[0] == Approx(k.m).epsilon(1e-12));
  REQUIRE(s.balls.inertia[0] == Approx(k.I).epsilon(1e-12));
  REQUIRE(s.bonds[0].kn * s.bonds[0].area() == Approx(k.kn).epsilon(1e-12));
  REQUIRE(s.bonds[0].ks * s.bonds[0].area() == Approx(k.ks).epsilon(1e-12));
  REQUIRE(s.bonds[0].kn * s.bonds[0].I() == Approx(k.kb).epsilon(1e-12));
  Records r;
  r.bonds = s.bonds.size();
  r.min_bonds = static_cast<std::int64_t>(s.bonds.size());
  r.v.assign(receivers.size(), {});
  for (auto& v : r.v) v.reserve(n_steps);
  for (std::int64_t n = 0; n < n_steps; ++n) {
    s.cycle();
    r.max_contacts = std::max(r.max_contacts, s.n_contacts);
    r.min_bonds = std::min(r.min_bonds, s.n_bonds_intact);
    for (std::size_t q = 0; q < receivers.size(); ++q) {
      double sum = 0.0;
      for (Index b : receivers[q]) sum += s.balls.v[b].dot(e);
      r.v[q].push_back(sum / static_cast<double>(receivers[q].size()));
    }
  }
  return r;
}

/// Lag (in samples, with sub-sample refinement) at which sum_n a[n] b[n + lag] peaks, lag >= 0.
double peak_lag(const std::vector<double>& a, const std::vector<double>& b) {
  const std::int64_t na = static_cast<std::int64_t>(a.size()), nb = static_cast<std::int64_t>(b.size());
  auto corr = [&](std::int64_t lag) {
    double c = 0.0;
    for (std::int64_t n = 0; n < na && n + lag < nb; ++n) c += a[n] * b[n + lag];
    return c;
  };
  std::int64_t best = 1;
  double cbest = corr(1);
  for (std::int64_t lag = 2; lag + 1 < nb; ++lag) {
    const double c = corr(lag);
    if (c > cbest) cbest = c, best = lag;
  }
  const double cm = corr(best - 1), cp = corr(best + 1);
  return static_cast<double>(best) + 0.5 * (cm - cp) / (cm - 2.0 * cbest + cp);
}

/// Delay [s] at which the records of a Ricker pulse of peak frequency f, dx apart, cross-correlate best
/// in a lattice whose acoustic branch is omega(q), increasing on (0, pi/d): the peak near dx/v0 of
///   C(tau) = int_0^inf |V(w)|^2 cos(w tau - q(w) dx) dw,   |V(w)|^2 ~ (w/wp)^4 exp(-2 (w/wp)^2),
/// |V| the Ricker wavelet's amplitude spectrum, and q(w) from the branch at the frequency the
/// central-difference step sees, (2/dt) sin(w dt/2) (its exact dispersion for any linear mode).
double predicted_delay(const std::function<double(double)>& omega, double f, double dx, double dt, double v0) {
  const double wp = 2.0 * M_PI * f, q_top = M_PI / kD, w_top = omega(q_top);
  constexpr int kPoints = 4000;
  const double h = 4.0 * wp / kPoints;  // the weight at 4 wp is 3e-12 of its peak
  std::vector<double> w, q, p;
  for (int k = 1; k <= kPoints; ++k) {
    const double wk = k * h, wl = 2.0 / dt * std::sin(0.5 * wk * dt);
    if (wl >= w_top) break;  // above the band: no propagation
    double lo = 0.0, hi = q_top;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (omega(mid) < wl ? lo : hi) = mid;
    }
    const double x = wk / wp;
    w.push_back(wk), q.push_back(0.5 * (lo + hi)), p.push_back(x * x * x * x * std::exp(-2.0 * x * x));
  }
  auto C = [&](double tau) {
    double c = 0.0;
    for (std::size_t k = 0; k < w.size(); ++k) c += p[k] * std::cos(w[k] * tau - q[k] * dx);
    return c;
  };
  // golden-section search over +-0.25/f about dx/v0: the main lobe of the wavelet's autocorrelation
  // spans +-0.4/f, and dispersion moves the peak by 0.3 % of dx/v0, at most 0.01/f here
  double a = dx / v0 - 0.25 / f, b = dx / v0 + 0.25 / f;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), c1 = C(x1), c2 = C(x2);
  for (int it = 0; it < 200 && b - a > 1e-9 * dx / v0; ++it) {
    if (c1 > c2) b = x2, x2 = x1, c2 = c1, x1 = b - g * (b - a), c1 = C(x1);
    else a = x1, x1 = x2, c1 = c2, x2 = a + g * (b - a), c2 = C(x2);
  }
  return 0.5 * (a + b);
}

/// Acoustic branch of the P wave along x (18.5): omega = 2 sqrt(k_n/m) sin(qd/2).
double omega_p(const Links& k, double q) { return 2.0 * std::sqrt(k.kn / k.m) * std::sin(0.5 * q * kD); }

/// Acoustic branch of the S wave along x polarised along y, spins free (18.5): the lower root of
///   (4 k_s s^2 - m w^2)(k_s d^2 (1 + c^2) + 4 k_b s^2 - I w^2) = 4 k_s^2 d^2 s^2 c^2.
double omega_s(const Links& k, double q) {
  const double s = std::sin(0.5 * q * kD), c = std::cos(0.5 * q * kD);
  const double a = 4.0 * k.ks * s * s, b = k.ks * kD * kD * (1.0 + c * c) + 4.0 * k.kb * s * s;
  const double cross = 4.0 * k.ks * k.ks * kD * kD * s * s * c * c;
  // m I w^4 - (a I + b m) w^2 + (a b - cross) = 0; lower root, written to avoid cancellation
  const double B = a * k.I + b * k.m, C = a * b - cross;
  const double w2 = 2.0 * C / (B + std::sqrt(B * B - 4.0 * k.m * k.I * C));
  return std::sqrt(std::max(w2, 0.0));
}

struct Speed {
  double measured, dispersive, long_wave;
};

/// Measured speed between two receivers at x1, x2 (the records are cut at their windows' ends) and the
/// two predictions.
Speed measure(const Records& r, double x1, double x2, std::int64_t end1, std::int64_t end2, double f, double dt,
              double v0, const std::function<double(double)>& omega) {
  const std::vector<double> a(r.v[0].begin(), r.v[0].begin() + end1), b(r.v[1].begin(), r.v[1].begin() + end2);
  const double dx = x2 - x1;
  return {dx / (peak_lag(a, b) * dt), dx / predicted_delay(omega, f, dx, dt, v0), v0};
}

}  // namespace

TEST_CASE("waves in a bonded simple cubic lattice travel at its exact P and S speeds", "[waves][lattice][heavy]") {
  const auto start = std::chrono::steady_clock::now();
  const Links k;
  // below the solver's own critical-step estimate for either lattice (0.29 and 0.36 sqrt(m/k_n)); the
  // planar lattice's highest frequency, 3.24 sqrt(k_n/m), is stable up to 0.62 sqrt(m/k_n)
  const double dt = 0.25 * std::sqrt(k.m / k.kn);
  auto steps = [&](double t) { return static_cast<std::int64_t>(std::ceil(t / dt)); };

  // --- P: 3 x 3 cross-section, receivers the mean u_x velocity of the planes i = 20 and 120 ---
  const double vp = k.vp(), fp = vp / (kWavelength * kD);
  const Lattice P{181, 3, 3, Vec3::UnitX(), fp, dt};
  const int p1 = 20, p2 = 120;
  std::vector<std::vector<Index>> planes(2);
  for (int j = 0; j < P.ny; ++j)
    for (int l = 0; l < P.nz; ++l) planes[0].push_back(site(P, p1, j, l)), planes[1].push_back(site(P, p2, j, l));
  // window of a receiver at x: to 2.8/f after the first arrival x/v; the far end's reflection starts
  // back at 0.2/f + (2 x_end - x)/v (the wavelet is 2e-6 of its peak 1.3/f before its centre)
  auto window_p = [&](int i) { return i * kD / vp + 2.8 / fp; };
  const double x_end_p = (P.nx - 1) * kD;
  REQUIRE(0.2 / fp + (2.0 * x_end_p - p2 * kD) / vp > window_p(p2));
  const Records rp = run_lattice(P, planes, Vec3::UnitX(), steps(window_p(p2)));
  const Speed sp = measure(rp, p1 * kD, p2 * kD, steps(window_p(p1)), steps(window_p(p2)), fp, dt, vp,
                           [&](double q) { return omega_p(k, q); });

  // --- S: one layer in z, 489 rows in y; receivers the u_y velocity of the centre line at i = 10 and 40 ---
  const double vs = k.vs(), fs = vs / (kWavelength * kD);
  const Lattice S{94, 489, 1, Vec3::UnitY(), fs, dt};
  const int s1 = 10, s2 = 40, jc = (S.ny - 1) / 2;
  const std::vector<std::vector<Index>> line{{site(S, s1, jc, 0)}, {site(S, s2, jc, 0)}};
  auto window_s = [&](int i) { return i * kD / vs + 2.8 / fs; };
  // the faces normal to y: a front at 1.02 V_P from the source's corners reaches the centre line late
  for (int i : {s1, s2}) REQUIRE(std::hypot(i * kD, jc * kD) / (1.02 * vp) > window_s(i));
  // the far end: the pulse's front reaches it at 0.2/f + x_end/v_s, a reflection comes back at v_p at most
  const double x_end_s = (S.nx - 1) * kD;
  REQUIRE(0.2 / fs + x_end_s / vs + (x_end_s - s2 * kD) / vp > window_s(s2));
  const Records rs = run_lattice(S, line, Vec3::UnitY(), steps(window_s(s2)));
  const Speed ss = measure(rs, s1 * kD, s2 * kD, steps(window_s(s1)), steps(window_s(s2)), fs, dt, vs,
                           [&](double q) { return omega_s(k, q); });

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto pct = [](double a, double b) { return 100.0 * (a / b - 1.0); };
  std::printf("lattice waves, Ricker of wavelength %.0f d: P %.2f m/s measured, predicted %.2f dispersive (%+.4f %%) and "
              "%.2f long-wave (%+.3f %%); S %.2f m/s measured, predicted %.2f dispersive (%+.4f %%) and %.2f long-wave "
              "(%+.3f %%; locked spins would give %.2f); %.1f s\n",
              kWavelength, sp.measured, sp.dispersive, pct(sp.measured, sp.dispersive), sp.long_wave,
              pct(sp.measured, sp.long_wave), ss.measured, ss.dispersive, pct(ss.measured, ss.dispersive), ss.long_wave,
              pct(ss.measured, ss.long_wave), kD * std::sqrt(k.ks / k.m), seconds);

  // only the bonds acted: every axial pair bonded, none broken, no linear contact ever closed
  for (const auto* r : {&rp, &rs}) {
    CHECK(r->max_contacts == 0);
    CHECK(r->min_bonds == static_cast<std::int64_t>(r->bonds));
  }
  for (const auto& [L, r] : {std::pair{P, &rp}, std::pair{S, &rs}})
    CHECK(r->bonds == static_cast<std::size_t>((L.nx - 1) * L.ny * L.nz + L.nx * (L.ny - 1) * L.nz + L.nx * L.ny * (L.nz - 1)));
  CHECK(sp.measured == Approx(sp.long_wave).epsilon(0.01));
  CHECK(ss.measured == Approx(ss.long_wave).epsilon(0.01));
  CHECK(sp.measured == Approx(sp.dispersive).epsilon(0.0005));
  CHECK(ss.measured == Approx(ss.dispersive).epsilon(0.0005));
}

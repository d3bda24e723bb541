// SPDX-License-Identifier: MIT
// Waves (docs/physics.md 18): the source pulses, the dashpot update, a quiet end on a bonded bar of
// equal balls against a free one, and the refusals of [[receivers]], [[sources]], [[quiet_boundaries]].
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "helpers.hpp"

using namespace bpm;

namespace {

constexpr double R = 0.5e-3;    // ball radius [m]
constexpr int N = 300;          // balls in the bar
constexpr double kRho = 2650.0; // grain density [kg/m^3]

/// A bar of N equal balls along x, touching and bonded; the contact modulus is 1e-7 of the bond's,
/// so the bar is a chain of linear springs (the bond alone). `extra` is appended to the scene.
std::string bar_scene(const std::string& extra) {
  std::ostringstream s;
  s.precision(17);
  s << "[run]\nseed = 1\nsteps = 1\n[timestep]\nmode = \"fixed\"\nvalue = 2e-9\n"
    << "[material]\ndensity = " << kRho << "\nEc = 1e3\nkn_ks = 1.9\nmu = 0.0\ndamping = 0.0\n"
    << "[material.parallel_bond]\nlambda = 1.0\nEc = 30e9\nkn_ks = 2.5\nsigma_c_mean = 1e12\ntau_c_mean = 1e12\n"
    << "[balls]\nsource = \"list\"\n";
  for (int i = 0; i < N; ++i)
    s << "[[balls.list]]\nx = [" << 2.0 * R * i << ", 0.0, 0.0]\nradius = " << R << (i == N - 1 ? "\ngroup = \"end\"" : "")
      << (i == 0 ? "\ngroup = \"start\"" : "") << "\n";
  s << "[bonds]\ninstall = \"touching\"\n[output]\nfile = \"" << test::scratch("bar.h5") << "\"\nprogress = false\n" << extra;
  return s.str();
}

/// Mechanical energy of the bar: kinetic energy plus the strain energy of its bonds [J].
double bar_energy(const Simulation& s) { return s.kinetic_energy() + test::strain_energy(s); }

struct BarResult {
  double incident = 0.0, reflected = 0.0, quiet_work = 0.0, residual = 0.0;
};

/// A Ricker pulse along the bar from its first ball; the energy in the bar when the pulse is in the
/// middle on its way out (incident) and after it came back there from the far end (reflected).
BarResult bar_pulse(bool quiet) {
  // long-wave P speed d sqrt(k/m) of the chain (docs/physics.md 18.4), for the far end's impedance
  Simulation probe;
  build_simulation(parse_scene(bar_scene(""), "bar"), probe);
  const double k = probe.bonds[0].kn * probe.bonds[0].area(), m = probe.balls.mass[0], d = 2.0 * R;
  const double vp = d * std::sqrt(k / m), f = vp / (30.0 * d);  // a wavelength of 30 balls
  const double A = d * d, rho = m / (A * d);                    // rho V_P A = sqrt(k m)
  std::ostringstream extra;
  extra.precision(17);
  extra << "[monitors]\nenergy = true\n[[sources]]\nname = \"pulse\"\ngroup = \"start\"\nwavelet = \"ricker\"\nfrequency = " << f
        << "\namplitude = 1e-3\ndirection = [1.0, 0.0, 0.0]\n";
  if (quiet)
    extra << "[[quiet_boundaries]]\ngroup = \"end\"\nnormal = [1.0, 0.0, 0.0]\narea = " << A << "\ndensity = " << rho
          << "\np_wave_speed = " << vp << "\ns_wave_speed = " << vp / std::sqrt(2.5) << "\n";
  Simulation s;
  build_simulation(parse_scene(bar_scene(extra.str()), "bar"), s);
  REQUIRE(s.sources.size() == 1);
  REQUIRE(s.quiet.dashpots.size() == (quiet ? 1u : 0u));
  const double travel = (N - 1) * d / vp, pulse_end = 3.0 / f;  // Ricker: 2 t0 with t0 = 1.5/f
  BarResult r;
  auto run_to = [&](double t) { while (s.time < t) s.cycle(); };
  run_to(pulse_end + 0.5 * travel);  // the whole pulse is in the bar, in its middle
  r.incident = bar_energy(s);
  run_to(pulse_end + 1.5 * travel);  // to the far end and back to the middle
  r.reflected = bar_energy(s);
  r.quiet_work = s.energy.quiet;
  r.residual = s.energy.residual() / s.energy.boundary;
  return r;
}

}  // namespace

TEST_CASE("source pulses: one sine period after the delay, a Ricker wavelet centred on it", "[waves]") {
  WaveSource s;
  s.frequency = 1e6, s.delay = 2e-6, s.amplitude = 0.5;
  CHECK(s.speed(1.9e-6) == 0.0);
  CHECK(s.speed(2e-6 + 0.25e-6) == Approx(0.5));   // a quarter period in
  CHECK(s.speed(2e-6 + 0.75e-6) == Approx(-0.5));
  CHECK(s.speed(3.01e-6) == 0.0);
  CHECK(s.end_time() == Approx(3e-6));
  s.wavelet = WaveSource::Wavelet::Ricker;
  CHECK(s.speed(2e-6) == Approx(0.5));
  const double tz = 1.0 / (M_PI * 1e6 * std::sqrt(2.0));  // zero crossings at tau = +-1/(pi f sqrt 2)
  CHECK(std::abs(s.speed(2e-6 + tz)) < 1e-12);
  CHECK(s.speed(2e-6 + 1e-6) == Approx(0.5 * (1.0 - 2.0 * M_PI * M_PI) * std::exp(-M_PI * M_PI)));
  CHECK(s.end_time() == Approx(4e-6));
}

TEST_CASE("dashpot update: the kinetic energy a free ball loses is the dashpot's work", "[waves]") {
  Dashpot d;
  d.normal = Vec3(0.6, 0.8, 0.0), d.cn = 3.0, d.cs = 1.0;
  const double m = 0.05, hv = 1e-4;
  Vec3 v(1.0, -2.0, 0.5);
  double lost = 0.0, work = 0.0;
  for (int k = 0; k < 200; ++k) {
    double w;
    const Vec3 v_new = dashpot_velocity(d, v, Vec3::Zero(), hv, m, w);
    // the trapezoidal rule: m (v_new - v) = -C (v + v_new)/2 hv
    const Vec3 mean = 0.5 * (v + v_new);
    const Vec3 Cm = d.cn * mean.dot(d.normal) * d.normal + d.cs * (mean - mean.dot(d.normal) * d.normal);
    CHECK((m * (v_new - v) + Cm * hv).norm() < 1e-15);
    lost += 0.5 * m * (v.squaredNorm() - v_new.squaredNorm());
    work += w;
    v = v_new;
  }
  CHECK(work == Approx(lost).epsilon(1e-12));
  // the normal part decays as exp(-cn t / m), the tangential as exp(-cs t / m): the trapezoidal
  // rule errs by (cn dt / m)^3 / 12 per step, 3.6e-6 over these 200 steps
  const Vec3 v0(1.0, -2.0, 0.5), n = d.normal;
  const double t = 200 * hv;
  CHECK(v.dot(n) == Approx(v0.dot(n) * std::exp(-d.cn * t / m)).epsilon(1e-5));
  CHECK((v - v.dot(n) * n).norm() == Approx((v0 - v0.dot(n) * n).norm() * std::exp(-d.cs * t / m)).epsilon(1e-5));
}

TEST_CASE("a quiet end absorbs a pulse a free end sends back", "[waves][energy][heavy]") {
  const BarResult freed = bar_pulse(false), quiet = bar_pulse(true);
  const double absorbed_free = 1.0 - freed.reflected / freed.incident, absorbed_quiet = 1.0 - quiet.reflected / quiet.incident;
  std::printf("bar of %d balls, Ricker pulse of 30 balls' wavelength: free end absorbs %.4f %%, quiet end %.4f %% "
              "(dashpot work %.4f of the incident energy; ledger residual %.1e of the source's work)\n",
              N, 100.0 * absorbed_free, 100.0 * absorbed_quiet, quiet.quiet_work / quiet.incident, quiet.residual);
  CHECK(absorbed_free < 0.05);
  CHECK(absorbed_quiet > 0.95);
  CHECK(quiet.quiet_work == Approx(quiet.incident - quiet.reflected).epsilon(0.01));
  CHECK(std::abs(quiet.residual) < 1e-4);
  CHECK(std::abs(freed.residual) < 1e-4);
}

TEST_CASE("wave scenes refuse what they cannot do, naming the key", "[waves][scene]") {
  const std::string base = bar_scene("");
  auto refused = [&](const std::string& extra, const std::string& what) {
    std::string text = base + extra;
    try {
      Simulation s;
      build_simulation(parse_scene(text, "bar"), s);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(what) != std::string::npos);
      return;
    }
    FAIL("not refused: " << extra);
  };
  refused("[[receivers]]\nname = \"r\"\nposition = [0.0, 0.1, 0.0]\n", "receivers[0] r = [0, 0.1, 0] m is outside the sample");
  refused("[[receivers]]\nname = \"r\"\nline = { from = [0.0, 0.0, 0.0], to = [0.1, 0.0, 0.0], count = 0 }\n", "receivers[0].line.count");
  refused("[[receivers]]\nname = \"r\"\nball = 3\n[[receivers]]\nname = \"r\"\nball = 4\n", "a name another receiver has");
  refused("[[receivers]]\nname = \"a\"\nline = { from = [0.0, 0.0, 0.0], to = [0.1, 0.0, 0.0], count = 2 }\n"
          "[[receivers]]\nname = \"a_001\"\nball = 4\n", "makes receiver \"a_001\"");
  refused("[[receivers]]\nname = \"r\"\nball = 3000\n", "receivers[0].ball = 3000 is out of range");
  refused("[[sources]]\nname = \"s\"\nball = 0\nwavelet = \"sine\"\nfrequency = 1e8\namplitude = 1.0\n", "sources[0].frequency = 1e+08 Hz");
  refused("[[sources]]\nname = \"s\"\nball = 0\nwavelet = \"ricker\"\nfrequency = 1e6\ndelay = 1e-6\namplitude = 1.0\n",
          "sources[0].delay");
  refused("[[sources]]\nname = \"s\"\ngroup = \"nowhere\"\nwavelet = \"sine\"\nfrequency = 1e6\namplitude = 1.0\n",
          "sources[0].group = \"nowhere\" is not a group");
  refused("[[quiet_boundaries]]\ngroup = \"end\"\nnormal = [1.0, 0.0, 0.0]\narea = 1e-6\ndensity = 2000.0\np_wave_speed = -1.0\n"
          "s_wave_speed = 1.0\n", "quiet_boundaries[0].p_wave_speed");
  refused("[[quiet_boundaries]]\ngroup = \"missing\"\nnormal = [1.0, 0.0, 0.0]\narea = 1e-6\ndensity = 2000.0\n"
          "p_wave_speed = 1.0\ns_wave_speed = 1.0\n", "quiet_boundaries[0].group = \"missing\" is not a group");
  refused("[[quiet_boundaries]]\nshape = \"box\"\nfaces = [\"x+\", \"w\"]\nthickness = 1e-4\ndensity = 2000.0\n"
          "p_wave_speed = 1.0\ns_wave_speed = 1.0\n", "quiet_boundaries[0].faces holds \"w\"");
  std::string autodt = base + "[[receivers]]\nname = \"r\"\nball = 3\n";
  autodt.replace(autodt.find("mode = \"fixed\""), 14, "mode = \"auto\"");
  autodt.replace(autodt.find("value = 2e-9\n"), 13, "");
  CHECK_THROWS_WITH(parse_scene(autodt, "bar"), Catch::Contains("timestep.mode = \"fixed\""));
}

TEST_CASE("a shell quiet boundary shares each face's area among the face's balls", "[waves]") {
  // the bar's box has faces x- and x+ of (2R)^2 each; only its end balls lie within R/2 of them
  const std::string text = bar_scene("[[quiet_boundaries]]\nshape = \"box\"\nfaces = [\"x-\", \"x+\"]\nthickness = 0.25e-3\n"
                                     "density = 2000.0\np_wave_speed = 3000.0\ns_wave_speed = 2000.0\n");
  Simulation s;
  build_simulation(parse_scene(text, "bar"), s);
  REQUIRE(s.quiet.dashpots.size() == 2);
  for (const Dashpot& d : s.quiet.dashpots) {
    CHECK((d.ball == 0 || d.ball == N - 1));
    CHECK(d.normal.x() == (d.ball == 0 ? -1.0 : 1.0));
    CHECK(d.cn == Approx(2000.0 * 3000.0 * 4.0 * R * R));
    CHECK(d.cs == Approx(2000.0 * 2000.0 * 4.0 * R * R));
  }
}

// SPDX-License-Identifier: MIT
// Throughput benchmark (make bench) on a chapter's genesis sample (a sample file of `output.sample`): the
// thesis Table 4.3 micro-parameters, bonds on its touching pairs, loaded uniaxially to failure by two
// platens at --speed each, until the axial stress falls to 80 % of its peak (or --steps). Timed in windows
// of 100 steps and reported by phase, as JSON (printed, and appended to --out):
//   elastic  the windows after the platens' ramp whose axial stress is below half the peak;
//   burst    the windows from the stress first reaching 95 % of the peak to the stop: the failure burst;
//   loading  every window after the ramp (what a run cut short by --steps times, as make bench-peers does).
// For each: steps per second, contact updates per second (active contacts x steps / s; a bonded contact
// counts once), nanoseconds per contact update (per thread) and cracks; and the run's peak memory, per ball.
// Monitors, to measure what each costs: the energy ledger, acoustic emission, and --receivers N: N
// receivers on balls spread through the sample, recording every step into a scratch HDF5 file flushed every
// 1,000 steps (as a run's output is, every few seconds).
//   bpm_bench --sample FILE --threads T [--speed V] [--steps N] [--out FILE.json] [--energy 0|1] [--ae 0|1]
//             [--receivers N]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/memory.hpp"
#include "io/hdf5_file.hpp"
#include "io/scene.hpp"

using namespace bpm;

namespace {

void thesis_table_4_3(Simulation& s) {
  s.contact = kTable43Contact;
  s.bond = kTable43Bond;
  s.damping = 0.7;
}

Wall platen(const std::string& name, double z, double nz, double area, double speed) {
  Wall w;
  w.name = name, w.point = Vec3(0, 0, z), w.normal = Vec3(0, 0, nz), w.area_from = "", w.area = area;
  w.velocity = Vec3(0, 0, nz * speed), w.ramp_steps = 200;
  return w;
}

/// 100 steps of the loading: their wall time, the simulated time they advanced, the active contacts and axial
/// stress after them, and cracks.
struct Window {
  double seconds, simulated, contacts, stress;
  std::size_t cracks;
};

struct Phase {
  std::int64_t steps = 0;
  double seconds = 0.0, simulated = 0.0, updates = 0.0;
  std::size_t cracks = 0;
  void add(const Window& w, std::int64_t n) {
    steps += n, seconds += w.seconds, simulated += w.simulated, updates += w.contacts * static_cast<double>(n);
    cracks += w.cracks;
  }
  std::string json(int threads) const {
    const double sps = seconds > 0.0 ? steps / seconds : 0.0, cups = seconds > 0.0 ? updates / seconds : 0.0;
    char b[400];
    std::snprintf(b, sizeof b,
                  "{\"steps\": %lld, \"seconds\": %.3f, \"simulated_seconds\": %.6e, \"steps_per_second\": %.1f, "
                  "\"contacts\": %.0f, "
                  "\"contact_updates_per_second\": %.4g, \"ns_per_contact_update\": %.2f, \"cracks\": %zu}",
                  static_cast<long long>(steps), seconds, simulated, sps, steps > 0 ? updates / steps : 0.0, cups,
                  cups > 0.0 ? 1e9 * threads / cups : 0.0, cracks);
    return b;
  }
};

}  // namespace

int run_bench(int argc, char** argv) {
  int threads = 1;
  std::int64_t max_steps = 400000;
  double speed = 0.5;  // [m/s] each platen: failure in some 10^4 steps on the thesis cylinder
  std::string sample, out;
  bool ledger = false, ae = false;  // monitors on, to measure what they cost
  long receivers = 0;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--threads")) threads = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) max_steps = std::atoll(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--speed")) speed = std::atof(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--sample")) sample = argv[k + 1];
    else if (!std::strcmp(argv[k], "--out")) out = argv[k + 1];
    else if (!std::strcmp(argv[k], "--energy")) ledger = std::atoi(argv[k + 1]) != 0;
    else if (!std::strcmp(argv[k], "--ae")) ae = std::atoi(argv[k + 1]) != 0;
    else if (!std::strcmp(argv[k], "--receivers")) receivers = std::atol(argv[k + 1]);
    else sample.clear(), k = argc;
  }
  if (sample.empty() || threads < 1 || speed <= 0.0 || max_steps < 1 || receivers < 0) {
    std::fprintf(stderr, "usage: bpm_bench --sample FILE --threads T [--speed V] [--steps N] [--out FILE.json] "
                         "[--energy 0|1] [--ae 0|1] [--receivers N]\n");
    return 2;
  }
  omp_set_num_threads(threads);
  std::vector<Vec3> x;
  std::vector<double> R;
  read_sample(sample, x, R);
  Simulation s;
  thesis_table_4_3(s);
  s.balls.resize(x.size());
  double zlo = 1e300, zhi = -1e300, radius = 0.0;  // the sample's extent: platens on its ends, its section
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.balls.x[i] = x[i], s.balls.density[i] = s.contact.density;
    s.balls.set_radius(i, R[i], s.contact.Ec, s.contact.kn_ks);
    s.balls.mu[i] = s.contact.mu;
    zlo = std::min(zlo, x[i].z() - R[i]), zhi = std::max(zhi, x[i].z() + R[i]);
    radius = std::max(radius, std::hypot(x[i].x(), x[i].y()) + R[i]);
  }
  const double area = M_PI * radius * radius;
  s.walls = {platen("top", zhi, -1, area, speed), platen("bottom", zlo, 1, area, speed)};
  s.bond_rng.reseed(10000);
  s.prepare();
  s.install_bonds(1e-6);
  s.prepare();
  s.energy.on = ledger;
  if (ae) {  // V_S of the Table 4.3 sandstone, about 2660 m/s (physics.md 13.1)
    double rmean = 0.0;
    for (double r : s.balls.R) rmean += r / static_cast<double>(s.balls.size());
    s.ae.on = true, s.ae.event_duration = 4.0 * rmean / 2660.0;
  }
  const std::int64_t n_balls = static_cast<std::int64_t>(s.balls.size());
  for (long r = 0; r < std::min<long>(receivers, n_balls); ++r) {
    Receiver rc;
    rc.name = "r" + std::to_string(r), rc.array = "bench";
    rc.ball = static_cast<Index>(r * n_balls / receivers), rc.x0 = s.balls.x[rc.ball];
    s.receivers.list.push_back(rc);
  }
  struct Scratch {  // the receivers' file, removed however the bench ends (after `file` closes it)
    std::string path;
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } const scratch{(std::filesystem::temp_directory_path() / ("bpm_bench_" + std::to_string(getpid()) + ".h5")).string()};
  OutputFile file;
  if (s.receivers.on()) {
    Scene scene;
    scene.path = "bpm_bench", scene.text = "bench receivers", scene.seed = 10000;
    file.create(scratch.path, scene, s);
  }
  const std::int64_t bonds = s.n_bonds_intact, builds0 = s.neighbors.builds;
  std::vector<Window> windows;
  constexpr std::int64_t kWindow = 100;
  double peak = 0.0;
  bool failed = false;  // the stress fell to 80 % of its peak: the burst is whole
  for (std::int64_t k = 0; k < max_steps && !failed; k += kWindow) {
    const std::size_t cracks0 = s.cracks.size();
    const double time0 = s.time;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t j = 0; j < kWindow; ++j) {
      s.cycle();
      if (s.receivers.on()) file.receiver_row(s);
    }
    s.ae.closed.clear();  // the catalogue is not written: closed events are dropped, as a run's output takes them
    if (s.receivers.on() && (k + kWindow) % 1000 == 0) file.flush();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::int64_t active = 0;  // touching or bonded
    for (const Pair& p : s.pairs) active += (p.touching || (p.bond >= 0 && s.bonds[p.bond].intact)) ? 1 : 0;
    const double stress = s.walls[0].stress;
    windows.push_back({sec, s.time - time0, static_cast<double>(active), stress, s.cracks.size() - cracks0});
    peak = std::max(peak, stress);
    failed = stress < 0.8 * peak && windows.size() > 10;  // post-peak
  }
  if (s.receivers.on()) file.close();
  Phase elastic, burst, loading;
  bool near_peak = false;
  for (std::size_t w = 3; w < windows.size(); ++w) {  // the first 300 steps: the platens' ramp
    loading.add(windows[w], kWindow);
    near_peak = near_peak || windows[w].stress >= 0.95 * peak;
    if (near_peak) burst.add(windows[w], kWindow);
    else if (windows[w].stress < 0.5 * peak) elastic.add(windows[w], kWindow);
  }
  const double mib = peak_memory_mib();
  char head[2048];
  std::snprintf(head, sizeof head,
                "{\"sample\": \"%s\", \"threads\": %d, \"energy_ledger\": %s, \"acoustic_emission\": %s, \"receivers\": %zu, "
                "\"balls\": %zu, "
                "\"bonds\": %lld, \"speed\": %g, \"dt\": %.4e, \"steps\": %lld, \"peak_stress\": %.4e, \"cracks\": %zu, "
                "\"list_rebuilds\": %lld, \"peak_memory_MiB\": %.1f, \"KiB_per_ball\": %.3f, "
                "\"Ec\": %.6e, \"kn_ks\": %.6g, \"Ec_bar\": %.6e, \"kn_ks_bar\": %.6g, ",
                sample.c_str(), threads, ledger ? "true" : "false", ae ? "true" : "false", s.receivers.list.size(),
                s.balls.size(),
                static_cast<long long>(bonds), speed, s.dt, static_cast<long long>(windows.size()) * kWindow, peak,
                s.cracks.size(), static_cast<long long>(s.neighbors.builds - builds0), mib,
                mib * 1024.0 / static_cast<double>(s.balls.size()), s.contact.Ec, s.contact.kn_ks, s.bond.Ec, s.bond.kn_ks);
  const std::string json = std::string(head) + "\"elastic\": " + elastic.json(threads) + ", \"burst\": " + burst.json(threads) +
                           ", \"loading\": " + loading.json(threads) + "}";
  std::printf("%s\n", json.c_str());
  if (!out.empty()) std::ofstream(out, std::ios::app) << json << "\n";
  if (!failed) std::fprintf(stderr, "bpm_bench: no failure within %lld steps: the burst is not whole\n",
                           static_cast<long long>(max_steps));
  return failed ? 0 : 3;
}

int main(int argc, char** argv) {
  try {
    return run_bench(argc, argv);
  } catch (const std::exception& e) {  // a bad sample, an instability, a full disk: no JSON, exit 1
    std::fprintf(stderr, "bpm_bench: %s\n", e.what());
    return 1;
  }
}

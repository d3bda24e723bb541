// SPDX-License-Identifier: MIT
// Throughput benchmark (make bench): a bonded cylinder with the thesis Table 4.3
// micro-parameters under uniaxial compression. Prints and writes JSON: balls, contacts, bonds,
// steps per second, contact updates per second (active contacts x steps / s; a bonded contact
// counts once), nanoseconds per contact update and peak memory.
//   bpm_bench --scale S --threads T --steps N --sample FILE --out FILE.json [--energy 1] [--ae 1]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/memory.hpp"
#include "io/hdf5_file.hpp"
#include "io/scene.hpp"

using namespace bpm;

namespace {

Wall plane(const std::string& name, double z, double nz) {
  Wall w;
  w.name = name, w.point = Vec3(0, 0, z), w.normal = Vec3(0, 0, nz), w.area_from = "";
  return w;
}

void thesis_table_4_3(Simulation& s) {
  s.contact = ContactParams{3400.0, 37.9e9, 1.9, 0.6};
  s.bond = BondParams{1.0, 38.9e9, 1.9, 156e6, 35e6, 156e6, 35e6, 1.0};
  s.damping = 0.7;
}

}  // namespace

int main(int argc, char** argv) {
  double scale = 1.0;  // specimen size factor: 1 is the thesis cylinder (r 5 mm, h 20 mm, ~10,600 balls)
  int threads = 1;
  std::int64_t steps = 2000;
  std::string sample, out;
  bool ledger = false, ae = false;  // monitors on, to measure what they cost
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--scale")) scale = std::atof(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--threads")) threads = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) steps = std::atoll(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--sample")) sample = argv[k + 1];
    else if (!std::strcmp(argv[k], "--out")) out = argv[k + 1];
    else if (!std::strcmp(argv[k], "--energy")) ledger = std::atoi(argv[k + 1]) != 0;
    else if (!std::strcmp(argv[k], "--ae")) ae = std::atoi(argv[k + 1]) != 0;
    else {
      std::fprintf(stderr, "usage: bpm_bench --scale S --threads T --steps N --sample FILE --out FILE.json [--energy 0|1] [--ae 0|1]\n");
      return 2;
    }
  }
  omp_set_num_threads(threads);
  const double rc = 5e-3 * scale, h = 20e-3 * scale;
  Scene scene;  // provenance of the sample file
  scene.path = "bpm_bench", scene.text = "bench sample, scale " + std::to_string(scale), scene.seed = 10000;

  Simulation s;
  thesis_table_4_3(s);
  Wall cyl;
  cyl.name = "cylinder", cyl.shape = WallShape::Cylinder, cyl.radius = rc, cyl.normal = Vec3::UnitZ(), cyl.height = h;
  Wall top = plane("top", 0.5 * h, -1), bottom = plane("bottom", -0.5 * h, 1);
  top.area = bottom.area = M_PI * rc * rc;
  // The sample: read from --sample when that file exists, else packed (and written there when given).
  std::vector<Vec3> x;
  std::vector<double> R;
  if (sample.empty() || !std::filesystem::exists(sample)) {
    s.walls = {cyl, top, bottom};
    PackingSpec ps;
    ps.region.kind = Region::Kind::Cylinder, ps.region.radius = rc, ps.region.height = h;
    ps.rmin = 0.14e-3, ps.rmax = 0.392e-3, ps.porosity = 0.36, ps.seed = 10000;
    const auto t0 = std::chrono::steady_clock::now();
    pack_balls(s, ps, true);
    std::fprintf(stderr, "packed %zu balls in %.1f s\n", s.balls.size(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!sample.empty()) write_sample(sample, scene, s);
    x = s.balls.x, R = s.balls.R;
    s = Simulation();
    thesis_table_4_3(s);
  } else {
    read_sample(sample, x, R);
  }
  s.balls.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    s.balls.x[i] = x[i], s.balls.density[i] = s.contact.density;
    s.balls.set_radius(i, R[i], s.contact.Ec, s.contact.kn_ks);
    s.balls.mu[i] = s.contact.mu;
  }
  // Uniaxial compression: no cylinder, platens approach at 0.05 m/s each after a short ramp.
  top.velocity = Vec3(0, 0, -0.05), bottom.velocity = Vec3(0, 0, 0.05);
  top.ramp_steps = bottom.ramp_steps = 200;
  s.walls = {top, bottom};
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
  for (int k = 0; k < 200; ++k) s.cycle();  // warm-up
  const std::int64_t builds0 = s.neighbors.builds;
  std::int64_t active_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) {
    s.cycle();
    if (k % 100 == 0) {  // sample the number of active contacts (touching or bonded)
      std::int64_t a = 0;
      for (const Pair& p : s.pairs) a += (p.touching || (p.bond >= 0 && s.bonds[p.bond].intact)) ? 1 : 0;
      active_sum += a;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t cracks = s.cracks.size();
  const double active = static_cast<double>(active_sum) / static_cast<double>((steps + 99) / 100);
  const double sps = steps / wall, cups = active * sps;
  char json[1024];
  std::snprintf(json, sizeof json,
                "{\"scale\": %g, \"threads\": %d, \"energy_ledger\": %s, \"acoustic_emission\": %s, \"balls\": %zu, \"contacts\": %.0f, \"bonds\": %lld, "
                "\"verlet_pairs\": %zu, \"steps\": %lld, \"seconds\": %.3f, \"steps_per_second\": %.1f, "
                "\"contact_updates_per_second\": %.4g, \"ns_per_contact_update\": %.2f, \"list_rebuilds\": %lld, \"cracks\": %zu, "
                "\"dt\": %.4e, \"peak_memory_MiB\": %.1f}",
                scale, threads, ledger ? "true" : "false", ae ? "true" : "false", s.balls.size(), active, static_cast<long long>(s.n_bonds_intact), s.pairs.size(),
                static_cast<long long>(steps), wall, sps, cups, 1e9 * threads / cups,
                static_cast<long long>(s.neighbors.builds - builds0), cracks, s.dt, peak_memory_mib());
  std::printf("%s\n", json);
  if (!out.empty()) std::ofstream(out, std::ios::app) << json << "\n";
  return 0;
}

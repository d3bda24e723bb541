// SPDX-License-Identifier: MIT
// bpm: bonded-particle model solver (docs/output.md for exit codes). `bpm --help`, `bpm run --help`.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include "core/version.hpp"
#include "genesis/packing.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_layout.hpp"
#include "driver/build.hpp"
#include "driver/run.hpp"
#include "io/scene.hpp"
#include "io/scene_reader.hpp"

namespace {

/// Nanoseconds per bonded pair and step on one thread: the order of `make bench` (docs/benchmarks.md),
/// for check's wall-time guess only.
constexpr double kNsPerPair = 120.0;

std::string version_text() { return std::string("bpm ") + bpm::solver_version() + " (git " + bpm::git_commit() + ")"; }

/// What `bpm check` prints: what the scene makes and what its run would cost.
/// `sim` is the scene's simulation as built for a run, or null for a packing (the genesis is the run).
void print_summary(const std::string& path, const bpm::Scene& scene, const bpm::Simulation* sim_built) {
  std::printf("%s: valid scene\n", path.c_str());
  const int threads = scene.threads > 0 ? scene.threads : omp_get_max_threads();
  if (scene.balls.kind == bpm::BallSource::Kind::Packing) {
    const bpm::PackingSpec& ps = scene.balls.packing;
    const double n = ps.count > 0 ? static_cast<double>(ps.count)
                                  : bpm::ball_count_exact(ps.region.volume(), ps.porosity, ps.rmin, ps.rmax);
    std::printf("  balls      about %.0f, packed by genesis (radii %g to %g m)\n", n, ps.rmin, ps.rmax);
  } else {
    const bpm::Simulation& sim = *sim_built;
    std::int64_t bonds = 0;
    for (const bpm::ParallelBond& b : sim.bonds) bonds += b.intact;
    std::printf("  balls      %zu (%s)\n", sim.balls.size(),
                scene.balls.kind == bpm::BallSource::Kind::File ? scene.balls.file.c_str() : "listed");
    std::printf("  bonds      %lld parallel bonds, %zu joint contacts, %zu walls\n", static_cast<long long>(bonds),
                sim.joint_contacts.size(), sim.walls.size());
    std::printf("  time step  %.4g s (%s; critical estimate %.4g s)\n", sim.dt,
                scene.timestep.fixed ? "fixed" : "auto", sim.dt_critical);
    double steps = static_cast<double>(scene.steps);
    if (scene.duration > 0.0 && sim.dt > 0.0) {
      const double by_time = scene.duration / sim.dt;
      steps = steps > 0.0 ? std::min(steps, by_time) : by_time;
    }
    std::printf("  run        %.0f steps, %.4g s simulated%s\n", steps, steps * sim.dt,
                scene.stops.empty() ? "" : ", or less at a stop rule");
    const double pairs = static_cast<double>(std::max<std::size_t>(sim.pairs.size(), 1));
    std::printf("  wall time  %s %.2g s on %d thread%s (%.0f ns per listed pair and step)\n",
                scene.stops.empty() ? "roughly" : "at most about", steps * pairs * kNsPerPair * 1e-9 / threads, threads,
                threads == 1 ? "" : "s", kNsPerPair);
  }
  std::printf("  output     %s%s%s\n", scene.output.file.c_str(), scene.output.sample.empty() ? "" : ", sample ",
              scene.output.sample.c_str());
  std::printf("  monitors   energy ledger %s, acoustic emission %s, %zu receiver sets%s\n",
              scene.energy ? (scene.joint_zone ? "on (with a joint zone)" : "on") : "off",
              scene.ae_shear_wave_speed > 0.0 ? "on" : "off", scene.receivers.size(),
              sim_built && !sim_built->receivers.list.empty()
                  ? (" (" + std::to_string(sim_built->receivers.list.size()) + " balls)").c_str() : "");
}

int run(const std::string& path, const std::vector<std::string>& settings, bool check_only, bool fresh) {
  std::string output;  // the run's output file, for messages
  try {
    const bpm::Scene scene = bpm::load_scene(path, settings);
    output = scene.output.file;
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (check_only) {
      // Balls from a sample file or a list are built as a run would build them, so the checks on
      // the balls, walls, joints and exclusions apply; a packing is the genesis run itself.
      bpm::Simulation sim;
      const bool packing = scene.balls.kind == bpm::BallSource::Kind::Packing;
      if (!packing) bpm::build_simulation(scene, sim);
      bpm::check_output_folders(scene);
      print_summary(path, scene, packing ? nullptr : &sim);
      return 0;
    }
    bpm::RunOptions opt;
    opt.fresh = fresh;
    const bpm::RunResult r = bpm::run_scene(scene, opt);
    if (r.signal != 0) {
      std::fprintf(stderr, "\ninterrupted by %s after step %lld; %s\n", r.signal == SIGINT ? "SIGINT" : "SIGTERM",
                   static_cast<long long>(r.steps),
                   scene.output.checkpoint_interval > 0 ? "checkpoint written: the same command resumes"
                                                        : "no checkpoint configured: the same command starts over");
      return 128 + r.signal;
    }
    if (r.already_complete) {
      std::fprintf(stderr, "already complete: %s holds this scene's finished run (--fresh runs it again)\n",
                   scene.output.file.c_str());
      return 0;
    }
    std::fprintf(stderr, "done: %lld steps, t = %.6e s, %.1f s wall, %d threads", static_cast<long long>(r.steps), r.time,
                 r.wall_seconds, omp_get_max_threads());
    if (r.wall_seconds > r.process_seconds)
      std::fprintf(stderr, " (resumed: %.1f s in this process, the rest before its checkpoint)", r.process_seconds);
    std::fprintf(stderr, ", peak memory %.0f MiB", r.peak_memory_mib);
    std::fprintf(stderr, "\n");
    return 0;
  } catch (const bpm::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const bpm::InstabilityError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const bpm::OutputError& e) {
    // The output keeps what its last successful flush wrote and the checkpoint stays, so the same command
    // resumes once the file can be written. Exit at once: HDF5's exit handler would close the file whose
    // write failed and crash (libhdf5 1.10).
    std::fprintf(stderr, "output error (output.file = \"%s\"): %s\n", output.c_str(), e.what());
    std::fflush(nullptr);
    std::_Exit(4);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bpm: bonded-particle model solver for rock (docs/ for the physics, scenes and output)", "bpm"};
  app.set_version_flag("--version", version_text());
  app.require_subcommand(1);
  std::string scene;
  std::vector<std::string> settings;
  bool fresh = false;
  const auto scene_options = [&](CLI::App* sub) {
    sub->add_option("scene", scene, "scene file (TOML, docs/scenes.md); relative paths in it are relative to its folder")
        ->required();
    sub->add_option("--set", settings, "set a scene key before validation, e.g. --set run.steps=1000 or "
                                       "--set walls[1].velocity=[0,0,-0.05] (repeatable)")
        ->type_name("KEY.PATH=VALUE")
        ->allow_extra_args(false);
  };
  CLI::App* run_cmd = app.add_subcommand("run", "run a scene (resumes from its checkpoint if one exists)");
  scene_options(run_cmd);
  run_cmd->add_flag("--fresh", fresh, "start over, replacing the output and its checkpoint");
  CLI::App* check_cmd = app.add_subcommand("check", "validate a scene and print what it would run");
  scene_options(check_cmd);
  CLI::App* version_cmd = app.add_subcommand("version", "print the version and the git commit");
  CLI::App* layout_cmd = app.add_subcommand("layout", "print every dataset the solver writes, with its units (docs/output.md)");
  std::vector<std::string> schema_scenes;
  CLI::App* schema_cmd = app.add_subcommand(
      "schema", "print the table of scene keys the validation reads for these scenes: type, default, allowed values (docs/scenes.md)");
  schema_cmd->add_option("scenes", schema_scenes, "valid scene files")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // help and --version to stdout, exit 0; a usage error to stderr
    return code == 0 ? 0 : 2;
  }
  if (version_cmd->parsed()) {
    std::printf("%s\n", version_text().c_str());
    return 0;
  }
  if (layout_cmd->parsed()) {  // a Markdown table: docs/output.md holds it as printed here
    std::printf("| dataset | units | description |\n|---|---|---|\n");
    for (const bpm::DatasetDoc& d : bpm::dataset_docs()) std::printf("| `%s` | %s | %s |\n", d.path, d.units, d.description);
    return 0;
  }
  if (schema_cmd->parsed()) {  // a Markdown table: docs/scenes.md holds it as printed over its corpus
    bpm::KeySchema schema;
    try {
      for (const std::string& path : schema_scenes) bpm::load_scene(path, {}, &schema);
    } catch (const bpm::InputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    std::printf("%s", schema.markdown().c_str());
    return 0;
  }
  return run(scene, settings, check_cmd->parsed(), fresh);
}

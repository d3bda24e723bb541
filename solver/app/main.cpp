// SPDX-License-Identifier: MIT
// bpm: bonded-particle model solver. Usage (README.md):
//   bpm run SCENE.toml [--fresh]   run a scene (resumes from its checkpoint if one exists)
//   bpm check SCENE.toml           validate a scene and exit
//   bpm version
#include <omp.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "io/hdf5_file.hpp"
#include "io/scene.hpp"
#include "sim/run.hpp"

namespace {
int usage() {
  std::fprintf(stderr,
               "usage: bpm run SCENE.toml [--fresh]\n"
               "       bpm check SCENE.toml\n"
               "       bpm version\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "version") {
    std::printf("bpm %s (git %s)\n", BPM_VERSION, BPM_GIT_COMMIT);
    return 0;
  }
  if ((cmd != "run" && cmd != "check") || argc < 3) return usage();
  bpm::RunOptions opt;
  for (int k = 3; k < argc; ++k) {
    if (std::strcmp(argv[k], "--fresh") == 0) opt.fresh = true;
    else return usage();
  }
  std::string output;  // the run's output file, for messages
  try {
    const bpm::Scene scene = bpm::load_scene(argv[2]);
    output = scene.output.file;
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (cmd == "check") {
      // Balls from a sample file or a list are built as a run would build them, so the checks on
      // the balls, walls, joints and exclusions apply; a packing is the genesis run itself.
      if (scene.balls.kind != bpm::BallSource::Kind::Packing) {
        bpm::Simulation sim;
        bpm::build_simulation(scene, sim);
      }
      bpm::check_output_folders(scene);
      std::printf("%s: valid scene\n", argv[2]);
      return 0;
    }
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

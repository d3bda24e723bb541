// SPDX-License-Identifier: MIT
// Running a scene: output, progress line, checkpoints and automatic resumption.
#pragma once
#include <string>

#include "io/scene.hpp"

namespace bpm {

struct RunOptions {
  bool fresh = false;            ///< ignore an existing checkpoint and start over
  std::int64_t abandon_at = -1;  ///< testing: stop without finishing after this step, as a killed run would
  int abandon_genesis_at = -1;   ///< testing: the same, after this many genesis stages
};

struct RunResult {
  std::int64_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;     ///< over all processes of the run: earlier ones up to their last checkpoint
  double process_seconds = 0.0;  ///< this process's part
  double peak_memory_mib = 0.0;  ///< this process's peak resident memory [MiB] (the one that finished the run)
  bool resumed = false;
  bool complete = false;
  int signal = 0;                ///< SIGINT or SIGTERM that stopped the run after a finished step (0: none)
  bool already_complete = false;  ///< the output held this scene's completed run: nothing was run
};

/// Checkpoint file of a scene's run: the output file name with ".ckpt" appended.
std::string checkpoint_path(const Scene& scene);
/// Checkpoint file of a scene's genesis (written at the end of each of its stages, removed when
/// the run completes): the output file name with ".genesis.ckpt" appended.
std::string genesis_checkpoint_path(const Scene& scene);

/// InputError unless the folder of output.file (and of output.sample) exists and may be written.
void check_output_folders(const Scene& scene);

/// Run a scene to its end. An output that is an input, or an existing file that is not a bpm output
/// of this scene, is refused unless options.fresh; a completed output of this scene is kept as it is
/// (already_complete). If the scene's checkpoint exists (and options.fresh is false), the
/// run continues from it; otherwise a genesis continues from its own checkpoint, if there is one. Throws InputError (bad scene or checkpoint) or InstabilityError.
RunResult run_scene(const Scene& scene, const RunOptions& options);

}  // namespace bpm

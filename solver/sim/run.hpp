// SPDX-License-Identifier: MIT
// Running a scene: output, progress line, checkpoints and automatic resumption.
#pragma once
#include <string>

#include "io/scene.hpp"

namespace bpm {

struct RunOptions {
  bool fresh = false;            ///< ignore an existing checkpoint and start over
  std::int64_t abandon_at = -1;  ///< testing: stop without finishing after this step, as a killed run would
};

struct RunResult {
  std::int64_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  bool resumed = false;
  bool complete = false;
};

/// Checkpoint file of a scene's run: the output file name with ".ckpt" appended.
std::string checkpoint_path(const Scene& scene);

/// Run a scene to its end. If the scene's checkpoint exists (and options.fresh is false), the
/// run continues from it. Throws InputError (bad scene or checkpoint) or InstabilityError.
RunResult run_scene(const Scene& scene, const RunOptions& options);

}  // namespace bpm

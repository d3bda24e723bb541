// SPDX-License-Identifier: MIT
// The wave parts of a scene (docs/physics.md 18): [[receivers]], [[sources]], [[quiet_boundaries]].
// Read with the rest of the scene; resolved on the balls once they exist.
#pragma once
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "io/scene_reader.hpp"

namespace bpm {

/// Read and check the three tables; `groups` are the scene's ball group names.
void read_waves(SceneTable& root, Scene& s, const std::vector<std::string>& groups);
/// Put receivers, sources and dashpots on sim's balls; InputError for a receiver or source outside
/// the sample, an empty group or face, or a source frequency the time step cannot sample.
void build_waves(const Scene& scene, Simulation& sim);

}  // namespace bpm

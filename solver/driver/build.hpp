// SPDX-License-Identifier: MIT
// A scene made into a simulation: balls (genesis, a list or a sample file), groups, bonds, joints,
// walls, monitors, receivers, sources and quiet boundaries, with the checks that need the balls.
#pragma once
#include "genesis/packing.hpp"
#include "io/scene.hpp"
#include "sim/simulation.hpp"

namespace bpm {

/// Build the simulation (balls, groups, bonds, walls) described by a scene; returns what
/// genesis reached when the balls come from a packing (all zero otherwise), which saves and
/// resumes through `ck`.
PackingReport build_simulation(const Scene& scene, Simulation& sim, const GenesisCheckpoint& ck = {});

}  // namespace bpm

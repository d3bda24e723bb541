// SPDX-License-Identifier: MIT
// Legacy VTK POLYDATA snapshot for ParaView: balls as points (radius, velocity, group) and
// bonds as lines with their state (1 intact, 0 broken). Use the Glyph filter scaled by radius.
#pragma once
#include <string>

#include "sim/simulation.hpp"

namespace bpm {
void write_vtk(const std::string& path, const Simulation& sim);
}

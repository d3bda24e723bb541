// SPDX-License-Identifier: MIT
// Receivers (docs/physics.md 18.1; thesis 7.1): balls whose velocity, and displacement on request,
// are recorded like a three-component geophone. Switched on per scene ([[receivers]]). The time
// base is uniform because a scene with receivers must use a fixed time step: a sample every
// `interval` steps. Samples are taken at the midpoint t - dt/2 of the step just made, where the
// central-difference velocity lives; the displacement there is x(t) - v dt/2 - x0.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace bpm {

struct Receiver {
  std::string name;   ///< unique; an array's receivers are NAME_000, NAME_001, ...
  std::string array;  ///< the [[receivers]] entry it comes from
  Index ball = 0;
  Vec3 requested = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  ///< NaN when given by ball id
  Vec3 x0 = Vec3::Zero();  ///< the ball's centre when recording started [m]
  bool displacement = false;
};

struct Receivers {
  std::vector<Receiver> list;
  std::int64_t interval = 1;  ///< steps between samples

  bool on() const { return !list.empty(); }
  bool due(std::int64_t step) const { return on() && step > 0 && step % interval == 0; }
  /// Samples recorded by the end of `step`.
  std::int64_t rows(std::int64_t step) const { return on() ? step / interval : 0; }
};

}  // namespace bpm

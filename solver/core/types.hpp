// SPDX-License-Identifier: MIT
// Basic numeric types shared by every part of the solver.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace bpm {

using Vec3 = Eigen::Vector3d;
using Index = std::int32_t;

/// The most balls a scene may ask for (a packing's count, given or from its porosity, an insertion
/// count) or a sample file may hold: a bound on memory, far above any run of this project.
constexpr std::int64_t kMaxBalls = 50'000'000;

/// Error raised for invalid input (scene, sample file); the message names the key, value and allowed range.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Error raised when an output or checkpoint cannot be written; the message names the file and the
/// system's reason (exit code 4).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Error raised when the integration becomes unstable; the message names the step.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace bpm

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

/// Error raised for invalid input (scene, sample file); the message names the key, value and allowed range.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Error raised when the integration becomes unstable; the message names the step.
struct InstabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace bpm

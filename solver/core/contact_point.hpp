// SPDX-License-Identifier: MIT
// The contact point of two balls (physics.md 2.1): every law, monitor and pair region takes it from here.
#pragma once
#include "core/types.hpp"

namespace bpm {

/// x_A + (R_A - U_n/2) n: midway through the overlap U_n = R_A + R_B - d of balls A and B, or the middle of
/// their gap when U_n < 0; n is the unit normal from A to B.
[[gnu::always_inline]] inline Vec3 contact_point(const Vec3& xa, double Ra, double Un, const Vec3& n) {
  return xa + (Ra - 0.5 * Un) * n;
}

}  // namespace bpm

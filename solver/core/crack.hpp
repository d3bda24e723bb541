// SPDX-License-Identifier: MIT
// The record of a broken bond, parallel or smooth-joint (physics.md 4.3, 9): what the crack log,
// the acoustic-emission monitor and the output share.
#pragma once
#include <cstdint>

#include "core/types.hpp"

namespace bpm {

/// Breakage mode of a crack.
enum class CrackMode : std::uint8_t { Tension = 0, Shear = 1 };

/// One broken bond (physics.md 4.3).
struct Crack {
  std::int64_t step;
  double time;
  Vec3 x;              ///< contact point at failure [m]
  Vec3 n;              ///< contact normal at failure
  double R;            ///< bond radius [m]
  Index a, b;          ///< balls
  CrackMode mode;
  double sigma, tau;   ///< peak tensile and shear stress at failure [Pa]
  double Fn, Fs, Mt, Mb;  ///< bond force and moment magnitudes before removal
  double energy;       ///< strain energy the bond held [J]
};

}  // namespace bpm

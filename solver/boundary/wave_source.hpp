// SPDX-License-Identifier: MIT
// Wave sources (docs/physics.md 18.2): balls whose velocity is prescribed as a pulse in a fixed
// direction, then released to move freely. The thesis' P and S sources (7.1) are one period of a
// sine after a delay t0; a Ricker wavelet is offered as the smooth pulse seismologists expect.
// The same choice of one ball is the single-particle dislocation of thesis Fig 7.6.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace bpm {

/// Value of Balls::fixed for a ball a wave source drives (1 is a ball of a velocity-controlled group).
constexpr std::uint8_t kSourceDriven = 2;

struct WaveSource {
  enum class Wavelet { Sine, Ricker };
  std::string name;
  Wavelet wavelet = Wavelet::Sine;
  double frequency = 0.0;  ///< f [Hz]: the sine's, or the Ricker wavelet's peak frequency
  double delay = 0.0;      ///< t0 [s]: start of the sine period, or centre of the Ricker wavelet
  double amplitude = 0.0;  ///< peak speed A [m/s]
  Vec3 direction = Vec3::UnitZ();
  std::vector<Index> balls;

  /// Time from which the balls are released [s]: the sine's period ends, the Ricker wavelet is
  /// below 1e-8 of its peak from t0 + 1.5/f on (delay >= 1.5/f is required, so 2 t0 is past that).
  double end_time() const { return wavelet == Wavelet::Sine ? delay + 1.0 / frequency : 2.0 * delay; }
  /// Highest frequency the pulse carries with weight [Hz]: f for the sine; 2.5 f for the Ricker
  /// wavelet, whose amplitude spectrum there is 3.3 % of its peak.
  double top_frequency() const { return wavelet == Wavelet::Sine ? frequency : 2.5 * frequency; }

  /// Prescribed speed along `direction` at time t [m/s]:
  ///   sine    A sin(2 pi f (t - t0)) for t0 <= t < t0 + 1/f, else 0
  ///   Ricker  A (1 - 2 pi^2 f^2 tau^2) exp(-pi^2 f^2 tau^2), tau = t - t0 (Ricker 1953)
  double speed(double t) const {
    const double tau = t - delay;
    if (wavelet == Wavelet::Sine) return tau >= 0.0 && tau < 1.0 / frequency ? amplitude * std::sin(2.0 * M_PI * frequency * tau) : 0.0;
    const double a = M_PI * M_PI * frequency * frequency * tau * tau;
    return amplitude * (1.0 - 2.0 * a) * std::exp(-a);
  }
};

}  // namespace bpm

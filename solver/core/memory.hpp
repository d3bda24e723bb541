// SPDX-License-Identifier: MIT
// The peak resident memory of this process, as run files and the bench report it.
#pragma once
#include <sys/resource.h>

namespace bpm {

/// Peak resident set size of this process so far [MiB] (getrusage's ru_maxrss, KiB on Linux).
inline double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

}  // namespace bpm

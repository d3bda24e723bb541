// SPDX-License-Identifier: MIT
// The solver's version and the git commit it was built from (provenance of every output), defined in
// the version.cpp that CMake writes at configure time, so a new commit recompiles one file.
#pragma once

namespace bpm {
const char* solver_version();
const char* git_commit();
}  // namespace bpm

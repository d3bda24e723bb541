cmake_minimum_required(VERSION 3.20)
project(bpm VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The instruction set the solver is compiled for (-march=...): x86-64-v3 (AVX2, FMA) runs on Intel's cores
# since Haswell (2013) and AMD's since Excavator (2015), but not on some later Pentium, Celeron and Atom parts;
# x86-64-v2 on any x86-64 of the last fifteen years (`make BPM_MARCH=x86-64-v2 ...`); "native" tunes for the
# build machine (its binaries may not run elsewhere). On chapter 4's full sample v3 executes 15 % fewer instructions than v2
# (docs/benchmarks.md), and with -ffp-contract=off below its runs are bit-identical to v2's.
set(BPM_MARCH "x86-64-v3" CACHE STRING "argument of -march for the solver (empty: the compiler's default)")

# -DBPM_SANITIZE=ON: AddressSanitizer and UndefinedBehaviorSanitizer on every target (make
# test-sanitize builds so into build-sanitize/); any report ends the process with an error.
option(BPM_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(BPM_SANITIZE)
  # -g1: the line tables the reports name files and lines from, without the full debug information
  # (which made the sanitized build about 30 % slower to compile: solver/sim/simulation.cpp 135 s against 93 s).
  # -O1 after the build type's -O3: the sanitizers' checks, not the optimiser, set the running time, and
  # the build took 767 s instead of 913 s of one core (docs/benchmarks.md).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1 -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Git commit for provenance (re-read at configure time, which `make build` runs each time).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE BPM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BPM_GIT_COMMIT)
  set(BPM_GIT_COMMIT "unknown")
endif()

# Warnings and the instruction set are the project's own choice, not its consumers': each target
# takes them privately.
# The compiler fuses no product and sum of the source into an FMA: each is rounded as written, so that an
# instruction set with FMA does not change a result's last bits. (Eigen's own packet code could still call FMA,
# in products of dynamic-size matrices, which the solver has none of; v2 and v3 builds gave bit-identical runs,
# docs/benchmarks.md.)
set(BPM_PRIVATE_FLAGS -Wall -Wextra -ffp-contract=off)
if(BPM_MARCH)
  list(APPEND BPM_PRIVATE_FLAGS -march=${BPM_MARCH})
endif()

add_subdirectory(solver)

# The tests (Catch2) only with BUILD_TESTING, on by default: -DBUILD_TESTING=OFF builds the solver alone.
option(BUILD_TESTING "build the Catch2 tests" ON)
if(BUILD_TESTING)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

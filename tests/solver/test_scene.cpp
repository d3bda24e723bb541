// SPDX-License-Identifier: MIT
// Scene validation: every refusal names the key path, the value and the allowed range, and the
// command line leaves no output file behind.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "helpers.hpp"

using namespace bpm;

namespace {
const std::string kValid = R"(
[run]
seed = 3
steps = 100
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.7
[balls]
source = "list"
[[balls.list]]
x = [0.0, 0.0, 0.0]
radius = 2.5e-4
[[balls.list]]
x = [5.0e-4, 0.0, 0.0]
radius = 2.5e-4
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, -2.5e-4]
normal = [0.0, 0.0, 1.0]
[output]
file = "OUT"
progress = false
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "scene.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a valid scene parses with its values", "[scene]") {
  const Scene s = parse_scene(kValid, "scene.toml");
  CHECK(s.contact.Ec == 37.9e9);
  CHECK(s.balls.list.size() == 2);
  CHECK(s.walls.size() == 1);
  CHECK(s.steps == 100);
}

TEST_CASE("bad scenes are refused with the key, the value and the allowed range", "[scene]") {
  using Catch::Matchers::Contains;
  std::string e = error_of(with("Ec = 37.9e9", "Ec = -5.0"));
  CHECK_THAT(e, Contains("material.Ec") && Contains("-5") && Contains("> 0") && Contains("[Pa]"));
  e = error_of(with("damping = 0.7", "damping = 1.5"));
  CHECK_THAT(e, Contains("material.damping") && Contains("1.5") && Contains("[0, 1)"));
  e = error_of(with("mu = 0.6", "mu = \"high\""));
  CHECK_THAT(e, Contains("material.mu") && Contains("\"high\"") && Contains("wrong type"));
  e = error_of(with("kn_ks = 1.9", "kn_ks = 1.9\nEcc = 1.0"));
  CHECK_THAT(e, Contains("material.Ecc") && Contains("not a known key") && Contains("Ec"));
  e = error_of(with("density = 3400.0\n", ""));
  CHECK_THAT(e, Contains("material.density") && Contains("missing"));
  e = error_of(with("type = \"plane\"", "type = \"sphere\""));
  CHECK_THAT(e, Contains("walls[0].type") && Contains("\"sphere\"") && Contains("\"cylinder\""));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 1.0]"));
  CHECK_THAT(e, Contains("walls[0].normal") && Contains("three numbers"));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]"));
  CHECK_THAT(e, Contains("walls[0].normal") && Contains("non-zero"));
  e = error_of(with("steps = 100", "steps = -1"));
  CHECK_THAT(e, Contains("run.steps") && Contains("-1") && Contains("[0, "));
  e = error_of(with("radius = 2.5e-4\n[[balls.list]]", "radius = 0.0\n[[balls.list]]"));
  CHECK_THAT(e, Contains("balls.list[0].radius") && Contains("> 0"));
  e = error_of(with("[output]", "[outptu]"));
  CHECK_THAT(e, Contains("output") && Contains("missing"));
  e = error_of(with("seed = 3", "seed = 3 =="));
  CHECK_THAT(e, Contains("scene.toml:3"));
  e = error_of(with("[output]", "[timestep]\nmode = \"fixed\"\n[output]"));
  CHECK_THAT(e, Contains("timestep.value") && Contains("missing"));
}

TEST_CASE("refusals show the value as the file holds it: escaped, shortened, its type and length", "[scene]") {
  using Catch::Matchers::Contains;
  std::string e = error_of(with("point = [0.0, 0.0, -2.5e-4]", "point = [0.0, \"0.0\", -2.5e-4]"));
  CHECK_THAT(e, Contains("walls[0].point[1] = \"0.0\" has the wrong type: a string where a finite number [m] is expected"));
  e = error_of(with("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 1.0]"));
  CHECK_THAT(e, Contains("walls[0].normal = [ 0.0, 1.0 ] has length 2: expected an array of three numbers"));
  e = error_of(with("type = \"plane\"", "type = \"pl\u200Bane\""));  // a zero-width space
  CHECK_THAT(e, Contains("walls[0].type = \"pl\\u200Bane\" is not allowed"));
  e = error_of(with("progress = false", "history_groups = [\"a\\u0001b\"]"));
  CHECK_THAT(e, Contains("output.history_groups names \"a\\x01b\", which is not a group"));
  e = error_of(with("type = \"plane\"", "type = \"" + std::string(100000, 'p') + "\""));
  CHECK_THAT(e, Contains("walls[0].type = \"" + std::string(100, 'p') + "...\" (100000 bytes) is not allowed"));
  CHECK(e.size() < 300);
  e = error_of(with("damping = 0.7", "damping = 1.0000001"));  // in full, not to six digits
  CHECK_THAT(e, Contains("material.damping = 1.0000001 is out of range"));
  e = error_of(with("[output]", "[[groups]]\nname = \"g\"\nshape = \"cylinder_shell\"\ninner = 0.0\nouter = 1.0\nz_lo = 0.0\n[output]"));
  CHECK_THAT(e, Contains("groups[0].z_hi is missing: a finite number [m] is required"));
  e = error_of(with("source = \"list\"", "source = \"packing\"\n[balls.packing]\nregion = \"box\"\nlo = [0.0, 0.0, 0.0]\n"
                                          "hi = [1e-3, 1e-3, 1e-3]\nrmin = 1e-6\nrmax = 1e-7\nporosity = 0.4\n[balls.x]"));
  CHECK_THAT(e, Contains("balls.packing.rmax = 1e-07 is out of range: allowed >= rmin = 1e-06 [m]"));
  for (const char* name : {"fl\\u0000oor", "a/b", ".", ""}) {  // names of HDF5 objects in the output
    e = error_of(with("name = \"floor\"", std::string("name = \"") + name + "\""));
    CHECK_THAT(e, Contains("walls[0].name = \"") && Contains("is not allowed: a name is one or more letters, digits, _ and -"));
  }
  e = error_of(with("steps = 100", "steps = 1.5"));
  CHECK_THAT(e, Contains("run.steps = 1.5 has the wrong type: a floating-point number where an integer in [0, "));
}

TEST_CASE("a packing's ball count from its porosity is bounded as count is", "[scene]") {
  using Catch::Matchers::Contains;
  auto packing = [](const std::string& keys) {
    return with("source = \"list\"", "source = \"packing\"\n[balls.packing]\nregion = \"box\"\nlo = [0.0, 0.0, 0.0]\n"
                                       "hi = [1e-3, 1e-3, 1e-3]\n" + keys + "\n[balls.dummy]");
  };
  // corrected eq 4.1 gives 1.43e17 balls: bounded as count is, before anything is allocated
  std::string e = error_of(packing("rmin = 1e-9\nrmax = 1e-9\nporosity = 0.4"));
  CHECK_THAT(e, Contains("scene error: balls.packing.porosity = 0.4 with rmin = 1e-09, rmax = 1e-09") &&
                    Contains("gives 1.43e+17 balls") && Contains("at most 50000000"));
  e = error_of(packing("rmin = 1e-300\nrmax = 1e-300\nporosity = 0.4"));  // r^3 underflows: infinitely many
  CHECK_THAT(e, Contains("balls.packing.porosity") && Contains("gives inf balls"));
  CHECK_THAT(error_of(packing("rmin = 1e-5\nrmax = 1e-5\nporosity = 0.4")), Contains("balls.dummy"));  // 1.4e5: allowed
}

TEST_CASE("more than 32 ball groups are refused at parse time, at the key of the 33rd name", "[scene]") {
  using Catch::Matchers::Contains;
  std::string groups;
  for (int k = 0; k < 32; ++k) groups += "[[groups]]\nname = \"g" + std::to_string(k) + "\"\nshape = \"ids\"\nids = [0]\n";
  CHECK(error_of(with("[output]", groups + "[output]")).empty());
  // a name given twice is one group
  CHECK(error_of(with("[output]", groups + "[[groups]]\nname = \"g0\"\nshape = \"ids\"\nids = [1]\n[output]")).empty());
  // a balls.list group takes the first bit, so g31 is the 33rd group
  std::string text = with("radius = 2.5e-4\n[[balls.list]]", "radius = 2.5e-4\ngroup = \"L\"\n[[balls.list]]");
  text.replace(text.find("[output]"), 8, groups + "[output]");
  CHECK_THAT(error_of(text), Contains("scene error: groups[31].name = \"g31\" is one group too many: allowed at most 32"));
}

TEST_CASE("the command line refuses a bad scene with exit code 2 and writes no file", "[scene][cli]") {
  namespace fs = std::filesystem;
  const std::string out = bpm::test::scratch("cli_bad.h5"), scene = bpm::test::scratch("cli_bad.toml");
  fs::remove(out);
  {
    std::string text = with("OUT", out);
    text.replace(text.find("Ec = 37.9e9"), 11, "Ec = -1.0");
    std::ofstream(scene) << text;
  }
  const std::string cmd = std::string(BPM_BINARY) + " run " + scene + " 2> " + scene + ".err";
  const int status = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(status) == 2);
  CHECK(!fs::exists(out));
  std::ifstream err(scene + ".err");
  std::string msg((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  CHECK(msg.find("material.Ec = -1") != std::string::npos);
  // The same scene, corrected, runs and writes its file.
  {
    std::ofstream(scene) << with("OUT", out);
  }
  CHECK(WEXITSTATUS(std::system((std::string(BPM_BINARY) + " run " + scene + " 2>/dev/null").c_str())) == 0);
  CHECK(fs::exists(out));
}

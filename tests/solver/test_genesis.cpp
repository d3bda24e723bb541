// SPDX-License-Identifier: MIT
// Material genesis (physics.md 8): ball count of corrected eq 4.1, isotropic stress installed
// within its tolerance, floaters removed, and lab-test stop rules.
#include <cstdio>
#include <filesystem>

#include <catch2/catch.hpp>

#include "genesis/packing.hpp"
#include "helpers.hpp"
#include "driver/run.hpp"

using namespace bpm;
using bpm::test::thesis_material;

TEST_CASE("ball count follows the corrected eq 4.1 with E[R^3]", "[genesis]") {
  // physics.md 8: the Table 4.3 cylinder at porosity 0.35 holds about 10,600 balls.
  const double V = M_PI * 5e-3 * 5e-3 * 20e-3;
  const std::int64_t n = ball_count_for_porosity(V, 0.35, 0.14e-3, 0.392e-3);
  CHECK(n > 10400);
  CHECK(n < 10800);
  const double er3 = (std::pow(0.392e-3, 4) - std::pow(0.14e-3, 4)) / (4 * (0.392e-3 - 0.14e-3));
  CHECK(n * 4.0 / 3.0 * M_PI * er3 == Approx(V * 0.65).epsilon(1e-3));
}

namespace {
/// Genesis of a cylinder of radius rc and height 2 rc in its three walls at sigma_0 = 1 MPa (radii
/// 0.1-0.28 mm, porosity 0.35, seed 3), with `rounds` stress iterations and floater rounds.
PackingReport cylinder_genesis(Simulation& s, PackingSpec& ps, double rc, int rounds, bool servo_every_check = false) {
  thesis_material(s, 0.7);
  const double h = 2 * rc;
  Wall cyl;
  cyl.name = "cylinder", cyl.shape = WallShape::Cylinder, cyl.radius = rc, cyl.normal = Vec3::UnitZ(), cyl.height = h;
  Wall top, bottom;
  top.name = "top", top.point = Vec3(0, 0, 0.5 * h), top.normal = -Vec3::UnitZ();
  bottom.name = "bottom", bottom.point = Vec3(0, 0, -0.5 * h), bottom.normal = Vec3::UnitZ();
  s.walls = {cyl, top, bottom};
  ps.region.kind = Region::Kind::Cylinder, ps.region.radius = rc, ps.region.height = h;
  ps.rmin = 0.1e-3, ps.rmax = 0.28e-3, ps.porosity = 0.35, ps.seed = 3;
  ps.stages = 5, ps.steps_per_stage = 300, ps.sigma0 = 1e6, ps.max_iterations = rounds, ps.cycle_steps = 300;
  ps.servo_every_check = servo_every_check;
  return pack_balls(s, ps);
}
}  // namespace

TEST_CASE("genesis installs the isotropic stress and leaves few floaters", "[genesis][slow]") {
  Simulation s;
  PackingSpec ps;
  const PackingReport r = cylinder_genesis(s, ps, 1.2e-3, 15);
  CHECK(r.balls == static_cast<std::int64_t>(s.balls.size()));
  CHECK(mean_contact_stress(s, ps.region.volume()) == Approx(1e6).epsilon(0.01));
  CHECK(r.mean_stress == Approx(1e6).epsilon(0.01));
  CHECK(r.floaters_initial > 0);
  CHECK(r.floaters_final < r.floaters_initial);
  CHECK(r.floaters_final <= static_cast<std::int64_t>(0.05 * s.balls.size()));
  CHECK(r.porosity > r.porosity_packed);  // the packing was over-compressed and relaxed to 1 MPa
  for (double mu : s.balls.mu) REQUIRE(mu == 0.6);  // friction back on after genesis
}

TEST_CASE("genesis of a small cylinder installs the isotropic stress and treats its floaters", "[genesis]") {
  // The case above in a cylinder of 0.8 mm radius (about a third of its balls) with 5 rounds.
  Simulation s;
  PackingSpec ps;
  const PackingReport r = cylinder_genesis(s, ps, 0.8e-3, 5);
  std::printf("small cylinder genesis: %lld balls, mean stress %.4g Pa, floaters %lld -> %lld, porosity %.4f -> %.4f\n",
              static_cast<long long>(r.balls), r.mean_stress, static_cast<long long>(r.floaters_initial),
              static_cast<long long>(r.floaters_final), r.porosity_packed, r.porosity);
  CHECK(r.balls == static_cast<std::int64_t>(s.balls.size()));
  CHECK(mean_contact_stress(s, ps.region.volume()) == Approx(1e6).epsilon(0.01));
  CHECK(r.mean_stress == Approx(1e6).epsilon(0.01));
  CHECK(r.floaters_final == static_cast<std::int64_t>(floaters(s, ps.floater_contacts).size()));
  CHECK(r.floaters_final < r.floaters_initial);
  CHECK(r.porosity > r.porosity_packed);
  for (double mu : s.balls.mu) REQUIRE(mu == 0.6);
}

TEST_CASE("a stress servo that scales the radii at every check ends nearer sigma_0", "[genesis]") {
  // The small cylinder of the case above. Corrected only outside its 1 % tolerance, the servo leaves
  // the stress where it entered the band; corrected at every check it holds it nearer sigma_0
  // (0.29 % off against 0.38 % here, both inside the band).
  Simulation edge, every;
  PackingSpec ps_edge, ps_every;
  const PackingReport r_edge = cylinder_genesis(edge, ps_edge, 0.8e-3, 5);
  const PackingReport r_every = cylinder_genesis(every, ps_every, 0.8e-3, 5, true);
  std::printf("stress servo: outside the tolerance %.5g Pa (%d radius changes), at every check %.5g Pa (%d)\n",
              r_edge.mean_stress, r_edge.stress_iterations, r_every.mean_stress, r_every.stress_iterations);
  CHECK(mean_contact_stress(every, ps_every.region.volume()) == Approx(r_every.mean_stress).epsilon(1e-12));
  CHECK(std::abs(r_every.mean_stress - 1e6) <= ps_every.stress_tolerance * 1e6);
  CHECK(std::abs(r_every.mean_stress - 1e6) < std::abs(r_edge.mean_stress - 1e6));
  CHECK(r_every.stress_iterations > r_edge.stress_iterations);  // it corrects inside the band too
}

TEST_CASE("stop rules end a run after the peak or at an axial strain", "[stop]") {
  const std::string base = R"(
[run]
seed = 1
steps = 400000
[material]
density = 3400.0
Ec = 37.9e9
kn_ks = 1.9
mu = 0.6
damping = 0.7
[balls]
source = "list"
[[balls.list]]
x = [0.0, 0.0, 2.5e-4]
radius = 2.5e-4
[[walls]]
name = "bottom"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
area = 1.0e-6
[[walls]]
name = "top"
type = "plane"
point = [0.0, 0.0, 5.0e-4]
normal = [0.0, 0.0, -1.0]
velocity = [0.0, 0.0, -0.5]
area = 1.0e-6
[output]
progress = false
)";
  const Scene strain = parse_scene(base + "file = \"" + bpm::test::scratch("stop_strain.h5") +
                                       "\"\n[[stop]]\ntype = \"axial_strain\"\nwall_a = \"top\"\nwall_b = \"bottom\"\nstrain = 0.01\n",
                                   "strain");
  RunOptions fresh;
  fresh.fresh = true;
  const RunResult r = run_scene(strain, fresh);
  CHECK(r.complete);
  // Platen moves 0.5 m/s: 1 % of 0.5 mm is 5 um, reached after 1e-5 s.
  CHECK(r.time == Approx(1e-5).epsilon(0.01));
  CHECK(r.steps < 400000);
}

TEST_CASE("post-peak stop: ends past the peak once enough bonds have broken", "[genesis][stop]") {
  // A uniaxial test of the test block: packed in its six walls, then loaded between two platens only.
  RunOptions fresh;
  fresh.fresh = true;
  const std::string sample = bpm::test::scratch("stop_sample.h5");
  run_scene(parse_scene(bpm::test::block_scene(bpm::test::scratch("stop_genesis.h5"), 0.09e-3, 0.15e-3, 0.7, 1,
                                               "sample = \"" + sample + "\""), "genesis"), fresh);
  const std::string material = bpm::test::read_text(std::string(BPM_TEST_DIR) + "/scenes/block.toml.in");
  auto scene = [&](const std::string& name, std::int64_t min_cracks) {
    std::string text = material.substr(0, material.find("[balls]"));
    text.replace(text.find("{steps}"), 7, "60000");
    text.replace(text.find("{damping}"), 9, "0.7");
    text += "[balls]\nsource = \"file\"\nfile = \"" + sample + "\"\n[bonds]\ninstall = \"touching\"\n"
            "[[walls]]\nname = \"bottom\"\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\narea = 4.0e-6\n"
            "[[walls]]\nname = \"top\"\ntype = \"plane\"\npoint = [0.0, 0.0, 2.0e-3]\nnormal = [0.0, 0.0, -1.0]\n"
            "velocity = [0.0, 0.0, -0.2]\nramp_steps = 200\narea = 4.0e-6\n"
            "[[stop]]\ntype = \"post_peak\"\nwall = \"top\"\nfraction = 0.8\nmin_cracks = " + std::to_string(min_cracks) +
            "\n[output]\nprogress = false\nhistory_interval = 1\nfile = \"" + bpm::test::scratch(name + ".h5") + "\"\n";
    return parse_scene(text, name);
  };
  const RunResult r = run_scene(scene("stop_peak", 0), fresh);
  REQUIRE(r.complete);
  REQUIRE(r.steps < 60000);  // the rule, not the step limit, ended it
  const std::vector<double> stress = bpm::test::read_dataset(bpm::test::scratch("stop_peak.h5"), "/history/walls/top/stress");
  const std::vector<double> cracks = bpm::test::read_dataset(bpm::test::scratch("stop_peak.h5"), "/history/cracks");
  const double peak = *std::max_element(stress.begin(), stress.end());
  CHECK(stress.back() <= 0.8 * peak * (1 + 1e-12));  // a row every step: the rule's own peak and stop
  CHECK(stress.end()[-2] > 0.8 * peak);
  CHECK(std::max_element(stress.begin(), stress.end()) - stress.begin() < static_cast<std::ptrdiff_t>(stress.size()) - 2);
  // The same test asking for more cracks than it had at that point runs on past it.
  const auto needed = static_cast<std::int64_t>(cracks.back()) + 100;
  const RunResult later = run_scene(scene("stop_peak_cracks", needed), fresh);
  const std::vector<double> c2 = bpm::test::read_dataset(bpm::test::scratch("stop_peak_cracks.h5"), "/cracks/time");
  CHECK(later.steps > r.steps);
  if (later.steps < 60000) CHECK(c2.size() >= static_cast<std::size_t>(needed));
}

TEST_CASE("a genesis interrupted after a stage or a floater round resumes to the same sample, bit for bit", "[genesis][checkpoint][slow]") {
  // The test block packed at 1 MPa with floater rounds; killed (the testing hook) after stage 2
  // (stress installed) and after the first floater round, each resumed by running it again.
  auto scene = [](const std::string& name) {
    std::string text = bpm::test::block_scene(bpm::test::scratch(name + ".h5"), 0.12e-3, 0.2e-3, 0.7, 1,
                                              "sample = \"" + bpm::test::scratch(name + "_sample.h5") + "\"");
    const std::string key = "max_settle_steps = 2000\n";
    text.replace(text.find(key), key.size(), key + "isotropic_stress = 1.0e6\nmax_iterations = 3\ncycle_steps = 100\n");
    return parse_scene(text, name);
  };
  RunOptions fresh;
  fresh.fresh = true;
  const Scene whole = scene("gck_whole");
  REQUIRE(run_scene(whole, fresh).complete);
  const std::vector<double> x = bpm::test::read_dataset(bpm::test::scratch("gck_whole_sample.h5"), "/balls/position");
  const std::vector<double> r = bpm::test::read_dataset(bpm::test::scratch("gck_whole_sample.h5"), "/balls/radius");
  REQUIRE(x.size() > 100);
  for (int stages : {2, 3}) {  // 2: after the stress; 3: after the first floater round
    INFO("killed after " << stages << " genesis checkpoints");
    const std::string name = "gck_" + std::to_string(stages);
    const Scene part = scene(name);
    RunOptions kill = fresh;
    kill.abandon_genesis_at = stages;
    const RunResult k = run_scene(part, kill);
    REQUIRE(!k.complete);
    REQUIRE(std::filesystem::exists(genesis_checkpoint_path(part)));
    const RunResult again = run_scene(part, RunOptions{});
    REQUIRE(again.complete);
    CHECK(again.wall_seconds > again.process_seconds);  // the earlier process's stages are counted
    CHECK(again.wall_seconds - again.process_seconds <= k.wall_seconds);
    CHECK(!std::filesystem::exists(genesis_checkpoint_path(part)));
    CHECK(bpm::test::read_dataset(bpm::test::scratch(name + "_sample.h5"), "/balls/position") == x);
    CHECK(bpm::test::read_dataset(bpm::test::scratch(name + "_sample.h5"), "/balls/radius") == r);
  }
  // Killed after its last stage, a genesis resumes without cycling again: its report is the same too,
  // the unbalanced ratio included (kept in the checkpoint, since the pair forces are not).
  const double ratio = bpm::test::read_attribute(bpm::test::scratch("gck_whole.h5"), "/genesis", "unbalanced_ratio");
  int last = 0;
  for (int stages = 4;; ++stages) {  // the saves: stages 1 and 2, then one per floater round
    const Scene part = scene("gck_last");
    RunOptions kill = fresh;
    kill.abandon_genesis_at = stages;
    if (run_scene(part, kill).complete) break;  // fewer saves than that: the previous kill was after the last
    last = stages;
  }
  REQUIRE(last >= 4);
  {
    const Scene part = scene("gck_last");
    RunOptions kill = fresh;
    kill.abandon_genesis_at = last;
    REQUIRE(!run_scene(part, kill).complete);
    REQUIRE(run_scene(part, RunOptions{}).complete);
    CHECK(std::isfinite(ratio));
    CHECK(bpm::test::read_attribute(bpm::test::scratch("gck_last.h5"), "/genesis", "unbalanced_ratio") == ratio);
  }
  // A checkpoint of another scene text is refused with a clear message, not used.
  const Scene part = scene("gck_other");
  RunOptions kill = fresh;
  kill.abandon_genesis_at = 1;
  run_scene(part, kill);
  Scene other = part;
  other.text += "\n# edited\n";
  CHECK_THROWS_WITH(run_scene(other, RunOptions{}), Catch::Contains("written for a different scene text"));
}

// SPDX-License-Identifier: MIT
// Energy ledger (physics.md 12): closure of the budget in elastic, damped, frictional and
// breaking runs.
#include <catch2/catch.hpp>
#include <cstdio>

#include "helpers.hpp"

using namespace bpm;
using bpm::test::add_ball;
using bpm::test::thesis_material;

namespace {
constexpr double R = 2.5e-4;

/// The test block (radii rmin..rmax), built and ready to cycle, ledger on.
void block(Simulation& s, double damping, double platen_speed, double rmin = 0.09e-3, double rmax = 0.15e-3,
           const std::string& monitors = "") {
  const std::string text = bpm::test::block_scene(bpm::test::scratch("energy.h5"), rmin, rmax, damping, 10,
                                                  "[monitors]\nenergy = true\n" + monitors, platen_speed);
  build_simulation(parse_scene(text, "block"), s);
  REQUIRE(s.energy.on);
}
}  // namespace

TEST_CASE("energy ledger closes in an elastic compression of a bonded block", "[energy]") {
  Simulation s;
  block(s, 0.7, 0.05);
  for (ParallelBond& pb : s.bonds) pb.sigma_c = pb.tau_c = 1e20;  // elastic: nothing breaks
  for (int k = 0; k < 4000; ++k) s.cycle();
  const EnergyLedger& e = s.energy;
  std::printf("elastic block: E_w %.4e J, stored %.4e, friction %.3e, damping %.3e, lost contact %.3e, residual %.2e of E_w\n",
              e.boundary, e.stored(), e.friction, e.damping, e.lost_contact, e.residual() / e.boundary);
  REQUIRE(e.boundary > 0.0);
  CHECK(e.bond_break == 0.0);
  CHECK(e.damping > 0.0);
  CHECK(e.friction >= 0.0);
  CHECK(std::abs(e.residual()) < 1e-4 * e.boundary);
}

TEST_CASE("energy ledger closes within 1 % when the block is crushed and bonds break", "[energy][slow]") {
  Simulation s;
  block(s, 0.7, 0.5);
  for (int k = 0; k < 20000; ++k) s.cycle();
  const EnergyLedger& e = s.energy;
  std::printf("crushed block: %zu cracks, E_w %.4e J, bond break %.3e, friction %.3e, damping %.3e, residual %.2e of E_w\n",
              s.cracks.size(), e.boundary, e.bond_break, e.friction, e.damping, e.residual() / e.boundary);
  REQUIRE(s.cracks.size() > 100);
  CHECK(e.bond_break > 0.0);
  CHECK(e.friction > 0.0);
  CHECK(std::abs(e.residual()) < 0.01 * e.boundary);
}

TEST_CASE("energy ledger closes within 1 % when a coarse block is crushed and bonds break", "[energy]") {
  // The case above on a block of about 140 balls (radii 0.15-0.25 mm, so a 1.7 times longer time
  // step) for 8,000 steps, about 2 % axial strain: past the peak, with friction and breakage.
  Simulation s;
  block(s, 0.7, 0.5, 0.15e-3, 0.25e-3);
  for (int k = 0; k < 8000; ++k) s.cycle();
  const EnergyLedger& e = s.energy;
  std::printf("crushed coarse block: %zu balls, %zu cracks, E_w %.4e J, bond break %.3e, friction %.3e, residual %.2e of E_w\n",
              s.balls.size(), s.cracks.size(), e.boundary, e.bond_break, e.friction, e.residual() / e.boundary);
  REQUIRE(s.cracks.size() > 50);
  CHECK(e.bond_break > 0.0);
  CHECK(e.friction > 0.0);
  CHECK(std::abs(e.residual()) < 0.01 * e.boundary);
}

TEST_CASE("events' kinetic energy credited once sums to no more than the kinetic energy the run made", "[energy][ae]") {
  // The coarse block crushed at the AE runs' damping: concurrent events share the whole sample's
  // rises. Summed over events, each estimate credited once stays within damping + friction + the
  // change of kinetic energy (what the run made of kinetic energy, physics.md 13.4); the estimates
  // kept for comparison are each at least as large, event by event.
  Simulation s;
  block(s, 0.05236, 0.5, 0.15e-3, 0.25e-3,
        "[monitors.acoustic_emission]\nshear_wave_speed = 2700.0\np_wave_speed = 4700.0\nclustering = \"source_area\"\n");
  const double k0 = s.kinetic_energy();
  for (int k = 0; k < 8000; ++k) s.cycle();
  s.ae.close_all();
  const double made = s.energy.damping + s.energy.friction + s.kinetic_energy() - k0;
  double whole = 0.0, once = 0.0, sphere = 0.0, sphere_once = 0.0, per_crack = 0.0;
  std::size_t shared = 0;
  for (const AEEvent& e : s.ae.closed) {
    whole += e.kinetic_whole, once += e.kinetic_once, per_crack += e.kinetic_per_crack;
    sphere += e.kinetic_sphere, sphere_once += e.kinetic_sphere_once;
    CHECK(e.kinetic_once <= e.kinetic_whole * (1 + 1e-12) + 1e-30);
    if (e.kinetic_once < 0.999 * e.kinetic_whole) ++shared;
  }
  std::printf("crushed coarse block at alpha 0.05236: %zu cracks, %zu events (%zu sharing a rise); kinetic energy made %.3e J; "
              "summed over events: whole %.3e, once %.3e, per crack %.3e, sphere %.3e, sphere once %.3e\n",
              s.cracks.size(), s.ae.closed.size(), shared, made, whole, once, per_crack, sphere, sphere_once);
  REQUIRE(s.ae.closed.size() > 10);
  REQUIRE(shared > 0);  // concurrent events, so that the case tests the sharing
  CHECK(once > 0.0);
  CHECK(sphere_once > 0.0);
  CHECK(once <= made);
  CHECK(sphere_once <= made);
  CHECK(whole > once);
}

TEST_CASE("damping work equals the energy a damped oscillator loses", "[energy][damping]") {
  Simulation s;
  thesis_material(s, 0.05236);
  s.bond.sigma_c_mean = s.bond.tau_c_mean = 1e15;
  add_ball(s, Vec3(0, 0, 0), R, true);
  add_ball(s, Vec3(2 * R + 1e-6, 0, 0), R);
  s.prepare();
  s.install_bonds(1e-2);
  s.timestep.fixed = true, s.timestep.value = 2e-9;
  s.prepare();
  s.balls.v[1] = Vec3(1e-3, 0, 0);
  s.energy.on = true;
  const double E0 = s.kinetic_energy();
  for (int k = 0; k < 20000; ++k) s.cycle();
  const EnergyLedger& e = s.energy;
  CHECK(e.stored() < 0.5 * E0);  // most of it is gone after ~7 cycles
  CHECK(e.damping == Approx(E0 - e.stored()).epsilon(1e-3));
  CHECK(std::abs(e.residual()) < 1e-3 * E0);
}

TEST_CASE("a driven ball's work goes into the bond and is released when it breaks", "[energy][bond]") {
  Simulation s;
  thesis_material(s, 0.0);
  add_ball(s, Vec3(0, 0, 0), R, true);
  add_ball(s, Vec3(2 * R, 0, 0), R, true);
  s.timestep.fixed = true, s.timestep.value = 1e-8;
  s.prepare();
  s.install_bonds(1e-6);
  s.energy.on = true;
  const double u_star = 156e6 / s.bonds[0].kn;
  s.balls.v[1] = Vec3(u_star / 1000 / s.dt, 0, 0);
  for (int k = 0; k < 500; ++k) s.cycle();
  const double half = 0.5 * s.bonds[0].kn * s.bonds[0].area() * std::pow(500 * u_star / 1000, 2);
  CHECK(s.energy.bond_strain == Approx(half).epsilon(3e-3));
  CHECK(s.energy.boundary == Approx(s.energy.bond_strain).epsilon(3e-3));
  for (int k = 0; k < 700; ++k) s.cycle();
  REQUIRE(s.cracks.size() == 1);
  CHECK(s.energy.bond_strain == 0.0);
  CHECK(s.energy.bond_break == Approx(s.cracks[0].energy));
  CHECK(std::abs(s.energy.residual()) < 3e-3 * s.energy.boundary);
}

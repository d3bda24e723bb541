// SPDX-License-Identifier: MIT
#include "driver/build.hpp"

#include <algorithm>

#include "core/text.hpp"
#include "io/hdf5_file.hpp"
#include "io/scene_waves.hpp"

namespace bpm {

namespace {
bool in_group(const GroupSpec& g, const Vec3& x, std::int64_t id) {
  switch (g.shape) {
    case GroupSpec::Shape::Box: return (x.array() >= g.lo.array()).all() && (x.array() <= g.hi.array()).all();
    case GroupSpec::Shape::Sphere: return (x - g.centre).norm() <= g.radius;
    case GroupSpec::Shape::CylinderShell: {
      const double rho = (x - g.centre).head<2>().norm();
      return rho >= g.radius && rho <= g.outer && x.z() >= g.z_lo && x.z() <= g.z_hi;
    }
    case GroupSpec::Shape::Ids:
      for (std::int64_t k : g.ids)
        if (k == id) return true;
      return false;
  }
  return false;
}
/// Every ball centre must lie on the balls' side of every wall that covers it (inside a cylinder, in
/// front of a plane, disc or rectangle): a ball behind a wall would be shot through it.
void check_enclosed(const Simulation& sim) {
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    const Wall& w = sim.walls[k];
    for (std::size_t i = 0; i < sim.balls.size(); ++i) {
      const double behind = w.behind(sim.balls.x[i]);
      if (behind > 0.0) {
        std::ostringstream msg;
        msg << "scene error: walls[" << k << "] (" << quote(w.name) << ") does not enclose the balls: ball " << i
            << " has its centre " << behind << " m on the far side of it (allowed: every centre on the balls' side)";
        throw InputError(msg.str());
      }
    }
  }
}
}  // namespace

PackingReport build_simulation(const Scene& scene, Simulation& sim, const GenesisCheckpoint& ck) {
  PackingReport report;
  sim.contact = scene.contact;
  sim.bond = scene.bond;
  sim.damping = scene.damping;
  sim.gravity = scene.gravity;
  sim.timestep = scene.timestep;
  sim.walls = scene.walls;
  sim.bond_rng.reseed(scene.seed ^ 0x626f6e6473ULL);  // "bonds": a stream apart from the packing
  Balls& b = sim.balls;
  switch (scene.balls.kind) {
    case BallSource::Kind::Packing: {
      PackingSpec spec = scene.balls.packing;
      spec.progress_seconds = scene.output.progress_period();
      report = pack_balls(sim, spec, ck);
      break;
    }
    case BallSource::Kind::List: {
      b.resize(scene.balls.list.size());
      for (std::size_t i = 0; i < scene.balls.list.size(); ++i) {
        const BallSpec& s = scene.balls.list[i];
        b.x[i] = s.x, b.v[i] = s.v, b.w[i] = s.w;
        b.density[i] = scene.contact.density;
        b.set_radius(i, s.R, scene.contact.Ec, scene.contact.kn_ks);
        b.mu[i] = scene.contact.mu;
        b.fixed[i] = s.fixed;
        if (!s.group.empty()) b.groups[i] |= sim.group_bit(s.group);
      }
      break;
    }
    case BallSource::Kind::File: {
      std::vector<Vec3> x;
      std::vector<double> R;
      read_sample(scene.balls.file, x, R);
      b.resize(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        b.x[i] = x[i];
        b.density[i] = scene.contact.density;
        b.set_radius(i, R[i], scene.contact.Ec, scene.contact.kn_ks);
        b.mu[i] = scene.contact.mu;
      }
      break;
    }
  }
  for (const GroupSpec& g : scene.groups) {
    const std::uint32_t bit = sim.group_bit(g.name);
    for (std::size_t i = 0; i < b.size(); ++i) {
      if (!in_group(g, b.x[i], static_cast<std::int64_t>(i))) continue;
      b.groups[i] |= bit;
      if (g.fixed) b.fixed[i] = 1, b.v[i] = g.velocity, b.w[i].setZero();
    }
  }
  if (b.size() == 0)
    throw InputError("scene error: [balls] makes no ball (a packing region too small for one ball of radius rmin?); "
                     "a run needs at least one");
  if (!scene.timestep.fixed && std::all_of(b.fixed.begin(), b.fixed.end(), [](std::uint8_t f) { return f != 0; }))
    throw InputError("scene error: timestep.mode = \"auto\" needs a free ball: every ball's velocity is prescribed, so "
                     "there is no critical step to estimate (give timestep.mode = \"fixed\" with a value)");
  check_enclosed(sim);
  sim.neighbors.skin = scene.skin;
  sim.prepare();
  if (scene.bonds_install == "touching") {
    std::vector<std::int64_t> excluded;
    sim.install_bonds(scene.bond_gap, scene.bond_exclusions, &excluded);
    for (std::size_t k = 0; k < excluded.size(); ++k)
      if (excluded[k] == 0)
        throw InputError("scene error: bonds.exclude[" + std::to_string(k) +
                         "] misses the sample: no touching pair of balls lies in it, so it leaves no bond out");
  }
  sim.joints = scene.joints;
  sim.install_joints();
  std::vector<std::int64_t> joined(sim.joints.size(), 0);
  for (const JointContact& jc : sim.joint_contacts) ++joined[jc.joint];
  for (std::size_t k = 0; k < joined.size(); ++k)
    if (joined[k] == 0)
      throw InputError("scene error: joints[" + std::to_string(k) +
                       "] misses the sample: no pair of neighbouring balls lies across it");
  sim.prepare();
  sim.energy = EnergyLedger{};
  sim.energy.on = scene.energy;  // the ledger covers the run, not genesis
  if (scene.joint_zone) {
    sim.energy.zone.on = true;
    sim.energy.zone.region = *scene.joint_zone;
    const bool any = std::any_of(sim.pairs.begin(), sim.pairs.end(), [&](const Pair& p) {
      return sim.energy.zone.region.contains_pair(sim.balls.x[p.a], sim.balls.x[p.b], sim.balls.R[p.a], sim.balls.R[p.b]);
    });
    if (!any)
      throw InputError("scene error: monitors.joint_zone misses the sample: no pair of neighbouring balls lies in it");
  }
  if (scene.ae_shear_wave_speed > 0.0 && b.size() > 0) {
    double rmean = 0.0;
    for (double r : b.R) rmean += r / static_cast<double>(b.size());
    sim.ae.on = true;
    sim.ae.event_duration = 4.0 * rmean / scene.ae_shear_wave_speed;  // thesis eq 3.17
    sim.ae.mw_constant = scene.ae_mw_constant;
    sim.ae.p_wave_speed = scene.ae_p_wave_speed;
    // r_cap: the thesis gives none; default two single-crack radii V_P T_ev (physics.md 13.4)
    sim.ae.sphere_cap = scene.ae_sphere_cap > 0.0 ? scene.ae_sphere_cap : 2.0 * scene.ae_p_wave_speed * sim.ae.event_duration;
    sim.ae.event_damping = scene.ae_event_damping;
    sim.ae.clustering = scene.ae_source_area ? AcousticEmission::Clustering::SourceArea : AcousticEmission::Clustering::SharedBall;
    sim.ae.shear_wave_speed = scene.ae_shear_wave_speed;
    if (scene.slip_rate > 0.0) {  // the same clustering rule, durations and magnitudes, without the sphere and damping
      sim.slip_events.on = true;
      sim.slip_events.event_duration = sim.ae.event_duration, sim.slip_events.mw_constant = sim.ae.mw_constant;
      sim.slip_events.clustering = sim.ae.clustering, sim.slip_events.shear_wave_speed = sim.ae.shear_wave_speed;
      sim.slip_rate = scene.slip_rate;
    }
  }
  if (sim.timestep.fixed && sim.dt_critical > 0.0 && sim.dt > kMaxSafety * sim.dt_critical)
    throw InputError("scene error: timestep.value = " + number_text(sim.dt) + " s is out of range: allowed at most " +
                     number_text(kMaxSafety * sim.dt_critical) + " s, sqrt(2) x this scene's critical step estimate " +
                     number_text(sim.dt_critical) + " s (beyond it central differences need not be stable: docs/physics.md 6)");
  build_waves(scene, sim);
  sim.guard_start = -1.0, sim.guard_work = 0.0;  // the blow-up guard watches the run, not genesis (which grows balls)
  return report;
}

}  // namespace bpm

// SPDX-License-Identifier: MIT
#include "genesis/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "contact/linear_contact.hpp"

namespace bpm {

Vec3 Region::random_point(Rng& rng, double margin) const {
  if (kind == Kind::Box) {
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = rng.uniform(lo[c] + margin, hi[c] - margin);
    return p;
  }
  const double rr = radius - margin;
  double px, py;
  do {
    px = rng.uniform(-rr, rr);
    py = rng.uniform(-rr, rr);
  } while (px * px + py * py > rr * rr);
  return centre + Vec3(px, py, rng.uniform(-0.5 * height + margin, 0.5 * height - margin));
}

std::int64_t ball_count_for_porosity(double volume, double porosity, double rmin, double rmax) {
  const double er3 = rmax > rmin ? (std::pow(rmax, 4) - std::pow(rmin, 4)) / (4.0 * (rmax - rmin)) : rmin * rmin * rmin;
  return static_cast<std::int64_t>(std::llround(volume * (1.0 - porosity) / (4.0 / 3.0 * M_PI * er3)));
}

std::vector<Index> spatial_sort(Balls& balls) {
  const std::size_t n = balls.size();
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n == 0) return order;
  Vec3 lo = balls.x[0], hi = balls.x[0];
  for (const Vec3& p : balls.x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 ext = (hi - lo).cwiseMax(Vec3::Constant(1e-30));
  auto spread = [](std::uint64_t v) {  // interleave 21 bits with two zero bits
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 t = ((balls.x[i] - lo).array() / ext.array()) * 2097151.0;
    code[i] = spread(static_cast<std::uint64_t>(t.x())) | spread(static_cast<std::uint64_t>(t.y())) << 1 |
              spread(static_cast<std::uint64_t>(t.z())) << 2;
  }
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return code[a] < code[b]; });
  balls.permute(order);
  return order;
}

namespace {

/// Random sequential placement: radii uniform in [rmin, rmax], centres uniform in the region,
/// rejected while the ball at scale s0 would overlap one already placed (hash grid lookup).
void place_without_overlap(Balls& b, const PackingSpec& spec, double s0, Rng& rng) {
  const std::int64_t n = static_cast<std::int64_t>(b.size());
  const Region& reg = spec.region;
  const Vec3 lo = reg.kind == Region::Kind::Box ? reg.lo : reg.centre - Vec3(reg.radius, reg.radius, 0.5 * reg.height);
  const Vec3 hi = reg.kind == Region::Kind::Box ? reg.hi : reg.centre + Vec3(reg.radius, reg.radius, 0.5 * reg.height);
  const double h = 2.0 * s0 * spec.rmax;
  const Eigen::Array3i dims = (((hi - lo) / h).array().floor() + 1.0).cast<int>();
  std::vector<std::vector<Index>> cells(static_cast<std::size_t>(dims.prod()));
  auto cell_of = [&](const Vec3& x) {
    Eigen::Array3i c = ((x - lo) / h).array().floor().cast<int>();
    return c.max(0).min(dims - 1);
  };
  for (std::int64_t i = 0; i < n; ++i) {
    b.R[i] = rng.uniform(spec.rmin, spec.rmax);
    for (int attempt = 0;; ++attempt) {
      if (attempt == 100000)
        throw InputError("scene error: balls.packing could not place ball " + std::to_string(i) + " of " +
                         std::to_string(n) + " without overlap: the region is too small for this porosity and radius range");
      const Vec3 x = reg.random_point(rng, b.R[i]);
      const Eigen::Array3i c = cell_of(x);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const Eigen::Array3i q = c + Eigen::Array3i(dx, dy, dz);
            if ((q < 0).any() || (q >= dims).any()) continue;
            for (Index j : cells[(q.z() * dims.y() + q.y()) * dims.x() + q.x()])
              if ((b.x[j] - x).norm() < s0 * (b.R[i] + b.R[j])) {
                free = false;
                break;
              }
          }
      if (!free) continue;
      b.x[i] = x;
      cells[(c.z() * dims.y() + c.y()) * dims.x() + c.x()].push_back(static_cast<Index>(i));
      break;
    }
  }
}

}  // namespace

double mean_contact_stress(const Simulation& sim, double volume) {
  const Balls& b = sim.balls;
  const double trace = deterministic_sum(static_cast<std::int64_t>(sim.pairs.size()), [&](std::int64_t q) {
    const Pair& p = sim.pairs[q];
    const Vec3 l = b.x[p.b] - b.x[p.a];
    const double d = l.norm();
    const double Un = b.R[p.a] + b.R[p.b] - d;
    if (Un < 0.0 || d == 0.0) return 0.0;
    const Vec3 F = series(b.kn[p.a], b.kn[p.b]) * Un * (l / d) + p.Fs;
    return l.dot(F);  // trace of (l_i F_j + l_j F_i)/2
  });
  return trace / (3.0 * volume);
}

std::vector<Index> floaters(const Simulation& sim, int min_contacts) {
  const Balls& b = sim.balls;
  std::vector<int> count(b.size(), 0);
  for (const Pair& p : sim.pairs)
    if (b.R[p.a] + b.R[p.b] - (b.x[p.b] - b.x[p.a]).norm() >= 0.0) ++count[p.a], ++count[p.b];
  std::vector<Index> out;
  for (std::size_t i = 0; i < b.size(); ++i) {
    for (const Wall& w : sim.walls) {
      double Un;
      Vec3 n;
      if (w.touch(b.x[i], b.R[i], Un, n)) ++count[i];
    }
    if (b.fixed[i] == 0 && count[i] < min_contacts) out.push_back(static_cast<Index>(i));
  }
  return out;
}

namespace {

/// Cycle at least `steps` steps, then until equilibrium or another `steps`.
void settle(Simulation& sim, std::int64_t steps, double tolerance) {
  for (std::int64_t k = 0; k < steps; ++k) sim.cycle();
  for (std::int64_t k = 0; k < steps && sim.unbalanced_ratio() > tolerance; k += 50)
    for (int j = 0; j < 50; ++j) sim.cycle();
}

/// Genesis step 2: hold the mean stress at sigma0 by scaling all radii (physics.md 8), as a servo:
/// every 20 steps alpha - 1 = g 3 V (sigma0 - sigma_m) / sum_c K_n (R_A + R_B) d with g = 1/2
/// (the one-step linear estimate, halved because the assembly relaxes while it cycles), until
/// |sigma_m - sigma0| <= tol sigma0 at every check of cycle_steps consecutive steps.
/// Returns the number of radius changes.
int install_isotropic_stress(Simulation& sim, const PackingSpec& spec, double& sigma_m) {
  Balls& b = sim.balls;
  const double V = spec.region.volume();
  const std::int64_t every = 20, budget = spec.max_iterations * spec.cycle_steps * 4;
  std::int64_t calm = 0;  // steps for which the stress has stayed within the tolerance
  int changes = 0;
  for (std::int64_t k = 0; k < budget; k += every) {
    sigma_m = mean_contact_stress(sim, V);
    if (std::abs(sigma_m - spec.sigma0) <= spec.stress_tolerance * spec.sigma0) {
      calm += every;
      if (calm >= spec.cycle_steps && sim.unbalanced_ratio() < 10 * spec.tolerance) return changes;
    } else {
      calm = 0;
      double stiff = 0.0;
      for (const Pair& p : sim.pairs) {
        const double d = (b.x[p.b] - b.x[p.a]).norm();
        if (b.R[p.a] + b.R[p.b] - d >= 0.0) stiff += series(b.kn[p.a], b.kn[p.b]) * (b.R[p.a] + b.R[p.b]) * d;
      }
      // Without contacts, grow by 1 % and look again.
      const double alpha = stiff > 0.0 ? 1.0 + 0.5 * 3.0 * V * (spec.sigma0 - sigma_m) / stiff : 1.01;
      for (std::size_t i = 0; i < b.size(); ++i) b.set_radius(i, alpha * b.R[i], sim.contact.Ec, sim.contact.kn_ks);
      ++changes;
    }
    for (std::int64_t j = 0; j < every; ++j) sim.cycle();
  }
  sigma_m = mean_contact_stress(sim, V);
  return changes;
}

/// Genesis step 3: grow each floater toward touching its third-nearest neighbour (among its
/// Verlet pairs) with an overlap of about sigma0 pi R^2 / K_n (physics.md 8), by at most 10 % of
/// its radius per round.
void grow_floaters(Simulation& sim, const std::vector<Index>& fl, int min_contacts, double sigma0) {
  Balls& b = sim.balls;
  std::vector<std::vector<double>> gaps(b.size());
  for (Index i : fl) gaps[i].reserve(16);
  std::vector<std::uint8_t> is_floater(b.size(), 0);
  for (Index i : fl) is_floater[i] = 1;
  for (const Pair& p : sim.pairs) {
    const double gap = (b.x[p.b] - b.x[p.a]).norm() - b.R[p.a] - b.R[p.b];
    if (is_floater[p.a]) gaps[p.a].push_back(gap);
    if (is_floater[p.b]) gaps[p.b].push_back(gap);
  }
  for (Index i : fl) {
    std::vector<double>& g = gaps[i];
    std::sort(g.begin(), g.end());
    const double overlap = sigma0 > 0.0 ? sigma0 * M_PI * b.R[i] * b.R[i] / (0.5 * b.kn[i]) : 0.0;
    // Fewer candidates than needed: grow by half the skin and look again next round.
    const double grow = g.size() >= static_cast<std::size_t>(min_contacts) ? g[min_contacts - 1] + overlap
                                                                             : 0.5 * sim.neighbors.skin;
    // At most 10 % of the radius per round: the growth adds to the overlaps the floater already
    // has, and a small ball next to a far third neighbour would otherwise be swallowed.
    if (grow > 0.0) b.set_radius(i, b.R[i] + std::min(grow, 0.1 * b.R[i]), sim.contact.Ec, sim.contact.kn_ks);
  }
}

}  // namespace

PackingReport pack_balls(Simulation& sim, const PackingSpec& spec, bool progress) {
  PackingReport rep;
  Rng rng(spec.seed);
  const std::int64_t n = spec.count > 0 ? spec.count
                                        : ball_count_for_porosity(spec.region.volume(), spec.porosity, spec.rmin, spec.rmax);
  rep.balls = n;
  Balls& b = sim.balls;
  b.resize(n);
  const double s0 = 0.5;  // start at half size: solid fraction (1 - n)/8
  place_without_overlap(b, spec, s0, rng);
  for (std::int64_t i = 0; i < n; ++i) b.density[i] = sim.contact.density;
  spatial_sort(b);
  const std::vector<double> r_final = b.R;

  // Walls stay still, friction is off and damping is 0.7 while packing (thesis 4.2).
  const std::vector<Wall> saved = sim.walls;
  for (Wall& w : sim.walls) w.velocity.setZero(), w.radial_velocity = 0.0, w.servo.on = false;
  const double damping = sim.damping;
  sim.damping = 0.7;
  const TimestepControl timestep = sim.timestep;  // packing always runs at the automatic step
  sim.timestep = TimestepControl{};
  auto set_scale = [&](double s) {  // radius multiplier of thesis eq 4.2, applied to the final radii
    for (std::int64_t i = 0; i < n; ++i) b.set_radius(i, s * r_final[i], sim.contact.Ec, sim.contact.kn_ks);
  };
  double rmean = 0.0;
  for (double r : r_final) rmean += r / static_cast<double>(n);
  std::fill(b.mu.begin(), b.mu.end(), 0.0);
  set_scale(s0);
  sim.neighbors.skin = 0.4 * rmean;
  sim.prepare();
  auto porosity = [&] {
    double vs = 0.0;
    for (double r : b.R) vs += 4.0 / 3.0 * M_PI * r * r * r;
    return 1.0 - vs / spec.region.volume();
  };
  // Step 1. Radii grow a little every step (not in jumps), so overlaps stay small even for wide
  // radius ratios; the time step is re-estimated at the end of each stage (it only grows).
  double s_prev = s0;
  for (int stage = 1; stage <= spec.stages; ++stage) {
    const double s_next = s0 + (1.0 - s0) * stage / spec.stages;
    for (std::int64_t k = 1; k <= spec.steps_per_stage; ++k) {
      const double s = s_prev + (s_next - s_prev) * static_cast<double>(k) / static_cast<double>(spec.steps_per_stage);
      set_scale(s);
      sim.cycle();
    }
    s_prev = s_next;
    sim.prepare();
    if (progress)
      std::fprintf(stderr, "genesis: growth stage %d/%d, %lld balls, unbalanced ratio %.2e\n", stage, spec.stages,
                   static_cast<long long>(n), sim.unbalanced_ratio());
  }
  std::int64_t settled = 0;
  while (settled < spec.max_settle_steps) {
    for (int k = 0; k < 100; ++k) sim.cycle();
    settled += 100;
    if (sim.unbalanced_ratio() < spec.tolerance) break;
  }
  rep.porosity_packed = porosity();
  if (progress)
    std::fprintf(stderr, "genesis: settled after %lld steps, porosity %.4f, unbalanced ratio %.2e, mean stress %.3g Pa\n",
                 static_cast<long long>(settled), rep.porosity_packed, sim.unbalanced_ratio(),
                 mean_contact_stress(sim, spec.region.volume()));
  if (spec.sigma0 > 0.0) {
    // Steps 2 and 3; the stress is installed again whenever grown floaters raise it too far.
    rep.stress_iterations = install_isotropic_stress(sim, spec, rep.mean_stress);
    std::vector<Index> fl = spec.floater_contacts > 0 ? floaters(sim, spec.floater_contacts) : std::vector<Index>{};
    rep.floaters_initial = static_cast<std::int64_t>(fl.size());
    for (int round = 0; round < spec.max_iterations && !fl.empty(); ++round) {
      grow_floaters(sim, fl, spec.floater_contacts, spec.sigma0);
      sim.prepare();
      settle(sim, spec.cycle_steps, spec.tolerance);
      rep.mean_stress = mean_contact_stress(sim, spec.region.volume());
      if (rep.mean_stress > (1.0 + spec.stress_tolerance) * spec.sigma0)  // grown floaters must not raise it
        rep.stress_iterations += install_isotropic_stress(sim, spec, rep.mean_stress);
      fl = floaters(sim, spec.floater_contacts);
      if (progress)
        std::fprintf(stderr, "genesis: floater round %d, %zu floaters left, mean stress %.4g Pa\n", round + 1,
                     fl.size(), rep.mean_stress);
    }
    // Floaters may have left the stress below sigma0: install it once more at the end.
    rep.stress_iterations += install_isotropic_stress(sim, spec, rep.mean_stress);
    rep.floaters_final = static_cast<std::int64_t>(floaters(sim, spec.floater_contacts).size());
  }
  rep.porosity = porosity();
  rep.unbalanced_ratio = sim.unbalanced_ratio();
  if (progress)
    std::fprintf(stderr, "genesis: %lld balls, porosity %.4f, mean stress %.4g Pa, %lld floaters\n",
                 static_cast<long long>(n), rep.porosity, rep.mean_stress, static_cast<long long>(rep.floaters_final));
  // Restore the scene's walls where they are now (positions unchanged: they did not move).
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    Wall& w = sim.walls[k];
    w.velocity = saved[k].velocity, w.radial_velocity = saved[k].radial_velocity, w.servo = saved[k].servo;
    w.displacement.setZero();
  }
  sim.damping = damping;
  sim.timestep = timestep;
  std::fill(b.mu.begin(), b.mu.end(), sim.contact.mu);
  for (std::int64_t i = 0; i < n; ++i) b.v[i].setZero(), b.w[i].setZero();
  sim.step = 0;
  sim.time = 0.0;
  return rep;
}

}  // namespace bpm

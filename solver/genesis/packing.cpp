// SPDX-License-Identifier: MIT
#include "genesis/packing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "contact/linear_contact.hpp"
#include "core/every.hpp"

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

double ball_count_exact(double volume, double porosity, double rmin, double rmax) {
  const double er3 = rmax > rmin ? (std::pow(rmax, 4) - std::pow(rmin, 4)) / (4.0 * (rmax - rmin)) : rmin * rmin * rmin;
  return volume * (1.0 - porosity) / (4.0 / 3.0 * M_PI * er3);
}

std::int64_t ball_count_for_porosity(double volume, double porosity, double rmin, double rmax) {
  return static_cast<std::int64_t>(std::llround(ball_count_exact(volume, porosity, rmin, rmax)));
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

/// Sum of the ball volumes (overlaps ignored): porosity = 1 - this / region volume [m^3].
double solid_volume(const Balls& b) {
  double vs = 0.0;
  for (double r : b.R) vs += 4.0 / 3.0 * M_PI * r * r * r;
  return vs;
}

/// Hash grid of cubic cells of edge h over a box (points outside it fall into the border cells):
/// every ball whose centre lies within h of a point is in the point's cell or the 26 around it.
struct CellGrid {
  Vec3 lo;
  double h;
  Eigen::Array3i dims;
  std::vector<std::vector<Index>> cells;

  /// Cells of edge at least h_, as many as grid_edge allows for `points` balls.
  CellGrid(const Vec3& lo_, const Vec3& hi, double h_, std::size_t points) : lo(lo_), h(grid_edge(hi - lo_, h_, points)) {
    for (int c = 0; c < 3; ++c) dims[c] = static_cast<int>(cells_along(hi[c] - lo[c], h));
    cells.resize(static_cast<std::size_t>(dims.cast<std::int64_t>().prod()));
  }
  Eigen::Array3i cell_of(const Vec3& x) const {  // clamped in double before the cast
    return ((x - lo) / h).array().floor().max(0.0).min((dims - 1).cast<double>()).cast<int>();
  }
  std::size_t flat(const Eigen::Array3i& c) const {
    return static_cast<std::size_t>((static_cast<std::int64_t>(c.z()) * dims.y() + c.y()) * dims.x() + c.x());
  }
  void add(Index i, const Vec3& x) { cells[flat(cell_of(x))].push_back(i); }
  /// f(j) for the balls of the 27 cells around x, in a fixed order, until f returns false;
  /// returns false when it did.
  template <class F>
  bool each_near(const Vec3& x, F f) const {
    const Eigen::Array3i c = cell_of(x);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Array3i q = c + Eigen::Array3i(dx, dy, dz);
          if ((q < 0).any() || (q >= dims).any()) continue;
          for (Index j : cells[flat(q)])
            if (!f(j)) return false;
        }
    return true;
  }
};

/// Random sequential placement: radii uniform in [rmin, rmax], centres uniform in the region,
/// rejected while the ball at scale s0 would overlap one already placed (hash grid lookup).
void place_without_overlap(Balls& b, const PackingSpec& spec, double s0, Rng& rng) {
  const std::int64_t n = static_cast<std::int64_t>(b.size());
  const Region& reg = spec.region;
  const Vec3 lo = reg.kind == Region::Kind::Box ? reg.lo : reg.centre - Vec3(reg.radius, reg.radius, 0.5 * reg.height);
  const Vec3 hi = reg.kind == Region::Kind::Box ? reg.hi : reg.centre + Vec3(reg.radius, reg.radius, 0.5 * reg.height);
  CellGrid grid(lo, hi, 2.0 * s0 * spec.rmax, b.size());
  for (std::int64_t i = 0; i < n; ++i) {
    b.R[i] = rng.uniform(spec.rmin, spec.rmax);
    for (int attempt = 0;; ++attempt) {
      if (attempt == 100000)
        throw InputError("scene error: balls.packing could not place ball " + std::to_string(i) + " of " +
                         std::to_string(n) + " without overlap: the region is too small for this porosity and radius range");
      const Vec3 x = reg.random_point(rng, b.R[i]);
      const bool free = grid.each_near(x, [&](Index j) { return !((b.x[j] - x).norm() < s0 * (b.R[i] + b.R[j])); });
      if (!free) continue;
      b.x[i] = x;
      grid.add(static_cast<Index>(i), x);
      break;
    }
  }
}

/// Largest radius r of a ball centred at x + (R + r) d (touching the ball (x, R) in direction d)
/// that does not overlap wall w: infinity when w does not limit it, negative when even r = 0
/// does (the point x + R d lies beyond the wall). Discs and rectangles count as their whole plane.
double wall_room(const Wall& w, const Vec3& x, double R, const Vec3& d) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (w.shape == WallShape::Cylinder) {
    // |g + r e| <= radius - r with g, e the parts of x + R d - point and d across the axis:
    // (1 - |e|^2) r^2 - 2 (g.e + radius) r - (|g|^2 - radius^2) >= 0; its smaller root.
    const Vec3 rel = x - w.point;
    const Vec3 e = d - d.dot(w.normal) * w.normal;
    const Vec3 g = rel - rel.dot(w.normal) * w.normal + R * e;
    const double c = g.squaredNorm() - w.radius * w.radius;
    if (c >= 0.0) return -1.0;
    const double a = 1.0 - e.squaredNorm(), b = g.dot(e) + w.radius;
    return -c / (b + std::sqrt(std::max(0.0, b * b + a * c)));
  }
  const double dist = (x - w.point).dot(w.normal);  // the plane: distance of x + (R + r) d at least r
  if (dist < 0.0) return inf;                        // a ball behind the plane: not its side
  const double dn = d.dot(w.normal), room = dist + R * dn;
  if (room < 0.0) return -1.0;
  return dn < 1.0 ? room / (1.0 - dn) : inf;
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

Vec3 insertion_direction(Rng& rng, bool uniform) {
  if (uniform) {  // z = 2 u_1 - 1, phi = 2 pi u_2 (physics.md 8)
    const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * M_PI), s = std::sqrt(1.0 - z * z);
    return Vec3(s * std::cos(phi), s * std::sin(phi), z);
  }
  const double theta = rng.uniform(0.0, 2.0 * M_PI), phi = rng.uniform(0.0, 2.0 * M_PI);
  return Vec3(std::sin(theta) * std::cos(phi), std::cos(theta) * std::cos(phi), std::sin(phi));  // eq 4.3
}

InsertionOutcome insert_balls(Simulation& sim, const PorosityReduction& spec, double volume, Rng& rng) {
  Balls& b = sim.balls;
  InsertionOutcome out;
  std::int64_t& inserted = out.inserted;
  InsertionRejections& why = out.rejected;
  if (b.size() == 0) return out;
  // Grid edge: a ball j can overlap a new ball (radius <= r_max, centre within R_1 + r_max of
  // x_1) only if |x_j - x_1| < R_1 + R_j + 2 r_max <= h; contacts of p1 are closer still.
  double solid = solid_volume(b), rbig = spec.r_max;
  Vec3 lo = b.x[0], hi = b.x[0];
  for (std::size_t i = 0; i < b.size(); ++i) {
    rbig = std::max(rbig, b.R[i]);
    lo = lo.cwiseMin(b.x[i]), hi = hi.cwiseMax(b.x[i]);
  }
  const double h = 2.0 * (rbig + spec.r_max);
  CellGrid grid(lo - Vec3::Constant(h), hi + Vec3::Constant(h), h, b.size());
  for (std::size_t i = 0; i < b.size(); ++i) grid.add(static_cast<Index>(i), b.x[i]);
  const double cos_angle = std::cos(spec.angle);
  auto reached = [&] {
    return (spec.target_porosity > 0.0 && 1.0 - solid / volume <= spec.target_porosity) ||
           (spec.count > 0 && inserted >= spec.count);
  };
  std::int64_t& attempts = out.attempts;
  for (; attempts < spec.max_attempts && !reached(); ++attempts) {
    const std::size_t n = b.size();
    const std::size_t p1 = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
    const Vec3 d = insertion_direction(rng, spec.uniform_directions);
    const Vec3 x1 = b.x[p1];
    const double R1 = b.R[p1];
    double r = std::numeric_limits<double>::infinity();
    std::int64_t* closed = nullptr;  // the reason a neighbour closes the direction
    grid.each_near(x1, [&](Index j) {
      if (static_cast<std::size_t>(j) == p1) return true;
      const Vec3 w = b.x[j] - x1;
      const double dist = w.norm(), Rj = b.R[j];
      if (dist <= (R1 + Rj) * (1.0 + 1e-9) && w.dot(d) >= cos_angle * dist) return closed = &why.near_contact, false;
      const double B = (w - R1 * d).squaredNorm() - Rj * Rj;
      if (B <= 0.0) return closed = &why.inside_ball, false;  // x_1 + R_1 d inside ball j
      const double A = 2.0 * (R1 - Rj - d.dot(w));
      if (A < 0.0) r = std::min(r, B / -A);
      return true;
    });
    if (closed) {
      ++*closed;
      continue;
    }
    for (const Wall& w : sim.walls) r = std::min(r, wall_room(w, x1, R1, d));
    if (!(r >= 0.0)) {  // (NaN included)
      ++why.beyond_wall;
      continue;
    }
    if (r < spec.r_min) {
      ++why.too_small;
      continue;
    }
    if (r > spec.r_max) {
      if (!spec.fill_large) {
        ++why.too_large;
        continue;
      }
      r = spec.r_max, ++out.filled_large;
    }
    b.resize(n + 1);  // velocity, spin, force zero; free; no group
    b.x[n] = x1 + (R1 + r) * d;
    b.density[n] = b.density[p1];
    b.set_radius(n, r, sim.contact.Ec, sim.contact.kn_ks);
    b.mu[n] = b.mu[p1];
    grid.add(static_cast<Index>(n), b.x[n]);
    solid += 4.0 / 3.0 * M_PI * r * r * r;
    ++inserted;
  }
  sim.neighbors.force_rebuild = true;
  return out;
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

/// Genesis conditions (thesis 4.2): walls held still, friction off, damping 0.7, automatic time
/// step. The constructor sets them; release() gives back the scene's (walls where they are now:
/// they did not move) and leaves the balls at rest at step 0.
class GenesisConditions {
 public:
  explicit GenesisConditions(Simulation& sim)
      : sim_(sim), walls_(sim.walls), damping_(sim.damping), timestep_(sim.timestep) {
    for (Wall& w : sim.walls) w.velocity.setZero(), w.radial_velocity = 0.0, w.servo.on = false;
    sim.damping = 0.7;
    sim.timestep = TimestepControl{};
    std::fill(sim.balls.mu.begin(), sim.balls.mu.end(), 0.0);
  }
  void release() {
    for (std::size_t k = 0; k < sim_.walls.size(); ++k) {
      Wall& w = sim_.walls[k];
      w.velocity = walls_[k].velocity, w.radial_velocity = walls_[k].radial_velocity, w.servo = walls_[k].servo;
      w.displacement.setZero();
    }
    sim_.damping = damping_;
    sim_.timestep = timestep_;
    Balls& b = sim_.balls;
    std::fill(b.mu.begin(), b.mu.end(), sim_.contact.mu);
    for (std::size_t i = 0; i < b.size(); ++i) b.v[i].setZero(), b.w[i].setZero();
    sim_.step = 0;
    sim_.time = 0.0;
  }

 private:
  Simulation& sim_;
  const std::vector<Wall> walls_;
  const double damping_;
  const TimestepControl timestep_;
};

/// Cycle at least `steps` steps, then until equilibrium or another `steps`.
void settle(Simulation& sim, std::int64_t steps, double tolerance) {
  for (std::int64_t k = 0; k < steps; ++k) sim.cycle();
  for (std::int64_t k = 0; k < steps && sim.unbalanced_ratio() > tolerance; k += 50)
    for (int j = 0; j < 50; ++j) sim.cycle();
}

/// Genesis step 2: hold the mean stress at sigma0 by scaling all radii (physics.md 8), as a servo:
/// every 20 steps alpha - 1 = g 3 V (sigma0 - sigma_m) / sum_c K_n (R_A + R_B) d with g = 1/2
/// (the one-step linear estimate, halved because the assembly relaxes while it cycles), until
/// |sigma_m - sigma0| <= tol sigma0 at every check of cycle_steps consecutive steps. The radii
/// change only at checks outside the tolerance, or with spec.servo_every_check at every check.
/// Returns the number of radius changes.
int install_isotropic_stress(Simulation& sim, const PackingSpec& spec, double& sigma_m) {
  Balls& b = sim.balls;
  const double V = spec.region.volume();
  const std::int64_t every = 20, budget = spec.max_iterations * spec.cycle_steps * 4;
  std::int64_t calm = 0;  // steps for which the stress has stayed within the tolerance
  int changes = 0;
  Every progress(spec.progress_seconds);
  for (std::int64_t k = 0; k < budget; k += every) {
    sigma_m = mean_contact_stress(sim, V);
    if (progress.due())
      std::fprintf(stderr, "genesis: stress servo, step %lld of at most %lld, mean stress %.4g Pa (%.4g Pa wanted), "
                   "unbalanced ratio %.2e, %d radius changes\n", static_cast<long long>(k), static_cast<long long>(budget),
                   sigma_m, spec.sigma0, sim.unbalanced_ratio(), changes);
    const bool inside = std::abs(sigma_m - spec.sigma0) <= spec.stress_tolerance * spec.sigma0;
    calm = inside ? calm + every : 0;
    if (calm >= spec.cycle_steps && sim.unbalanced_ratio() < 10 * spec.tolerance) return changes;
    if (!inside || spec.servo_every_check) {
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

/// Overlap of a contact of ball i carrying about sigma0 pi R^2 at stiffness K_n/2 (physics.md 8) [m].
double sigma0_overlap(const Balls& b, Index i, double sigma0) {
  return sigma0 > 0.0 ? sigma0 * M_PI * b.R[i] * b.R[i] / (0.5 * b.kn[i]) : 0.0;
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
    const double overlap = sigma0_overlap(b, i, sigma0);
    // Fewer candidates than needed: grow by half the skin and look again next round.
    const double grow = g.size() >= static_cast<std::size_t>(min_contacts) ? g[min_contacts - 1] + overlap
                                                                             : 0.5 * sim.neighbors.skin;
    // At most 10 % of the radius per round: the growth adds to the overlaps the floater already
    // has, and a small ball next to a far third neighbour would otherwise be swallowed.
    if (grow > 0.0) b.set_radius(i, b.R[i] + std::min(grow, 0.1 * b.R[i]), sim.contact.Ec, sim.contact.kn_ks);
  }
}

/// Thesis 4.4, floaters grown while all other balls are locked: "if [their contact forces] are
/// too high, their radii are reduced". A ball of `grown` whose min_contacts-th strongest contact
/// (ball-ball and ball-wall, by overlap) overlaps by more than twice the sigma0 overlap shrinks so
/// that this contact is left at the sigma0 overlap: it keeps min_contacts contacts. Returns the
/// number of balls shrunk.
std::int64_t trim_overloaded(Simulation& sim, const std::vector<Index>& grown, int min_contacts, double sigma0) {
  Balls& b = sim.balls;
  std::vector<std::uint8_t> mine(b.size(), 0);
  for (Index i : grown) mine[i] = 1;
  std::vector<std::vector<double>> overlaps(b.size());
  for (const Pair& p : sim.pairs) {
    const double u = b.R[p.a] + b.R[p.b] - (b.x[p.b] - b.x[p.a]).norm();
    if (u < 0.0) continue;
    if (mine[p.a]) overlaps[p.a].push_back(u);
    if (mine[p.b]) overlaps[p.b].push_back(u);
  }
  std::int64_t trimmed = 0;
  for (Index i : grown) {
    std::vector<double>& u = overlaps[i];
    for (const Wall& w : sim.walls) {
      double Un;
      Vec3 n;
      if (w.touch(b.x[i], b.R[i], Un, n)) u.push_back(Un);
    }
    if (u.size() < static_cast<std::size_t>(min_contacts)) continue;  // a floater: it grows instead
    std::sort(u.begin(), u.end(), std::greater<double>());
    const double weakest = u[min_contacts - 1], u0 = sigma0_overlap(b, i, sigma0);
    if (weakest <= 2.0 * u0) continue;
    b.set_radius(i, b.R[i] - (weakest - u0), sim.contact.Ec, sim.contact.kn_ks);
    ++trimmed;
  }
  return trimmed;
}

/// Genesis step 3 on the floaters fl, round by round (at most spec.max_iterations): grow them and
/// cycle. Free (locked = false): all radii are scaled back to sigma0 whenever the mean stress has
/// risen above it by more than the tolerance; rounds end when no floater is left. Locked (every
/// ball but fl fixed): the balls of the first fl are trimmed (trim_overloaded) instead; rounds end
/// when none is a floater and none needs trimming. Returns the floaters left.
/// Floater rounds from round `first` on; `after_round(rounds done, floaters left)` after each.
std::vector<Index> treat_floaters(Simulation& sim, const PackingSpec& spec, std::vector<Index> fl, bool locked,
                                  PackingReport& rep, const char* what, int first = 0,
                                  const std::function<void(int, const std::vector<Index>&)>& after_round = {}) {
  const std::vector<Index> grown = locked ? fl : std::vector<Index>{};
  const bool progress = spec.progress();
  for (int round = first; round < spec.max_iterations; ++round) {
    const std::int64_t trimmed = locked ? trim_overloaded(sim, grown, spec.floater_contacts, spec.sigma0) : 0;
    if (fl.empty() && trimmed == 0) break;
    grow_floaters(sim, fl, spec.floater_contacts, spec.sigma0);
    sim.prepare();
    settle(sim, spec.cycle_steps, spec.tolerance);
    rep.mean_stress = mean_contact_stress(sim, spec.region.volume());
    if (!locked && rep.mean_stress > (1.0 + spec.stress_tolerance) * spec.sigma0)  // grown floaters must not raise it
      rep.stress_iterations += install_isotropic_stress(sim, spec, rep.mean_stress);
    fl = floaters(sim, spec.floater_contacts);
    if (progress && locked)
      std::fprintf(stderr, "genesis: %s %d, %lld trimmed, %zu floaters left, mean stress %.4g Pa\n", what, round + 1,
                   static_cast<long long>(trimmed), fl.size(), rep.mean_stress);
    else if (progress)
      std::fprintf(stderr, "genesis: %s %d, %zu floaters left, mean stress %.4g Pa\n", what, round + 1, fl.size(),
                   rep.mean_stress);
    if (after_round) after_round(round + 1, fl);
  }
  return fl;
}

}  // namespace

void reduce_porosity(Simulation& sim, const PackingSpec& packing, PackingReport& rep) {
  if (packing.sigma0 <= 0.0 || !(packing.reduction.r_min <= packing.reduction.r_max))
    throw InputError("genesis: porosity reduction needs isotropic_stress > 0 and r_insert_min <= r_insert_max");
  PackingSpec spec = packing;  // steps 2 and 3 as in the packing, with step 4's own number of rounds
  if (packing.reduction.max_iterations > 0) spec.max_iterations = packing.reduction.max_iterations;
  const bool progress = spec.progress();
  Balls& b = sim.balls;
  const double V = spec.region.volume();
  GenesisConditions genesis(sim);
  Rng rng(spec.seed ^ 0x696e73657274ULL);  // "insert": a stream of its own, from the packing seed
  rep.reduced = true;
  rep.porosity_before_insertion = 1.0 - solid_volume(b) / V;
  const InsertionOutcome ins = insert_balls(sim, spec.reduction, V, rng);
  rep.insertion_attempts = ins.attempts, rep.inserted = ins.inserted;
  rep.filled_large = ins.filled_large, rep.rejected = ins.rejected;
  rep.porosity_after_insertion = 1.0 - solid_volume(b) / V;
  // New order along the Morton curve: the pair list restarts (no bonds yet, and without friction
  // no shear force to carry).
  spatial_sort(b);
  sim.pairs.clear();
  sim.prepare();
  std::vector<Index> fl = spec.floater_contacts > 0 ? floaters(sim, spec.floater_contacts) : std::vector<Index>{};
  rep.floaters_after_insertion = static_cast<std::int64_t>(fl.size());
  if (progress)
    std::fprintf(stderr, "genesis: porosity reduction: %lld balls inserted in %lld attempts (%lld of r_max in larger "
                 "voids; rejected: %lld near a contact, %lld inside a ball, %lld beyond a wall, %lld too small, %lld "
                 "too large), porosity %.4f -> %.4f, %zu floaters\n",
                 static_cast<long long>(rep.inserted), static_cast<long long>(rep.insertion_attempts),
                 static_cast<long long>(rep.filled_large), static_cast<long long>(rep.rejected.near_contact),
                 static_cast<long long>(rep.rejected.inside_ball), static_cast<long long>(rep.rejected.beyond_wall),
                 static_cast<long long>(rep.rejected.too_small), static_cast<long long>(rep.rejected.too_large),
                 rep.porosity_before_insertion, rep.porosity_after_insertion, fl.size());
  fl = treat_floaters(sim, spec, fl, false, rep, "insertion floater round");
  rep.floaters_locked = static_cast<std::int64_t>(fl.size());
  if (!fl.empty()) {
    const std::vector<std::uint8_t> was_fixed = b.fixed;
    std::vector<std::uint8_t> free(b.size(), 0);
    for (Index i : fl) free[i] = 1;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (!free[i]) b.fixed[i] = 1, b.v[i].setZero(), b.w[i].setZero();
    treat_floaters(sim, spec, fl, true, rep, "locked floater round");
    b.fixed = was_fixed;
    for (std::size_t i = 0; i < b.size(); ++i) b.v[i].setZero(), b.w[i].setZero();
  }
  rep.stress_iterations += install_isotropic_stress(sim, spec, rep.mean_stress);
  rep.floaters_final = static_cast<std::int64_t>(floaters(sim, spec.floater_contacts).size());
  rep.balls = static_cast<std::int64_t>(b.size());
  rep.porosity = 1.0 - solid_volume(b) / V;
  rep.unbalanced_ratio = sim.unbalanced_ratio();
  if (progress)
    std::fprintf(stderr, "genesis: porosity reduction done, %lld balls, porosity %.4f, mean stress %.4g Pa, %lld floaters\n",
                 static_cast<long long>(rep.balls), rep.porosity, rep.mean_stress,
                 static_cast<long long>(rep.floaters_final));
  genesis.release();
}

PackingReport pack_balls(Simulation& sim, const PackingSpec& spec, const GenesisCheckpoint& ck) {
  const bool progress = spec.progress();
  GenesisStage st;
  PackingReport& rep = st.rep;
  Balls& b = sim.balls;
  GenesisConditions genesis(sim);  // walls still, damping 0.7, automatic time step; friction off below
  auto save = [&] {
    // the report's unbalanced ratio as it stands, kept in the checkpoint: a genesis resumed after its last
    // stage has not cycled since, and its pair forces (which the ratio needs) are not in checkpoints
    rep.unbalanced_ratio = sim.unbalanced_ratio();
    if (ck.save) ck.save(st, sim);
  };
  if (ck.load && ck.load(st, sim)) {
    if (progress)
      std::fprintf(stderr, "genesis: resuming after stage %d (%d floater rounds done)\n", st.stage, st.round);
  } else {
    Rng rng(spec.seed);
    const std::int64_t n = spec.count > 0 ? spec.count
                                          : ball_count_for_porosity(spec.region.volume(), spec.porosity, spec.rmin, spec.rmax);
    rep.balls = n;
    b.resize(n);
    const double s0 = 0.5;  // start at half size: solid fraction (1 - n)/8
    place_without_overlap(b, spec, s0, rng);
    for (std::int64_t i = 0; i < n; ++i) b.density[i] = sim.contact.density;
    spatial_sort(b);
    std::fill(b.mu.begin(), b.mu.end(), 0.0);
    const std::vector<double> r_final = b.R;
    auto set_scale = [&](double s) {  // radius multiplier of thesis eq 4.2, applied to the final radii
      for (std::int64_t i = 0; i < n; ++i) b.set_radius(i, s * r_final[i], sim.contact.Ec, sim.contact.kn_ks);
    };
    double rmean = 0.0;
    for (double r : r_final) rmean += r / static_cast<double>(n);
    set_scale(s0);
    sim.neighbors.skin = 0.4 * rmean;
    sim.prepare();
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
      if (progress)
        std::fprintf(stderr, "genesis: growth stage %d/%d, %lld balls, unbalanced ratio %.2e\n", stage, spec.stages,
                     static_cast<long long>(n), sim.unbalanced_ratio());
      sim.prepare();
    }
    std::int64_t settled = 0;
    Every line(spec.progress_seconds);
    while (settled < spec.max_settle_steps) {
      for (int k = 0; k < 100; ++k) sim.cycle();
      settled += 100;
      const double u = sim.unbalanced_ratio();
      if (u < spec.tolerance) break;
      if (line.due())
        std::fprintf(stderr, "genesis: settling, step %lld of at most %lld, unbalanced ratio %.2e (%.2e wanted)\n",
                     static_cast<long long>(settled), static_cast<long long>(spec.max_settle_steps), u, spec.tolerance);
    }
    rep.porosity_packed = 1.0 - solid_volume(b) / spec.region.volume();
    if (progress)
      std::fprintf(stderr, "genesis: settled after %lld steps, porosity %.4f, unbalanced ratio %.2e, mean stress %.3g Pa\n",
                   static_cast<long long>(settled), rep.porosity_packed, sim.unbalanced_ratio(),
                   mean_contact_stress(sim, spec.region.volume()));
    st.stage = 1;
    save();
  }
  if (spec.sigma0 > 0.0) {
    // Steps 2 and 3; the stress is installed again whenever grown floaters raise it too far.
    if (st.stage < 2) {
      rep.stress_iterations = install_isotropic_stress(sim, spec, rep.mean_stress);
      st.floaters = spec.floater_contacts > 0 ? floaters(sim, spec.floater_contacts) : std::vector<Index>{};
      rep.floaters_initial = static_cast<std::int64_t>(st.floaters.size());
      st.stage = 2;
      save();
    }
    treat_floaters(sim, spec, st.floaters, false, rep, "floater round", st.round,
                   [&](int rounds, const std::vector<Index>& fl) {
                     st.stage = 3, st.round = rounds, st.floaters = fl;
                     save();
                   });
    // Floaters may have left the stress below sigma0: install it once more at the end.
    rep.stress_iterations += install_isotropic_stress(sim, spec, rep.mean_stress);
    rep.floaters_final = static_cast<std::int64_t>(floaters(sim, spec.floater_contacts).size());
  }
  rep.porosity = 1.0 - solid_volume(b) / spec.region.volume();
  if (const double u = sim.unbalanced_ratio(); !std::isnan(u)) rep.unbalanced_ratio = u;
  if (progress)
    std::fprintf(stderr, "genesis: %lld balls, porosity %.4f, mean stress %.4g Pa, %lld floaters\n",
                 static_cast<long long>(rep.balls), rep.porosity, rep.mean_stress, static_cast<long long>(rep.floaters_final));
  genesis.release();
  if (spec.reduction.on) reduce_porosity(sim, spec, rep);  // step 4, on the finished sample
  return rep;
}

}  // namespace bpm

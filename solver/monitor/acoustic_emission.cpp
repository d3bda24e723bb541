// SPDX-License-Identifier: MIT
#include "monitor/acoustic_emission.hpp"

#include "core/contact_point.hpp"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <functional>
#include <istream>
#include <limits>
#include <ostream>


namespace bpm {

double scalar_moment(const std::array<double, 6>& m) {
  const double diag = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
  const double off = m[3] * m[3] + m[4] * m[4] + m[5] * m[5];
  return std::sqrt(0.5 * (diag + 2.0 * off));
}

namespace {
/// Force ball p exerts on its neighbour through CSR entry `ent`, and the neighbour's id.
inline Vec3 force_by(const CycleState& sim, Index ent, Index& neighbour) {
  const Pair& pr = sim.pairs[ent >> 1];
  const Vec3& f = sim.pair_forces[ent >> 1];  // force on B of the pair
  if (ent & 1) {
    neighbour = pr.a;
    return -f;
  }
  neighbour = pr.b;
  return f;
}

inline double ball_kinetic(const CycleState& sim, Index i) {
  if (sim.balls.fixed[i]) return 0.0;
  return 0.5 * sim.balls.mass[i] * sim.balls.v[i].squaredNorm() + 0.5 * sim.balls.inertia[i] * sim.balls.w[i].squaredNorm();
}

/// Contact point of balls a and b, x_a + (R_a - U_n/2) n (symmetric in a, b); for a pair that has
/// separated (U_n < 0), the middle of the gap.
inline Vec3 contact_point(const CycleState& sim, Index a, Index b) {
  const Vec3 l = sim.balls.x[b] - sim.balls.x[a];
  const double d = l.norm();
  const double Un = sim.balls.R[a] + sim.balls.R[b] - d;
  return bpm::contact_point(sim.balls.x[a], sim.balls.R[a], Un, l / d);
}
}  // namespace

void AcousticEmission::add_ball(Active& e, const CycleState& sim, Index p) {
  if (owner_[p] == e.id) return;
  owner_[p] = e.id;
  e.balls.push_back(p);
  const auto& nl = sim.neighbors;
  const bool dyn = dynamic_damping();
  if (dyn) e.near.push_back(p), ++near_[p];
  for (Index k = nl.ball_start[p]; k < nl.ball_start[p + 1]; ++k) {
    Index q;
    const Vec3 f = force_by(sim, nl.ball_entry[k], q);
    if (f.squaredNorm() > 0.0) e.baseline.push_back({p, q, f});
    if (dyn) e.near.push_back(q), ++near_[q];
  }
}

void AcousticEmission::gather(Active& e, const CycleState& sim, const Crack& c) {
  // Breadth-first through the contact graph from the crack's balls, keeping balls within r_cap.
  const auto& nl = sim.neighbors;
  const double cap2 = sphere_cap * sphere_cap;
  std::vector<Index> queue;
  auto visit = [&](Index i) {
    if (gatherer_[i] == e.id || (sim.balls.x[i] - c.x).squaredNorm() > cap2) return;
    gatherer_[i] = e.id;
    const double k = ball_kinetic(sim, i);
    e.gathered.emplace_back(i, k);
    if (claim_of_[i] < 0) {  // the busy period's first event to gather it owns its rises
      claim_of_[i] = static_cast<std::int64_t>(claims_.size());
      e.claims.push_back(claims_.size());
      claims_.push_back({i, e.id, k});
    }
    queue.push_back(i);
  };
  visit(c.a), visit(c.b);
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (Index k = nl.ball_start[queue[h]]; k < nl.ball_start[queue[h] + 1]; ++k) {
      const Pair& pr = sim.pairs[nl.ball_entry[k] >> 1];
      visit(nl.ball_entry[k] & 1 ? pr.a : pr.b);
    }
}

double AcousticEmission::sphere_radius(const Active& e) const {
  return std::min(static_cast<double>(e.ev.cracks) * p_wave_speed * event_duration, sphere_cap);
}

double AcousticEmission::sphere_change(const Active& e, const CycleState& sim) const {
  const Vec3 xE = e.crack_sum / static_cast<double>(e.ev.cracks);
  const double rm = sphere_radius(e);
  double change = 0.0;
  for (const auto& [i, base] : e.gathered)
    if ((sim.balls.x[i] - xE).squaredNorm() <= rm * rm) change += ball_kinetic(sim, i) - base;
  return change;
}

std::array<double, 6> AcousticEmission::tensor_now(const Active& e, const CycleState& sim) const {
  // Eq 3.18 with dF = F(t) - F(t0), split into two sums that need no look-up of a contact's
  // baseline: the forces now on the source's outer contacts, minus the baseline forces, each at
  // its contact point now (a contact that has left the list has F(t) = 0: only its baseline term).
  // Contacts between two source balls cancel and are skipped in both. The sums run over fixed
  // blocks, in parallel for large events, and the blocks are added in order: the result does not
  // depend on the number of threads.
  constexpr std::size_t kBalls = 512, kBaselines = 4096;  // block sizes
  const Vec3 xE = e.crack_sum / static_cast<double>(e.ev.cracks);
  const auto& nl = sim.neighbors;
  const std::size_t nb = (e.balls.size() + kBalls - 1) / kBalls, nl_b = (e.baseline.size() + kBaselines - 1) / kBaselines;
  std::vector<Eigen::Matrix3d> part(nb + nl_b, Eigen::Matrix3d::Zero());
#pragma omp parallel for schedule(static) if (nb + nl_b > 2)
  for (std::size_t blk = 0; blk < nb + nl_b; ++blk) {
    Eigen::Matrix3d& M = part[blk];
    if (blk < nb) {
      for (std::size_t s = blk * kBalls; s < std::min(e.balls.size(), (blk + 1) * kBalls); ++s) {
        const Index p = e.balls[s];
        for (Index k = nl.ball_start[p]; k < nl.ball_start[p + 1]; ++k) {
          Index q;
          const Vec3 F = force_by(sim, nl.ball_entry[k], q);
          if (owner_[q] == e.id || F.squaredNorm() == 0.0) continue;
          M += F * (contact_point(sim, p, q) - xE).transpose();
        }
      }
    } else {
      const std::size_t b0 = (blk - nb) * kBaselines;
      for (std::size_t b = b0; b < std::min(e.baseline.size(), b0 + kBaselines); ++b) {
        const Baseline& bl = e.baseline[b];
        if (owner_[bl.neighbour] != e.id) M -= bl.force * (contact_point(sim, bl.ball, bl.neighbour) - xE).transpose();
      }
    }
  }
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& m : part) M += m;
  M = 0.5 * (M + M.transpose()).eval();
  return {M(0, 0), M(1, 1), M(2, 2), M(0, 1), M(0, 2), M(1, 2)};
}

void AcousticEmission::merge(Active& e, Active& o) {
  for (Index p : o.balls) owner_[p] = e.id, e.balls.push_back(p);
  e.baseline.insert(e.baseline.end(), o.baseline.begin(), o.baseline.end());
  e.crack_sum += o.crack_sum;
  e.ev.cracks += o.ev.cracks, e.ev.tension += o.ev.tension, e.ev.shear += o.ev.shear;
  if (o.ev.t_start < e.ev.t_start) e.ek_before = o.ek_before;  // the earlier event's baseline
  e.ev.t_start = std::min(e.ev.t_start, o.ev.t_start), e.ev.step_start = std::min(e.ev.step_start, o.ev.step_start);
  e.ev.kinetic_whole = std::max(e.ev.kinetic_whole, o.ev.kinetic_whole);
  e.ev.kinetic_per_crack += o.ev.kinetic_per_crack;
  e.windows.insert(e.windows.end(), o.windows.begin(), o.windows.end());
  e.ev.kinetic_sphere = std::max(e.ev.kinetic_sphere, o.ev.kinetic_sphere);
  for (const auto& g : o.gathered)
    if (gatherer_[g.first] != e.id) gatherer_[g.first] = e.id, e.gathered.push_back(g);
  e.near.insert(e.near.end(), o.near.begin(), o.near.end());
  if (scalar_moment(o.tensor) > scalar_moment(e.tensor)) e.tensor = o.tensor;
  e.ev.kinetic_once += o.ev.kinetic_once, e.ev.kinetic_sphere_once += o.ev.kinetic_sphere_once;
  for (std::size_t c : o.claims) claims_[c].id = e.id;
  e.claims.insert(e.claims.end(), o.claims.begin(), o.claims.end());
}

void AcousticEmission::redraw_source(Active& e, const CycleState& sim) const {
  const Vec3 xE = e.crack_sum / static_cast<double>(e.ev.cracks);
  double r = 0.0;
  for (Index p : e.balls) r = std::max(r, (sim.balls.x[p] - xE).norm() + sim.balls.R[p]);
  e.source_radius = r;
  e.duration = 2.0 * r / shear_wave_speed;  // twice a shear wave's travel to the edge (rupture at V_S / 2)
}

void AcousticEmission::credit_sphere(Active& e, const CycleState& sim) {
  const Vec3 xE = e.crack_sum / static_cast<double>(e.ev.cracks);
  const double rm = sphere_radius(e);
  double change = 0.0;  // over the balls the event owns in its sphere, against their kinetic energy when claimed
  for (std::size_t c : e.claims) {
    const Claim& cl = claims_[c];
    if ((sim.balls.x[cl.ball] - xE).squaredNorm() <= rm * rm) change += ball_kinetic(sim, cl.ball) - cl.base;
  }
  e.ev.kinetic_sphere_once = std::max(e.ev.kinetic_sphere_once, change);
}

void AcousticEmission::update_windows(Active& e, double t, double ek_now) const {
  // A window past t_c + T_ev (or every window, at t = +inf) adds its rise and is dropped.
  auto closed_now = [&](Active::CrackWindow& w) {
    if (t - w.t > event_duration) {
      e.ev.kinetic_per_crack += w.ek_max - w.ek_before;
      return true;
    }
    w.ek_max = std::max(w.ek_max, ek_now);
    return false;
  };
  e.windows.erase(std::remove_if(e.windows.begin(), e.windows.end(), closed_now), e.windows.end());
}

void AcousticEmission::close(Active& e) {
  update_windows(e, std::numeric_limits<double>::infinity(), 0.0);
  for (Index p : e.balls) owner_[p] = -1;
  for (const auto& g : e.gathered) gatherer_[g.first] = -1;
  for (Index p : e.near) --near_[p];
  e.ev.t_end = e.t_last;
  e.ev.location = e.crack_sum / static_cast<double>(e.ev.cracks);
  e.ev.tensor = e.tensor;
  e.ev.M0 = scalar_moment(e.tensor);
  e.ev.Mw = e.ev.M0 > 0.0 ? 2.0 / 3.0 * std::log10(e.ev.M0) - mw_constant : std::numeric_limits<double>::quiet_NaN();
  e.ev.kanamori = e.ev.M0 > 0.0 ? kanamori_energy(e.ev.Mw) : 0.0;
  closed.push_back(e.ev);
}

void AcousticEmission::after_cycle(const CycleState& sim, std::size_t first) {
  if (owner_.size() != sim.balls.size()) {  // first call, or after a restart
    owner_.assign(sim.balls.size(), -1);
    gatherer_.assign(p_wave_speed > 0.0 ? sim.balls.size() : 0, -1);
    claim_of_.assign(p_wave_speed > 0.0 ? sim.balls.size() : 0, -1);
    for (std::size_t c = 0; c < claims_.size(); ++c) claim_of_[claims_[c].ball] = static_cast<std::int64_t>(c);
    near_.assign(dynamic_damping() ? sim.balls.size() : 0, 0);
    for (const Active& e : active_) {
      for (Index p : e.balls) owner_[p] = e.id;
      for (const auto& g : e.gathered) gatherer_[g.first] = e.id;
      for (Index p : e.near) ++near_[p];
    }
  }
  if (active_.empty() && first == sim.cracks.size()) return;
  // Kinetic energy of the velocities at t - dt/2: the motion before this cycle's cracks act.
  const double ek_now = sim.kinetic_energy();
  if (active_.empty()) {  // this cycle's first crack begins a busy period
    period_max_ = ek_now;
    for (const Claim& c : claims_) claim_of_[c.ball] = -1;
    claims_.clear();
  } else if (ek_now > period_max_) {  // a new high of the busy period, made while these events were open
    double moment_sum = 0.0;
    for (const Active& e : active_) moment_sum += scalar_moment(e.tensor);
    const double rise = ek_now - period_max_;
    for (Active& e : active_)  // shared by M0 (equal shares while all are 0)
      e.ev.kinetic_once += rise * (moment_sum > 0.0 ? scalar_moment(e.tensor) / moment_sum : 1.0 / static_cast<double>(active_.size()));
    period_max_ = ek_now;
  }
  std::vector<std::size_t> joined;  // the active events a crack joins
  for (std::size_t c = first; c < sim.cracks.size(); ++c) {
    const Crack& cr = sim.cracks[c];
    joined.clear();
    for (std::size_t k = 0; k < active_.size(); ++k) {
      const Active& e = active_[k];
      const bool holds_ball = owner_[cr.a] == e.id || owner_[cr.b] == e.id;
      const bool in_source = clustering == Clustering::SourceArea &&
                             (cr.x - e.crack_sum / static_cast<double>(e.ev.cracks)).norm() <= e.source_radius;
      if (holds_ball || in_source) joined.push_back(k);
    }
    std::size_t k;
    if (joined.empty()) {  // a new event
      active_.emplace_back();
      Active& e = active_.back();
      e.id = next_id_++;
      e.ev.t_start = cr.time, e.ev.step_start = cr.step;
      e.ek_before = ek_now;
      e.duration = event_duration;
      k = active_.size() - 1;
    } else {  // the event of ball a (else the first) takes the others, erased from the last back
      const auto of_a = std::find_if(joined.begin(), joined.end(), [&](std::size_t j) { return active_[j].id == owner_[cr.a]; });
      if (of_a != joined.end()) std::iter_swap(joined.begin(), of_a);
      k = joined.front();
      std::sort(joined.begin() + 1, joined.end(), std::greater<>());
      for (auto o = joined.begin() + 1; o != joined.end(); ++o) {
        merge(active_[k], active_[*o]);
        active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(*o));
        if (*o < k) --k;
      }
    }
    Active& e = active_[k];
    add_ball(e, sim, cr.a);
    add_ball(e, sim, cr.b);
    if (p_wave_speed > 0.0) gather(e, sim, cr);
    e.crack_sum += cr.x;
    e.windows.push_back({cr.time, ek_now, ek_now});
    ++e.ev.cracks;
    (cr.mode == CrackMode::Tension ? e.ev.tension : e.ev.shear) += 1;
    e.t_last = cr.time;
    if (clustering == Clustering::SourceArea) redraw_source(e, sim);
  }
  for (Active& e : active_)  // the balls that joined this cycle merged into the sorted list: O(balls)
    if (e.balls_sorted < e.balls.size()) {
      const auto mid = e.balls.begin() + static_cast<std::ptrdiff_t>(e.balls_sorted);
      std::sort(mid, e.balls.end());
      std::inplace_merge(e.balls.begin(), mid, e.balls.end());
      e.balls_sorted = e.balls.size();
    }
  for (Active& e : active_) {
    const std::array<double, 6> m = tensor_now(e, sim);
    if (scalar_moment(m) > scalar_moment(e.tensor)) e.tensor = m;
    e.ev.kinetic_whole = std::max(e.ev.kinetic_whole, ek_now - e.ek_before);
    update_windows(e, sim.time, ek_now);
    if (p_wave_speed > 0.0) {
      e.ev.kinetic_sphere = std::max(e.ev.kinetic_sphere, sphere_change(e, sim));
      credit_sphere(e, sim);
    }
  }
  for (std::size_t k = 0; k < active_.size();) {
    Active& e = active_[k];
    if (sim.time - e.t_last > e.duration) {
      close(e);
      active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
}

void AcousticEmission::close_all() {
  for (Active& e : active_) close(e);
  active_.clear();
}

namespace {
template <class T>
void put(std::ostream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
/// Bytes of an event in checkpoints before state layout 4: the fields up to `kanamori`.
constexpr std::size_t kEventLayout3 = offsetof(AEEvent, kinetic_once);
static_assert(kEventLayout3 == 168, "AEEvent's fields before kinetic_once are the layout-3 checkpoint's");
template <class T>
void get(std::istream& i, T& v) {
  i.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!i) throw InputError("restart error: checkpoint is truncated (acoustic emission)");
}
}  // namespace

void AcousticEmission::save(std::ostream& o) const {
  put(o, on), put(o, event_duration), put(o, mw_constant), put(o, p_wave_speed), put(o, sphere_cap);
  put(o, event_damping), put(o, next_id_);
  put(o, static_cast<std::uint64_t>(active_.size()));
  for (const Active& e : active_) {
    put(o, e.id), put(o, e.ev), put(o, e.t_last), put(o, e.crack_sum), put(o, e.tensor);
    put(o, static_cast<std::uint64_t>(e.balls.size()));
    for (Index b : e.balls) put(o, b);
    put(o, static_cast<std::uint64_t>(e.baseline.size()));
    for (const Baseline& b : e.baseline) put(o, b);
    put(o, e.ek_before);
    put(o, static_cast<std::uint64_t>(e.gathered.size()));
    for (const auto& g : e.gathered) put(o, g.first), put(o, g.second);
    put(o, static_cast<std::uint64_t>(e.near.size()));
    for (Index b : e.near) put(o, b);
    put(o, static_cast<std::uint64_t>(e.windows.size()));
    for (const auto& w : e.windows) put(o, w);
  }
}

void AcousticEmission::save_layout4(std::ostream& o) const {
  put(o, clustering), put(o, shear_wave_speed), put(o, period_max_);
  put(o, static_cast<std::uint64_t>(claims_.size()));
  for (const Claim& c : claims_) put(o, c);
  for (const Active& e : active_) {
    put(o, e.duration), put(o, e.source_radius);
    put(o, static_cast<std::uint64_t>(e.claims.size()));
    for (std::size_t c : e.claims) put(o, static_cast<std::uint64_t>(c));
  }
}

void AcousticEmission::load_layout4(std::istream& i) {
  auto corrupt = [] { throw InputError("restart error: checkpoint file is corrupt (acoustic emission)"); };
  get(i, clustering), get(i, shear_wave_speed), get(i, period_max_);
  if (clustering != Clustering::SharedBall && clustering != Clustering::SourceArea) corrupt();
  std::uint64_t n;
  get(i, n);
  if (n > (1ULL << 32)) corrupt();
  claims_.resize(n);
  for (Claim& c : claims_) get(i, c);
  for (Active& e : active_) {
    get(i, e.duration), get(i, e.source_radius);
    get(i, n);
    if (n > claims_.size()) corrupt();
    e.claims.resize(n);
    for (std::size_t& c : e.claims) {
      std::uint64_t k;
      get(i, k);
      if (k >= claims_.size()) corrupt();
      c = k;
    }
  }
}

void AcousticEmission::load(std::istream& i, int layout) {
  get(i, on), get(i, event_duration), get(i, mw_constant), get(i, p_wave_speed), get(i, sphere_cap);
  get(i, event_damping), get(i, next_id_);
  std::uint64_t n;
  get(i, n);
  active_.assign(n, Active{});
  owner_.clear();  // rebuilt from the events at the next cycle
  for (Active& e : active_) {
    get(i, e.id);
    if (layout >= 4) {
      get(i, e.ev);
    } else {  // an event of the layout before the credited-once estimates: their fields start at 0
      i.read(reinterpret_cast<char*>(&e.ev), kEventLayout3);
      if (!i) throw InputError("restart error: checkpoint is truncated (acoustic emission)");
    }
    get(i, e.t_last), get(i, e.crack_sum), get(i, e.tensor);
    std::uint64_t m;
    get(i, m);
    e.balls.resize(m);
    for (Index& b : e.balls) get(i, b);
    e.balls_sorted = e.balls.size();
    get(i, m);
    e.baseline.resize(m);
    for (Baseline& b : e.baseline) get(i, b);
    get(i, e.ek_before);
    get(i, m);
    e.gathered.resize(m);
    for (auto& g : e.gathered) get(i, g.first), get(i, g.second);
    get(i, m);
    e.near.resize(m);
    for (Index& b : e.near) get(i, b);
    get(i, m);
    e.windows.resize(m);
    for (auto& w : e.windows) get(i, w);
    e.duration = event_duration;  // the shared-ball rule's, which older checkpoints knew alone
  }
  // Before layout 4 (which restores them): no claims, and the busy period's highest kinetic energy as
  // the open events saw it (their rises credited before the checkpoint are not known).
  claims_.clear();
  period_max_ = 0.0;
  for (const Active& e : active_) period_max_ = std::max(period_max_, e.ek_before + e.ev.kinetic_whole);
  closed.clear();
}

}  // namespace bpm

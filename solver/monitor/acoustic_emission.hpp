// SPDX-License-Identifier: MIT
// Acoustic emission: broken bonds clustered into events with Hazzard & Young (2004) moment
// tensors (physics.md 13-14; thesis 3.2.4, 5.1.3). Switched on per scene.
//  - Clustering, one of two rules (physics.md 13.2):
//    shared ball: T_ev = 4 r_mean / V_S (thesis eq 3.17), a rupture crossing one mean ball diameter
//    at half the shear-wave speed; a crack joins every active event (t - t_last <= T_ev) that holds
//    one of its two balls and restarts its clock; several such events merge; otherwise it opens a
//    new event.
//    source area (Hazzard & Young, thesis 5.1.3): an event's source area is the sphere about its
//    centroid that encloses all its source balls, radius r_S; a crack whose contact point lies in
//    it (or that shares a ball with it) joins, the sphere is redrawn, the clock restarts, and the
//    event lasts T = 2 r_S / V_S, twice a shear wave's travel to the sphere's edge (a single crack
//    of two balls of radius R: r_S = 2R, T = 4R/V_S, eq 3.17); a crack in several merges them.
//  - When a ball joins an event, the force it exerts on each neighbour is stored as a baseline;
//    every step, M_ij = sum over the source balls' contacts of dF_i (x^c_j - x_E,j) (eq 3.18),
//    dF = force now - baseline, x_E the centroid of the event's cracks. Contacts between two
//    source balls cancel and are skipped. The event keeps the tensor of largest scalar moment.
//  - Kinetic-energy estimates of the radiated energy (physics.md 13.4; thesis 5.1.4, 5.2.3):
//    whole sample, E_K = max over the event's life of E_k(t) - E_k just before its first crack;
//    and, for comparison, the thesis' per-breakage sum (physics.md 13.4a), over the event's cracks
//    of max over [t_c, t_c + T_ev] of E_k(t) - E_k just before the crack (overlapping windows
//    count the same motion more than once);
//    measurement sphere, the same change summed over the balls within r_m = min(N_cracks V_P T_ev,
//    r_cap) of the event's centroid, each ball against its kinetic energy when it was first
//    gathered (balls within r_cap of a crack, found through the contact graph, at that crack).
//    These three are kept for comparison: concurrent events each see the same rise. Credited once
//    (physics.md 13.4): over a busy period (while any event is open), each rise of the whole
//    sample's E_k above its highest value since the period began goes to the open events in
//    proportion to their M0 (equal shares while all are 0); and each ball of a measurement sphere
//    belongs to the first event that gathers it in the period, whose sphere estimate runs over its
//    own balls alone (the largest change of their kinetic energy, in the sphere, since claimed).
//    The whole-sample share never counts a joule twice; the sphere's never counts a ball twice.
//  - Kanamori radiated energy log10 E_s = 1.5 M_w + 4.8 [J] (physics.md 14.5).
//  - Dynamic damping (Hazzard et al. 2000; thesis 5.1.3): optionally, the source balls of active
//    events and their neighbours are damped with their own, lower coefficient.
//  - Work per step touches only the balls and contacts of active events.
#pragma once
#include <array>
#include <cmath>
#include <functional>
#include <iosfwd>
#include <vector>

#include "core/balls.hpp"
#include "core/crack.hpp"
#include "core/types.hpp"
#include "detect/neighbor_list.hpp"

namespace bpm {

/// What the monitor reads of the simulation after a cycle (Simulation::cycle makes it).
struct CycleState {
  const Balls& balls;
  const std::vector<Pair>& pairs;
  const std::vector<Vec3>& pair_forces;    ///< force on B of each pair from this cycle [N]
  const NeighborList& neighbors;           ///< its per-ball index of pairs
  const std::vector<Crack>& cracks;        ///< cracks of this run segment
  double time;
  std::function<double()> kinetic_energy;  ///< of the velocities at t - dt/2 [J], asked at most once
};

/// A closed event of the catalogue.
struct AEEvent {
  double t_start = 0.0, t_end = 0.0;
  std::int64_t step_start = 0;
  Vec3 location = Vec3::Zero();
  std::array<double, 6> tensor{};  ///< M_xx, M_yy, M_zz, M_xy, M_xz, M_yz [N m]
  double M0 = 0.0, Mw = 0.0;       ///< scalar moment sqrt(sum M_ij^2 / 2) [N m]; 2/3 log10 M0 - C
  std::int64_t cracks = 0, tension = 0, shear = 0;
  double kinetic_whole = 0.0;      ///< whole-sample kinetic-energy estimate [J]
  double kinetic_per_crack = 0.0;  ///< the same, summed per breakage as the thesis did [J]
  double kinetic_sphere = 0.0;     ///< measurement-sphere estimate [J] (0 when the sphere is off)
  double kanamori = 0.0;           ///< Kanamori radiated energy from M_w [J]
  // (the fields above are the layout of checkpoints before state layout 4)
  double kinetic_once = 0.0;         ///< whole-sample rise credited once [J]
  double kinetic_sphere_once = 0.0;  ///< measurement-sphere rises credited once [J] (0 when the sphere is off)
};

/// Kanamori (1977) radiated energy, log10 E_s = 1.5 M_w + 4.8 with E_s in joules (physics.md 14.5).
inline double kanamori_energy(double Mw) { return std::pow(10.0, 1.5 * Mw + 4.8); }

/// Scalar moment of a symmetric tensor, M0 = sqrt(sum_ij M_ij^2 / 2) (Silver & Jordan 1982).
double scalar_moment(const std::array<double, 6>& m);

class AcousticEmission {
 public:
  enum class Clustering : std::uint8_t { SharedBall, SourceArea };
  bool on = false;
  Clustering clustering = Clustering::SharedBall;
  double shear_wave_speed = 0.0;  ///< V_S [m/s] (the source-area rule's durations)
  double event_duration = 0.0;  ///< T_ev of eq 3.17 [s]: the shared-ball rule's, and each crack's window
  double mw_constant = 6.0;     ///< C of M_w = 2/3 log10 M0 - C (physics.md 14.3)
  double p_wave_speed = 0.0;    ///< V_P [m/s]; 0: no measurement-sphere estimate
  double sphere_cap = 0.0;      ///< r_cap of the measurement sphere [m]
  double event_damping = -1.0;  ///< dynamic damping: alpha near active events; < 0: off

  /// Take the cracks the last cycle logged (sim.cracks from index `first`) and update every
  /// active event's tensor; close events whose window has passed.
  void after_cycle(const CycleState& sim, std::size_t first);
  /// Close all active events (end of run).
  void close_all();

  std::vector<AEEvent> closed;   ///< events closed and not yet written
  std::size_t active_count() const { return active_.size(); }
  /// Dynamic damping: true if ball i is a source ball of an active event or touches one.
  bool near_event(Index i) const { return !near_.empty() && near_[i] > 0; }
  bool dynamic_damping() const { return event_damping >= 0.0; }

  void save(std::ostream& o) const;
  /// `layout`: the checkpoint's state layout (its events lack the credited-once estimates before 4).
  void load(std::istream& i, int layout);
  /// What state layout 4 added, after save() and load(): the clustering rule, each open event's
  /// source radius and duration, the busy period's highest kinetic energy and its claimed balls.
  void save_layout4(std::ostream& o) const;
  void load_layout4(std::istream& i);

 private:
  struct Baseline {
    Index ball, neighbour;
    Vec3 force;  ///< force `ball` exerted on `neighbour` when `ball` joined
  };
  struct Active {
    int id = 0;                      ///< label of its balls in owner_
    AEEvent ev;
    double t_last = 0.0;
    double duration = 0.0;           ///< how long after t_last it stays open [s]
    double source_radius = 0.0;      ///< r_S (source-area rule) [m]
    std::vector<Index> balls;        ///< source balls, in ascending order after each cycle (memory locality)
    std::size_t balls_sorted = 0;    ///< length of the sorted prefix of `balls`
    std::vector<Baseline> baseline;  ///< one entry per (source ball, neighbour)
    Vec3 crack_sum = Vec3::Zero();   ///< sum of crack positions (centroid = sum / cracks)
    std::array<double, 6> tensor{};  ///< tensor of the largest M0 so far
    double ek_before = 0.0;          ///< whole-sample kinetic energy just before the first crack [J]
    struct CrackWindow {
      double t, ek_before, ek_max;
    };
    std::vector<CrackWindow> windows;  ///< per-breakage estimate: the cracks whose window is open
    std::vector<std::pair<Index, double>> gathered;  ///< sphere: balls and their baseline kinetic energy
    std::vector<Index> near;         ///< dynamic damping: source balls and neighbours (with repeats)
    std::vector<std::size_t> claims; ///< its entries of claims_ (sphere credited once)
  };
  /// A ball of a measurement sphere in the busy period: the event it belongs to, and its kinetic
  /// energy when that event gathered it.
  struct Claim {
    Index ball;
    int id;
    double base;
  };
  std::vector<Active> active_;
  std::vector<int> owner_;     ///< per ball: id of the active event holding it, -1 if none
  std::vector<int> gatherer_;  ///< per ball: id of the active event that gathered it for its sphere
  std::vector<std::uint16_t> near_;  ///< per ball: number of `near` entries of active events
  int next_id_ = 0;
  double period_max_ = 0.0;          ///< highest whole-sample E_k since the busy period began [J]
  std::vector<Claim> claims_;        ///< the busy period's claimed balls
  std::vector<std::int64_t> claim_of_;  ///< per ball: its entry of claims_, -1 if none (rebuilt)

  void add_ball(Active& e, const CycleState& sim, Index p);
  /// Move event `o` into event `e` (a crack that joins both).
  void merge(Active& e, Active& o);
  /// Source-area rule: r_S about the centroid now, and the duration 2 r_S / V_S.
  void redraw_source(Active& e, const CycleState& sim) const;
  void gather(Active& e, const CycleState& sim, const Crack& c);
  double sphere_change(const Active& e, const CycleState& sim) const;
  double sphere_radius(const Active& e) const;  ///< r_m = min(N_cracks V_P T_ev, r_cap)
  std::array<double, 6> tensor_now(const Active& e, const CycleState& sim) const;
  void close(Active& e);
  void update_windows(Active& e, double t, double ek_now) const;
  /// Sphere credited once: the change over the balls `e` owns in its sphere.
  void credit_sphere(Active& e, const CycleState& sim);
};

}  // namespace bpm

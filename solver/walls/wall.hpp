// SPDX-License-Identifier: MIT
// Rigid frictionless walls: planes (infinite, disc or rectangle) and a cylinder acting from
// inside (a confining cell, or moved along its velocity a curved jaw, as the ISRM Brazilian test's).
// Normal force only, series stiffness of wall and ball (thesis eqs 3.7-3.8).
// Motion is velocity-controlled, ramped linearly, or set by a stress servo (physics.md 7.1).
#pragma once
#include <algorithm>
#include <limits>
#include <string>

#include "core/types.hpp"

namespace bpm {

enum class WallShape : std::uint8_t { Plane, Disc, Rectangle, Cylinder };

struct Servo {
  bool on = false;
  double target = 0.0;  ///< target stress, compression positive [Pa]
  double alpha = 0.5;   ///< stability factor alpha_s in G = alpha_s A / (k N_c dt) [-]
  double vmax = 0.0;    ///< speed limit [m/s]
  std::int64_t steps = 0;  ///< servo only for the first `steps` steps, then the prescribed motion (0: always)
};

/// Platens that slow down while the sample fails abruptly (thesis 7.2): every `window` steps the cracks
/// of that window are counted; at `cracks` or more the prescribed speed falls to `factor` of itself, else
/// it recovers by window/recover of full speed (linearly over `recover` steps).
struct Slowdown {
  bool on = false;
  std::int64_t cracks = 0, window = 0, recover = 0;
  double factor = 1.0;
  double now = 1.0;         ///< state: the speed factor of this step
  std::int64_t mark = 0;    ///< state: cracks logged when the window began
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::Plane;
  Vec3 point = Vec3::Zero();   ///< a point of the plane / of the cylinder axis [m]
  Vec3 normal = Vec3::UnitZ(); ///< plane: unit normal toward the balls; cylinder: axis direction
  Vec3 u_axis = Vec3::UnitX(); ///< rectangle: first in-plane axis
  double radius = 0.0;         ///< cylinder or disc radius [m]
  double half_u = 0.0, half_v = 0.0;  ///< rectangle half extents [m]
  double kn = 0.0;             ///< wall normal stiffness [N/m]; 0: equal to each ball's k_n

  // Prescribed motion: the velocity is ramped from 0 to its final value over ramp_steps.
  Vec3 velocity = Vec3::Zero();  ///< final translational velocity [m/s]
  double radial_velocity = 0.0;  ///< cylinder: final rate of change of radius [m/s]
  std::int64_t ramp_steps = 0;
  std::int64_t ramp_start = 0;   ///< step at which the ramp begins
  Servo servo;
  Slowdown slow;
  double area = 0.0;             ///< loaded area for stress [m^2]; 0: a plane's from a named cylinder, a cylinder's lateral area
  std::string area_from;         ///< plane: cylinder whose cross-section is the loaded area
  std::string overlap_from;      ///< plane: the loaded area shrinks by overlap_width x this wall's displacement
  double overlap_width = 0.0;    ///< (two slabs sheared past each other: the joint's contact area) [m]
  double height = 0.0;           ///< cylinder: loaded height [m]; 0: distance between height_from walls
  std::string height_from[2];

  // State, updated every step.
  Vec3 v_now = Vec3::Zero();     ///< velocity of this step [m/s]
  double vr_now = 0.0;           ///< cylinder radial velocity of this step [m/s]
  Vec3 displacement = Vec3::Zero();
  double radius0 = 0.0;          ///< cylinder radius at the start of the run [m]
  Vec3 force = Vec3::Zero();     ///< resultant force exerted by the balls on the wall [N]
  double normal_force = 0.0;     ///< sum of normal contact forces [N]
  double k_sum = 0.0;            ///< sum of contact stiffnesses [N/m]
  std::int64_t n_contacts = 0;
  double stress = 0.0;           ///< normal_force / loaded area [Pa]
  Vec3 force_prev = Vec3::Zero();  ///< force and normal force of the previous cycle (energy ledger)
  double normal_force_prev = 0.0;

  /// Contact of a ball (centre x, radius R) with this wall: overlap and unit normal pointing
  /// from the wall toward the ball centre. Returns false when there is no contact.
  /// An infinite plane is a half-space: it acts on a ball whose centre is in front of it or at most R
  /// behind it. A disc or rectangle is a thin plate: a ball touches the point of the plate nearest its
  /// centre, on either face (n the wall's normal in front, its opposite behind) or on the rim (n from
  /// the rim point to the centre). The overlap R minus the distance to the plate has no jump anywhere,
  /// so a ball that comes round or across an edge meets a contact that grows from zero. (A face acting
  /// on the centres its outline covers, and only in front, gave a ball that rose past a shear-box
  /// panel's lower edge an overlap of up to R at once: a one-row spike of the panel force.)
  bool touch(const Vec3& x, double R, double& Un, Vec3& n) const {
    if (shape == WallShape::Cylinder) {
      const Vec3 rel = x - point;
      const Vec3 radial = rel - rel.dot(normal) * normal;
      const double rho = radial.norm();
      Un = R + rho - radius;
      if (Un <= 0.0 || rho == 0.0) return false;
      n = -radial / rho;
      return true;
    }
    const Vec3 rel = x - point;
    const double dist = rel.dot(normal);
    Un = R - dist;
    if (Un <= 0.0 || dist <= -R) return false;
    if (shape == WallShape::Plane) {
      n = normal;
      return true;
    }
    if (covers(rel, dist)) {
      if (dist > 0.0) {
        n = normal;
      } else {  // the plate's back face
        Un = R + dist;
        n = -normal;
      }
      return true;
    }
    const Vec3 d = rel - rim_point(rel, dist);  // from the nearest rim point to the centre
    const double len = d.norm();
    Un = R - len;
    if (!(Un > 0.0)) return false;
    n = d / len;
    return true;
  }

  /// Whether a plane, disc or rectangle covers the point at `rel` from its point, `dist` along its normal.
  bool covers(const Vec3& rel, double dist) const {
    if (shape == WallShape::Disc) return (rel - dist * normal).squaredNorm() <= radius * radius;
    if (shape == WallShape::Rectangle)
      return std::abs(rel.dot(u_axis)) <= half_u && std::abs(rel.dot(normal.cross(u_axis))) <= half_v;
    return true;
  }

  /// The point of a disc's or rectangle's rim nearest to a point at `rel` from its point, `dist` along its
  /// normal, that the face does not cover (relative to the wall's point).
  Vec3 rim_point(const Vec3& rel, double dist) const {
    const Vec3 in_plane = rel - dist * normal;
    if (shape == WallShape::Disc) return in_plane * (radius / in_plane.norm());
    const Vec3 v_axis = normal.cross(u_axis);
    return std::clamp(rel.dot(u_axis), -half_u, half_u) * u_axis + std::clamp(rel.dot(v_axis), -half_v, half_v) * v_axis;
  }

  /// How far a ball centre x lies on the far side of this wall [m] (> 0: behind it; a cylinder's far
  /// side is outside it); -infinity where a disc or rectangle does not cover x.
  double behind(const Vec3& x) const {
    const Vec3 rel = x - point;
    if (shape == WallShape::Cylinder) return (rel - rel.dot(normal) * normal).norm() - radius;
    const double dist = rel.dot(normal);
    return covers(rel, dist) ? -dist : -std::numeric_limits<double>::infinity();
  }

  /// Ramp factor of the prescribed velocity at a step.
  double ramp(std::int64_t step) const {
    if (step < ramp_start) return 0.0;
    if (ramp_steps <= 0 || step - ramp_start >= ramp_steps) return 1.0;
    return static_cast<double>(step - ramp_start) / static_cast<double>(ramp_steps);
  }
};

}  // namespace bpm

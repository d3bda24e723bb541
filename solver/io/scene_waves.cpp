// SPDX-License-Identifier: MIT
#include "io/scene_waves.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/text.hpp"

namespace bpm {

namespace {

std::string vec_text(const Vec3& v) {
  return "[" + number_text(v.x()) + ", " + number_text(v.y()) + ", " + number_text(v.z()) + "]";
}

/// The receivers an entry makes: their names and requested positions (NaN for a ball given by id).
std::vector<std::pair<std::string, Vec3>> receiver_points(const ReceiverSpec& r) {
  using Kind = ReceiverSpec::Kind;
  std::vector<std::pair<std::string, Vec3>> out;
  if (r.kind == Kind::Ball || r.kind == Kind::Position) {
    out.push_back({r.name, r.kind == Kind::Ball ? Vec3::Constant(std::nan("")) : r.position});
    return out;
  }
  const std::int64_t n = r.counts[0] * r.counts[1] * r.counts[2];
  const std::size_t digits = std::max<std::size_t>(3, std::to_string(n - 1).size());
  auto name = [&](std::int64_t k) {
    const std::string id = std::to_string(k);
    return r.name + "_" + std::string(digits - id.size(), '0') + id;
  };
  auto frac = [](std::int64_t k, std::int64_t count) { return count > 1 ? static_cast<double>(k) / static_cast<double>(count - 1) : 0.5; };
  if (r.kind == Kind::Line) {
    for (std::int64_t k = 0; k < n; ++k) out.push_back({name(k), r.from + (r.to - r.from) * (n > 1 ? frac(k, n) : 0.0)});
  } else if (r.kind == Kind::Ring) {
    // counter-clockwise about the axis from `start`, as thesis Fig 7.6b
    const Vec3 e1 = (r.start - r.start.dot(r.axis) * r.axis).normalized(), e2 = r.axis.cross(e1);
    for (std::int64_t k = 0; k < n; ++k) {
      const double phi = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
      out.push_back({name(k), r.centre + r.radius * (std::cos(phi) * e1 + std::sin(phi) * e2)});
    }
  } else {
    std::int64_t k = 0;
    for (std::int64_t i = 0; i < r.counts[0]; ++i)
      for (std::int64_t j = 0; j < r.counts[1]; ++j)
        for (std::int64_t l = 0; l < r.counts[2]; ++l) {
          const Vec3 f(frac(i, r.counts[0]), frac(j, r.counts[1]), frac(l, r.counts[2]));
          out.push_back({name(k++), r.lo + (r.hi - r.lo).cwiseProduct(f)});
        }
  }
  return out;
}

void read_receivers(SceneTable& root, Scene& s) {
  using Kind = ReceiverSpec::Kind;
  std::set<std::string> names;
  const std::vector<SceneTable> entries = root.tables("receivers");
  std::size_t k = 0;
  for (SceneTable t : entries) {
    ReceiverSpec r;
    r.name = t.string("name", {});
    check_name(t, "name", r.name);
    int given = 0;
    for (const char* key : {"ball", "position", "line", "ring", "grid"}) given += t.has(key) ? 1 : 0;
    if (given != 1)
      t.fail("position", given == 0 ? "is missing: give one of ball, position, line, ring, grid"
                                    : "is one of several placements: give only one of ball, position, line, ring, grid");
    if (t.has("ball")) {
      r.kind = Kind::Ball;
      r.ball = t.integer("ball", 0, kMaxBalls - 1);
    } else if (t.has("position")) {
      r.kind = Kind::Position;
      r.position = t.vec3("position", "m");
    } else if (t.has("line")) {
      r.kind = Kind::Line;
      SceneTable a = t.table("line");
      r.from = a.vec3("from", "m");
      r.to = a.vec3("to", "m");
      r.counts[0] = a.integer("count", 1, 100000);
      a.finish();
    } else if (t.has("ring")) {
      r.kind = Kind::Ring;
      SceneTable a = t.table("ring");
      r.centre = a.vec3("centre", "m");
      r.axis = direction(a, "axis", Vec3::UnitZ());
      r.start = direction(a, "start", std::abs(r.axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY(), "x, or y for an axis near x");
      if (r.start.cross(r.axis).norm() < 1e-6) a.fail("start", "= " + vec_text(r.start) + " is along the axis: it must point away from it");
      r.radius = a.number("radius", Range::positive("m"));
      r.counts[0] = a.integer("count", 1, 100000);
      a.finish();
    } else {
      r.kind = Kind::Grid;
      SceneTable a = t.table("grid");
      r.lo = a.vec3("lo", "m");
      r.hi = a.vec3("hi", "m");
      const std::vector<std::int64_t> c = a.integers("count", 1, 1000);
      if (c.size() != 3) a.fail("count", "must be 3 integers [nx, ny, nz], each 1 to 1000");
      r.counts = {c[0], c[1], c[2]};
      a.finish();
    }
    r.displacement = t.boolean("displacement", false);
    t.finish();
    for (const auto& [name, x] : receiver_points(r))
      if (!names.insert(name).second)
        root.fail("receivers", "[" + std::to_string(k) + "] makes receiver " + quote(name) +
                                   ", a name another receiver has: receiver names must be unique");
    s.receivers.push_back(r);
    ++k;
  }
  if (!s.receivers.empty() && !s.timestep.fixed)
    throw InputError("scene error: [[receivers]] need timestep.mode = \"fixed\" (with timestep.value): a receiver records "
                     "every output.receiver_interval steps, and only a fixed time step makes that a uniform time base");
}

bool known_group(const Scene& s, const std::vector<std::string>& groups, const std::string& g) {
  return std::find(groups.begin(), groups.end(), g) != groups.end() ||
         std::any_of(s.groups.begin(), s.groups.end(), [&](const GroupSpec& gs) { return gs.name == g; });
}

void read_sources(SceneTable& root, Scene& s, const std::vector<std::string>& groups) {
  std::set<std::string> names;
  for (SceneTable t : root.tables("sources")) {
    SourceSpec src;
    WaveSource& w = src.pulse;
    w.name = t.string("name", {});
    check_name(t, "name", w.name);
    if (!names.insert(w.name).second) t.fail("name", "= " + quote(w.name) + " is the name of another source: source names must be unique");
    int given = 0;
    for (const char* key : {"ball", "position", "group"}) given += t.has(key) ? 1 : 0;
    if (given != 1) t.fail("ball", given == 0 ? "is missing: give one of ball, position, group" : "is one of several: give only one of ball, position, group");
    if (t.has("ball")) src.ball = t.integer("ball", 0, kMaxBalls - 1);
    if (t.has("position")) src.by_position = true, src.position = t.vec3("position", "m");
    if (t.has("group")) {
      src.group = t.string("group", {});
      if (!known_group(s, groups, src.group)) t.fail("group", "= " + quote(src.group) + " is not a group of this scene");
    }
    w.wavelet = t.string("wavelet", {"sine", "ricker"}) == "sine" ? WaveSource::Wavelet::Sine : WaveSource::Wavelet::Ricker;
    w.frequency = t.number("frequency", Range::positive("Hz"));
    w.amplitude = t.number("amplitude", Range::non_negative("m/s"));  // 0: the balls held still (a reference run)
    w.direction = direction(t, "direction", Vec3::UnitZ());
    if (w.wavelet == WaveSource::Wavelet::Sine) {
      w.delay = t.number("delay", Range::non_negative("s"), 0.0);
    } else {  // the wavelet must start from rest: |v(0)| < 1e-8 A needs t0 >= 1.5/f
      w.delay = t.number("delay", Range::positive("s"), 1.5 / w.frequency, "1.5 / frequency");
      if (w.delay * w.frequency < 1.5 - 1e-12)
        t.fail("delay", "= " + number_text(w.delay) + " s is too short for a Ricker wavelet of frequency " + number_text(w.frequency) +
                            " Hz: allowed >= 1.5/frequency = " + number_text(1.5 / w.frequency) + " s (the pulse must start from rest)");
    }
    t.finish();
    s.sources.push_back(src);
  }
}

void read_quiet(SceneTable& root, Scene& s, const std::vector<std::string>& groups) {
  for (SceneTable t : root.tables("quiet_boundaries")) {
    QuietSpec q;
    if (t.has("group") == t.has("shape"))
      t.fail("group", t.has("group") ? "is not allowed with shape: give a group (with normal and area) or a shape (with faces and thickness)"
                                     : "is missing: give a group (with normal and area) or a shape (with faces and thickness)");
    if (t.has("group")) {
      q.group = t.string("group", {});
      if (!known_group(s, groups, q.group)) t.fail("group", "= " + quote(q.group) + " is not a group of this scene");
      t.require("normal", "give the boundary's outward normal [x, y, z]");
      q.normal = direction(t, "normal");
      q.area = t.number("area", Range::positive("m^2"));
    } else {
      q.shape = t.string("shape", {"box", "cylinder"});
      const std::vector<std::string> allowed = q.shape == "box" ? std::vector<std::string>{"x-", "x+", "y-", "y+", "z-", "z+"}
                                                                : std::vector<std::string>{"side", "bottom", "top"};
      q.faces = t.strings("faces");
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + quote(a);
      if (q.faces.empty()) t.fail("faces", "is missing or empty: give faces of the " + q.shape + " (" + list + ")");
      for (const auto& f : q.faces)
        if (std::find(allowed.begin(), allowed.end(), f) == allowed.end())
          t.fail("faces", "holds " + quote(f) + ", not a face of a " + q.shape + ": allowed " + list);
      q.thickness = t.number("thickness", Range::positive("m"));
    }
    q.density = t.number("density", Range::positive("kg/m^3"));
    q.vp = t.number("p_wave_speed", Range::positive("m/s"));
    q.vs = t.number("s_wave_speed", Range::positive("m/s"));
    t.finish();
    s.quiet.push_back(q);
  }
}

/// Index of the ball centre nearest x, and its distance.
std::pair<Index, double> nearest_ball(const Balls& b, const Vec3& x) {
  Index best = 0;
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double e = (b.x[i] - x).squaredNorm();
    if (e < d2) d2 = e, best = static_cast<Index>(i);
  }
  return {best, std::sqrt(d2)};
}

/// The ball a receiver or source names, by id or as the nearest to a position; a position farther than
/// two of the largest radii from every ball centre lies outside the sample.
Index place(const Balls& b, const std::string& key, std::int64_t id, const Vec3& x, double r_max) {
  if (b.size() == 0) throw InputError("scene error: " + key + " needs balls, and the scene has none");
  if (id >= 0) {
    if (id >= static_cast<std::int64_t>(b.size()))
      throw InputError("scene error: " + key + ".ball = " + std::to_string(id) + " is out of range: allowed 0 to " +
                       std::to_string(b.size() - 1) + " (the scene's balls)");
    return static_cast<Index>(id);
  }
  const auto [i, d] = nearest_ball(b, x);
  if (d > 2.0 * r_max)
    throw InputError("scene error: " + key + " = " + vec_text(x) + " m is outside the sample: the nearest ball centre is " +
                     number_text(d) + " m away (allowed: within 2 x the largest radius, " + number_text(2.0 * r_max) + " m)");
  return i;
}

void build_receivers(const Scene& scene, Simulation& sim, double r_max) {
  sim.receivers = Receivers{};
  sim.receivers.interval = scene.output.receiver_interval;
  for (std::size_t k = 0; k < scene.receivers.size(); ++k) {
    const ReceiverSpec& r = scene.receivers[k];
    for (const auto& [name, x] : receiver_points(r)) {
      Receiver rc;
      rc.name = name, rc.array = r.name, rc.requested = x, rc.displacement = r.displacement;
      rc.ball = place(sim.balls, "receivers[" + std::to_string(k) + "]" + (r.kind == ReceiverSpec::Kind::Ball ? "" : " " + name),
                      r.kind == ReceiverSpec::Kind::Ball ? r.ball : -1, x, r_max);
      rc.x0 = sim.balls.x[rc.ball];
      sim.receivers.list.push_back(rc);
    }
  }
}

void build_sources(const Scene& scene, Simulation& sim, double r_max) {
  sim.sources.clear();
  Balls& b = sim.balls;
  for (std::size_t k = 0; k < scene.sources.size(); ++k) {
    const SourceSpec& src = scene.sources[k];
    const std::string key = "sources[" + std::to_string(k) + "]";
    WaveSource w = src.pulse;
    if (!src.group.empty()) {
      const std::uint32_t bit = sim.group_bit(src.group);
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b.groups[i] & bit) w.balls.push_back(static_cast<Index>(i));
      if (w.balls.empty()) throw InputError("scene error: " + key + ".group = " + quote(src.group) + " holds no balls");
    } else {
      w.balls.push_back(place(b, key + (src.by_position ? ".position" : ""), src.ball, src.position, r_max));
    }
    // ten steps per period of the highest frequency the pulse carries
    const double f_max = 0.1 / sim.dt;
    if (w.top_frequency() > f_max)
      throw InputError("scene error: " + key + ".frequency = " + number_text(w.frequency) + " Hz is more than the time step " +
                       number_text(sim.dt) + " s samples: allowed at most " +
                       number_text(w.wavelet == WaveSource::Wavelet::Sine ? f_max : f_max / 2.5) + " Hz (ten steps per period" +
                       (w.wavelet == WaveSource::Wavelet::Sine ? "" : " of 2.5 x the Ricker frequency") + ")");
    for (Index i : w.balls) {
      if (b.fixed[i]) throw InputError("scene error: " + key + " drives ball " + std::to_string(i) +
                                       ", which is already velocity-controlled or driven by another source");
      b.fixed[i] = kSourceDriven, b.v[i].setZero(), b.w[i].setZero();
    }
    sim.sources.push_back(w);
  }
}

/// Dashpots on the outer shell of the sample's bounding box or its cylinder about z: a free ball joins the
/// nearest listed face its surface lies within `thickness` of (a velocity-controlled or source ball there
/// gets none); each face's area is shared among its balls in proportion to R^2 (docs/physics.md 18.3).
void build_shell(const QuietSpec& q, const std::string& key, const Balls& b, std::vector<Dashpot>& out) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t i = 0; i < b.size(); ++i)
    lo = lo.cwiseMin(b.x[i] - Vec3::Constant(b.R[i])), hi = hi.cwiseMax(b.x[i] + Vec3::Constant(b.R[i]));
  const Vec3 c = 0.5 * (lo + hi), size = hi - lo;
  double rc = 0.0;  // cylinder radius
  for (std::size_t i = 0; i < b.size(); ++i) rc = std::max(rc, (b.x[i] - c).head<2>().norm() + b.R[i]);
  struct Face { std::string name; double area; std::vector<Dashpot> balls; double r2 = 0.0; };
  std::vector<Face> faces;
  for (const auto& f : q.faces) {
    double area;
    if (q.shape == "box") {
      const int axis = f[0] - 'x';
      area = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    } else {
      area = f == "side" ? 2.0 * M_PI * rc * size.z() : M_PI * rc * rc;
    }
    faces.push_back({f, area, {}});
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.fixed[i]) continue;
    int best = -1;
    double gap_best = q.thickness;
    Vec3 n_best = Vec3::Zero();
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const std::string& f = faces[k].name;
      double gap;
      Vec3 n = Vec3::Zero();
      if (q.shape == "box") {
        const int axis = f[0] - 'x';
        const bool plus = f[1] == '+';
        gap = plus ? hi[axis] - (b.x[i][axis] + b.R[i]) : (b.x[i][axis] - b.R[i]) - lo[axis];
        n[axis] = plus ? 1.0 : -1.0;
      } else if (f == "side") {
        const Vec3 radial(b.x[i].x() - c.x(), b.x[i].y() - c.y(), 0.0);
        gap = rc - (radial.norm() + b.R[i]);
        if (radial.norm() == 0.0) continue;
        n = radial.normalized();
      } else {
        const bool top = f == "top";
        gap = top ? hi.z() - (b.x[i].z() + b.R[i]) : (b.x[i].z() - b.R[i]) - lo.z();
        n.z() = top ? 1.0 : -1.0;
      }
      if (gap <= gap_best) gap_best = gap, best = static_cast<int>(k), n_best = n;
    }
    if (best < 0) continue;
    Dashpot d;
    d.ball = static_cast<Index>(i), d.normal = n_best;
    faces[best].balls.push_back(d);
    faces[best].r2 += b.R[i] * b.R[i];
  }
  for (Face& f : faces) {
    if (f.balls.empty())
      throw InputError("scene error: " + key + ".faces holds " + quote(f.name) + ", and no ball lies within thickness = " +
                       number_text(q.thickness) + " m of it");
    for (Dashpot& d : f.balls) {
      d.cn = f.area * b.R[d.ball] * b.R[d.ball] / f.r2;  // A_i, multiplied by rho V below
      out.push_back(d);
    }
  }
}

void build_quiet(const Scene& scene, Simulation& sim) {
  sim.quiet = QuietBoundary{};
  const Balls& b = sim.balls;
  std::vector<std::int32_t> owner(scene.quiet.empty() ? 0 : b.size(), -1);
  for (std::size_t k = 0; k < scene.quiet.size(); ++k) {
    const QuietSpec& q = scene.quiet[k];
    const std::string key = "quiet_boundaries[" + std::to_string(k) + "]";
    std::vector<Dashpot> ds;
    if (!q.group.empty()) {
      const std::uint32_t bit = sim.group_bit(q.group);
      double r2 = 0.0;
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b.groups[i] & bit) ds.push_back({static_cast<Index>(i), q.normal, 0.0, 0.0}), r2 += b.R[i] * b.R[i];
      if (ds.empty()) throw InputError("scene error: " + key + ".group = " + quote(q.group) + " holds no balls");
      for (Dashpot& d : ds) d.cn = q.area * b.R[d.ball] * b.R[d.ball] / r2;
    } else {
      build_shell(q, key, b, ds);
    }
    for (Dashpot& d : ds) {
      if (b.fixed[d.ball])
        throw InputError("scene error: " + key + " holds ball " + std::to_string(d.ball) +
                         ", whose velocity is prescribed: a dashpot acts only on free balls");
      if (owner[d.ball] >= 0)
        throw InputError("scene error: " + key + " holds ball " + std::to_string(d.ball) + ", which quiet_boundaries[" +
                         std::to_string(owner[d.ball]) + "] holds too: a ball may have one dashpot");
      owner[d.ball] = static_cast<std::int32_t>(k);
      const double A = d.cn;
      d.cn = q.density * q.vp * A, d.cs = q.density * q.vs * A;  // Lysmer & Kuhlemeyer (1969)
      sim.quiet.dashpots.push_back(d);
    }
  }
  sim.quiet.index(b.size());
}

}  // namespace

void read_waves(SceneTable& root, Scene& s, const std::vector<std::string>& groups) {
  s.receivers.clear(), s.sources.clear(), s.quiet.clear();
  read_receivers(root, s);
  read_sources(root, s, groups);
  read_quiet(root, s, groups);
}

void build_waves(const Scene& scene, Simulation& sim) {
  double r_max = 0.0;
  for (double r : sim.balls.R) r_max = std::max(r_max, r);
  build_receivers(scene, sim, r_max);
  build_sources(scene, sim, r_max);
  build_quiet(scene, sim);
}

}  // namespace bpm

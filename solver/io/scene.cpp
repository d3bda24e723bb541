// SPDX-License-Identifier: MIT
#include "io/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/text.hpp"
#include "io/hdf5_file.hpp"
#include "io/scene_reader.hpp"
#include "io/scene_waves.hpp"

namespace bpm {

namespace {

/// The upper end of a range given as two keys (rmin, rmax): refused below the lower end, with both values.
void at_least(SceneTable& t, const char* key, double value, const char* lo_key, double lo, const char* unit) {
  if (value < lo)
    t.fail(key, "= " + number_text(value) + " is out of range: allowed >= " + lo_key + " = " + number_text(lo) + " [" + unit + "]");
}

/// A ball count of any size for messages, to three digits.
std::string count_text(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", n);
  return buf;
}

/// A ball group's name, in the order build_simulation gives the groups their bits (balls.list
/// groups first, then [[groups]]): refused at key once the scene would need more than kMaxGroups.
void count_group(SceneTable& t, const char* key, const std::string& name, std::vector<std::string>& names) {
  if (name.empty() || std::find(names.begin(), names.end(), name) != names.end()) return;
  if (names.size() == kMaxGroups)
    t.fail(key, "= " + quote(name) + " is one group too many: allowed at most " + std::to_string(kMaxGroups) +
                    " ball groups (the names of [[groups]] and of balls.list groups together)");
  names.push_back(name);
}

/// A region of ball pairs ([[bonds.exclude]], [monitors.joint_zone]): its shape and the keys of that shape.
PairRegion read_pair_region(SceneTable& t) {
  PairRegion e;
  const std::string shape = t.string("shape", {"sphere", "box", "slab", "cut"});
  if (shape == "sphere") {
    e.kind = PairRegion::Kind::Sphere;
    e.point = t.vec3("centre", "m");
    e.radius = t.number("radius", Range::positive("m"));
  } else if (shape == "box") {
    e.kind = PairRegion::Kind::Box;
    e.lo = t.vec3("lo", "m");
    e.hi = t.vec3("hi", "m");
  } else {
    e.kind = shape == "slab" ? PairRegion::Kind::Slab : PairRegion::Kind::Cut;
    e.point = t.vec3("point", "m");
    e.normal = direction(t, "normal");
    if (shape == "slab") e.thickness = t.number("thickness", Range::positive("m"));
    e.radius = t.number("radius", Range::non_negative("m"), 0.0);
  }
  t.finish();
  return e;
}

void read_material(SceneTable& root, Scene& s) {
  SceneTable m = root.table("material");
  s.contact.density = m.number("density", Range::positive("kg/m^3"));
  s.contact.Ec = m.number("Ec", Range::positive("Pa"));
  s.contact.kn_ks = m.number("kn_ks", Range::positive("-"));
  s.contact.mu = m.number("mu", Range::non_negative("-"));
  s.damping = m.number("damping", Range{0.0, 1.0, false, true, "-"});
  if (auto b = m.optional_table("parallel_bond")) {
    s.bond.lambda = b->number("lambda", Range::positive("-"));
    s.bond.Ec = b->number("Ec", Range::positive("Pa"));
    s.bond.kn_ks = b->number("kn_ks", Range::positive("-"));
    s.bond.sigma_c_mean = b->number("sigma_c_mean", Range::positive("Pa"));
    s.bond.sigma_c_sd = b->number("sigma_c_sd", Range::non_negative("Pa"), 0.0);
    s.bond.tau_c_mean = b->number("tau_c_mean", Range::positive("Pa"));
    s.bond.tau_c_sd = b->number("tau_c_sd", Range::non_negative("Pa"), 0.0);
    s.bond.moment_factor = b->number("moment_factor", Range::closed(0.0, 1.0, "-"), 1.0);
    b->finish();
  }
  m.finish();
}

void read_balls(SceneTable& root, Scene& s, std::vector<std::string>& groups) {
  SceneTable b = root.table("balls");
  const std::string src = b.string("source", {"packing", "list", "file"});
  if (src == "packing") {
    s.balls.kind = BallSource::Kind::Packing;
    SceneTable p = b.table("packing");
    PackingSpec& ps = s.balls.packing;
    const std::string region = p.string("region", {"box", "cylinder"});
    if (region == "box") {
      ps.region.kind = Region::Kind::Box;
      ps.region.lo = p.vec3("lo", "m");
      ps.region.hi = p.vec3("hi", "m");
      if (!((ps.region.hi - ps.region.lo).array() > 0.0).all()) p.fail("hi", "must exceed lo in every component");
    } else {
      ps.region.kind = Region::Kind::Cylinder;
      ps.region.centre = p.vec3("centre", "m", Vec3::Zero());
      ps.region.radius = p.number("radius", Range::positive("m"));
      ps.region.height = p.number("height", Range::positive("m"));
    }
    ps.rmin = p.number("rmin", Range::positive("m"));
    ps.rmax = p.number("rmax", Range::positive("m"));
    at_least(p, "rmax", ps.rmax, "rmin", ps.rmin, "m");
    ps.count = p.integer("count", 0, kMaxBalls, 0, "0: from the porosity");
    ps.porosity = p.number("porosity", Range{0.0, 1.0, true, true, "-"}, ps.count > 0 ? 0.36 : -1.0,
                            "0.36 with a count; else required");
    if (ps.porosity < 0.0) p.fail("porosity", "is missing: give porosity in (0, 1) or a ball count");
    if (ps.count == 0) {  // the count from the porosity is bounded as count itself is
      const double n = ball_count_exact(ps.region.volume(), ps.porosity, ps.rmin, ps.rmax);
      if (!(n <= static_cast<double>(kMaxBalls)))
        p.fail("porosity", "= " + number_text(ps.porosity) + " with rmin = " + number_text(ps.rmin) + ", rmax = " +
                               number_text(ps.rmax) + " [m] in a region of " + number_text(ps.region.volume()) +
                               " m^3 gives " + count_text(n) + " balls (corrected eq 4.1): allowed at most " +
                               std::to_string(kMaxBalls) + " (larger radii, a higher porosity or a smaller region)");
    }
    ps.seed = static_cast<std::uint64_t>(p.integer("seed", 0, INT64_MAX, static_cast<std::int64_t>(s.seed), "run.seed"));
    ps.stages = static_cast<int>(p.integer("stages", 1, 1000, 8));
    ps.steps_per_stage = p.integer("steps_per_stage", 1, 100'000'000, 400);
    ps.tolerance = p.number("tolerance", Range::positive("-"), 1e-3);
    ps.max_settle_steps = p.integer("max_settle_steps", 0, 100'000'000, 20000);
    ps.sigma0 = p.number("isotropic_stress", Range::non_negative("Pa"), 0.0);
    ps.stress_tolerance = p.number("stress_tolerance", Range{0.0, 1.0, true, true, "-"}, 0.01);
    ps.servo_every_check = p.string("stress_servo", {"outside_tolerance", "every_check"}, "outside_tolerance") == "every_check";
    ps.floater_contacts = static_cast<int>(p.integer("floater_contacts", 0, 12, 3));
    ps.max_iterations = static_cast<int>(p.integer("max_iterations", 1, 10000, 40));
    ps.cycle_steps = p.integer("cycle_steps", 1, 100'000'000, 500);
    if (auto t = p.optional_table("porosity_reduction")) {  // genesis step 4 (thesis 4.4)
      PorosityReduction& pr = ps.reduction;
      pr.on = true;
      if (ps.sigma0 <= 0.0) {
        std::ostringstream msg;
        msg << "= " << ps.sigma0 << " is out of range: allowed > 0 [Pa] with [balls.packing.porosity_reduction], which restores it";
        p.fail("isotropic_stress", msg.str());
      }
      pr.target_porosity = t->number("target_porosity", Range{0.0, 1.0, true, true, "-"}, 0.0, "none: give it or count");
      pr.count = t->integer("count", 1, kMaxBalls, 0, "none: give it or target_porosity");
      if (pr.target_porosity == 0.0 && pr.count == 0)
        t->fail("target_porosity", "is missing: give target_porosity in (0, 1) or a count of balls to insert");
      pr.angle = t->number("angle", Range{0.0, 180.0, false, true, "deg"}, 60.0) * M_PI / 180.0;
      pr.r_min = t->number("r_insert_min", Range::positive("m"));
      pr.r_max = t->number("r_insert_max", Range::positive("m"));
      at_least(*t, "r_insert_max", pr.r_max, "r_insert_min", pr.r_min, "m");
      pr.max_attempts = t->integer("max_attempts", 1, INT64_MAX, 1'000'000);
      pr.fill_large = t->string("too_large", {"reject", "fill"}, "reject") == "fill";
      pr.uniform_directions = t->string("directions", {"eq_4_3", "uniform"}, "eq_4_3") == "uniform";
      pr.max_iterations = static_cast<int>(t->integer("max_iterations", 1, 10000, ps.max_iterations, "balls.packing.max_iterations"));
      t->finish();
    }
    p.finish();
  } else if (src == "list") {
    s.balls.kind = BallSource::Kind::List;
    for (SceneTable e : b.tables("list")) {
      BallSpec bs;
      bs.x = e.vec3("x", "m");
      bs.R = e.number("radius", Range::positive("m"));
      bs.v = e.vec3("v", "m/s", Vec3::Zero());
      bs.w = e.vec3("w", "rad/s", Vec3::Zero());
      bs.fixed = e.boolean("fixed", false);
      bs.group = e.string("group", {}, "");
      if (e.has("group")) check_name(e, "group", bs.group);
      count_group(e, "group", bs.group, groups);
      e.finish();
      if (bs.v.norm() > kSuspiciousSpeed)
        s.warnings.push_back("balls.list[" + std::to_string(s.balls.list.size()) + "].v = " + number_text(bs.v.norm()) +
                             " m/s is faster than " + number_text(kSuspiciousSpeed) + " m/s, far beyond a rock test's speeds");
      s.balls.list.push_back(bs);
    }
    if (s.balls.list.empty()) b.fail("list", "is missing: source = \"list\" needs at least one [[balls.list]] entry");
  } else {
    s.balls.kind = BallSource::Kind::File;
    s.balls.file = b.string("file", {});
  }
  b.finish();
}

void read_walls(SceneTable& root, Scene& s) {
  for (SceneTable t : root.tables("walls")) {
    Wall w;
    w.name = t.string("name", {});
    check_name(t, "name", w.name);
    for (const Wall& o : s.walls)
      if (o.name == w.name) t.fail("name", "= " + quote(w.name) + " is not allowed: wall names must be unique");
    const std::string type = t.string("type", {"plane", "disc", "rectangle", "cylinder"});
    w.kn = t.number("kn", Range::non_negative("N/m"), 0.0);
    w.ramp_steps = t.integer("ramp_steps", 0, INT64_MAX, 0);
    if (type == "cylinder") {
      w.shape = WallShape::Cylinder;
      w.point = t.vec3("point", "m", Vec3::Zero());
      w.normal = direction(t, "axis", Vec3::UnitZ());
      w.radius = t.number("radius", Range::positive("m"));
      w.radial_velocity = t.number("radial_velocity", Range::any("m/s"), 0.0);
      w.velocity = t.vec3("velocity", "m/s", Vec3::Zero());  // its axis moved (a curved jaw)
      w.area = t.number("area", Range::non_negative("m^2"), 0.0, "0: the lateral area 2 pi radius height");
      w.height = t.number("height", Range::non_negative("m"), 0.0, "none: give it or height_from_a and _b");
      const std::string h0 = t.string("height_from_a", {}, ""), h1 = t.string("height_from_b", {}, "");
      if (w.height == 0.0 && (h0.empty() || h1.empty()))
        t.fail("height", "is missing: give height > 0 [m] or both height_from_a and height_from_b (plane names)");
      w.height_from[0] = h0, w.height_from[1] = h1;
    } else {
      w.shape = type == "plane" ? WallShape::Plane : type == "disc" ? WallShape::Disc : WallShape::Rectangle;
      w.point = t.vec3("point", "m");
      w.normal = direction(t, "normal");
      w.velocity = t.vec3("velocity", "m/s", Vec3::Zero());
      if (w.shape == WallShape::Disc) w.radius = t.number("radius", Range::positive("m"));
      if (w.shape == WallShape::Rectangle) {
        w.u_axis = direction(t, "u_axis", Vec3::UnitX());
        w.u_axis = (w.u_axis - w.u_axis.dot(w.normal) * w.normal);
        if (w.u_axis.norm() < 1e-9) t.fail("u_axis", "must not be parallel to the normal");
        w.u_axis.normalize();
        w.half_u = t.number("half_u", Range::positive("m"));
        w.half_v = t.number("half_v", Range::positive("m"));
      }
      w.area = t.number("area", Range::non_negative("m^2"), 0.0);
      w.area_from = t.string("area_from", {}, "");
      w.overlap_from = t.string("overlap_from", {}, "");
      if (!w.overlap_from.empty()) {
        if (w.area == 0.0) t.fail("overlap_from", "needs area > 0 [m^2]: the area it reduces");
        w.overlap_width = t.number("overlap_width", Range::positive("m"));
      } else if (t.has("overlap_width")) {
        t.fail("overlap_width", "needs overlap_from (the wall whose displacement reduces the area)");
      }
    }
    if (auto sv = t.optional_table("servo")) {
      w.servo.on = true;
      w.servo.target = sv->number("stress", Range::non_negative("Pa"));
      w.servo.alpha = sv->number("alpha", Range{0.0, 2.0, true, false, "-"}, 0.5);
      w.servo.vmax = sv->number("vmax", Range::positive("m/s"));
      w.servo.steps = sv->integer("steps", 0, INT64_MAX, 0);
      w.ramp_start = w.servo.steps;  // the prescribed motion, if any, ramps up after the servo phase
      sv->finish();
    }
    if (auto sl = t.optional_table("slow")) {
      if (type == "cylinder") sl->fail("cracks", "is not allowed on a cylinder: a slowdown acts on a plane's prescribed velocity");
      w.slow.on = true;
      w.slow.cracks = sl->integer("cracks", 1, INT64_MAX);
      w.slow.window = sl->integer("window", 1, INT64_MAX);
      w.slow.factor = sl->number("factor", Range{0.0, 1.0, true, true, "-"});
      w.slow.recover = sl->integer("recover", 1, INT64_MAX, 10 * w.slow.window, "10 × window");
      sl->finish();
    }
    if (t.has("ramp_start")) {
      if (w.servo.on) t.fail("ramp_start", "is not allowed with a servo: the motion starts when servo.steps end");
      w.ramp_start = t.integer("ramp_start", 0, INT64_MAX, 0);
    }
    t.finish();
    s.walls.push_back(w);
  }
  // Cross references.
  auto find = [&](const std::string& n) {
    for (const Wall& w : s.walls)
      if (w.name == n) return &w;
    return static_cast<const Wall*>(nullptr);
  };
  for (std::size_t k = 0; k < s.walls.size(); ++k) {
    const Wall& w = s.walls[k];
    const std::string at = "walls[" + std::to_string(k) + "].";
    if (!w.area_from.empty() && (!find(w.area_from) || find(w.area_from)->shape != WallShape::Cylinder))
      throw InputError("scene error: " + at + "area_from = " + quote(w.area_from) + " is not allowed: it must name a cylinder wall");
    if (!w.overlap_from.empty() && (!find(w.overlap_from) || find(w.overlap_from)->shape == WallShape::Cylinder ||
                                    w.overlap_from == w.name))
      throw InputError("scene error: " + at + "overlap_from = " + quote(w.overlap_from) +
                       " is not allowed: it must name another plane, disc or rectangle wall");
    for (int e = 0; e < 2; ++e)
      if (!w.height_from[e].empty() && (!find(w.height_from[e]) || find(w.height_from[e])->shape == WallShape::Cylinder))
        throw InputError("scene error: " + at + (e ? "height_from_b" : "height_from_a") + " = " + quote(w.height_from[e]) +
                         " is not allowed: it must name a plane wall");
    if (w.servo.on && w.shape != WallShape::Cylinder && w.area == 0.0 && w.area_from.empty() && w.shape == WallShape::Plane)
      throw InputError("scene error: " + at + "servo needs a loaded area: give area > 0 [m^2] or area_from (a cylinder)");
  }
}

void read_groups(SceneTable& root, Scene& s, std::vector<std::string>& names) {
  for (SceneTable t : root.tables("groups")) {
    GroupSpec g;
    g.name = t.string("name", {});
    check_name(t, "name", g.name);
    count_group(t, "name", g.name, names);
    const std::string shape = t.string("shape", {"box", "sphere", "cylinder_shell", "ids"});
    if (shape == "box") {
      g.shape = GroupSpec::Shape::Box;
      g.lo = t.vec3("lo", "m");
      g.hi = t.vec3("hi", "m");
    } else if (shape == "sphere") {
      g.shape = GroupSpec::Shape::Sphere;
      g.centre = t.vec3("centre", "m");
      g.radius = t.number("radius", Range::positive("m"));
    } else if (shape == "cylinder_shell") {
      g.shape = GroupSpec::Shape::CylinderShell;
      g.centre = t.vec3("centre", "m", Vec3::Zero());
      g.radius = t.number("inner", Range::non_negative("m"));
      g.outer = t.number("outer", Range::positive("m"));
      g.z_lo = t.number("z_lo", Range::any("m"));
      g.z_hi = t.number("z_hi", Range::any("m"));
    } else {
      g.shape = GroupSpec::Shape::Ids;
      g.ids = t.integers("ids", 0, INT32_MAX);
    }
    g.fixed = t.boolean("fixed", false);
    g.velocity = t.vec3("velocity", "m/s", Vec3::Zero());
    t.finish();
    s.groups.push_back(g);
  }
}

void read_output(SceneTable& root, Scene& s) {
  SceneTable o = root.table("output");
  OutputSpec& out = s.output;
  out.file = o.string("file", {});
  out.history_interval = o.integer("history_interval", 1, INT64_MAX, 100);
  out.snapshot_interval = o.integer("snapshot_interval", 0, INT64_MAX, 0);
  out.snapshot_times = o.numbers("snapshot_times", Range::positive("s"));
  out.end_snapshots = o.boolean("end_snapshots", true);
  if (o.has("vtk"))  // ParaView files come from the run file, with every snapshot's time
    o.fail("vtk", "is not written by the solver: `python -m bpm_analysis.paraview OUTPUT.h5` writes ParaView "
                  "files (.vtu snapshots, a .pvd time series, cracks and events) from the run's snapshots");
  out.checkpoint_interval = o.integer("checkpoint_interval", 0, INT64_MAX, 0);
  out.flush_seconds = o.number("flush_seconds", Range::positive("s"), 5.0);
  out.progress = o.boolean("progress", true);
  out.progress_seconds = o.number("progress_seconds", Range::positive("s"), 2.0);
  out.sample = o.string("sample", {}, "");
  out.history_groups = o.strings("history_groups");
  out.receiver_interval = o.integer("receiver_interval", 1, INT64_MAX, 1);
  out.receiver_float32 = o.string("receiver_dtype", {"float64", "float32"}, "float64") == "float32";
  const std::vector<std::string> columns = crack_column_names();
  out.crack_columns = o.strings("crack_columns", columns, columns, "all");
  for (const auto& g : out.history_groups) {
    bool known = false;
    for (const GroupSpec& gs : s.groups) known = known || gs.name == g;
    for (const BallSpec& b : s.balls.list) known = known || b.group == g;
    if (!known) o.fail("history_groups", "names " + quote(g) + ", which is not a group of this scene");
  }
  o.finish();
}

void read_stops(SceneTable& root, Scene& s) {
  auto wall_named = [&](SceneTable& t, const std::string& key) {
    const std::string name = t.string(key, {});
    for (const Wall& w : s.walls)
      if (w.name == name) return name;
    t.fail(key, "= " + quote(name) + " is not allowed: it must name a wall of this scene");
  };
  for (SceneTable t : root.tables("stop")) {
    StopRule r;
    const std::string type = t.string("type", {"post_peak", "axial_strain"});
    if (type == "post_peak") {
      r.kind = StopRule::Kind::PostPeak;
      r.wall = wall_named(t, "wall");
      r.fraction = t.number("fraction", Range{0.0, 1.0, true, true, "-"});
      r.min_peak = t.number("min_peak", Range::non_negative("Pa"), 0.0);
      r.min_cracks = t.integer("min_cracks", 0, std::numeric_limits<std::int64_t>::max(), 0);
    } else {
      r.kind = StopRule::Kind::AxialStrain;
      r.wall_a = wall_named(t, "wall_a");
      r.wall_b = wall_named(t, "wall_b");
      if (r.wall_b == r.wall_a)
        t.fail("wall_b", "= " + quote(r.wall_b) + " is wall_a: the strain between a wall and itself is 0/0, so the rule "
                         "would never fire (give the other platen)");
      for (const char* key : {"wall_a", "wall_b"}) {
        const std::string& name = key[5] == 'a' ? r.wall_a : r.wall_b;
        for (const Wall& w : s.walls)
          if (w.name == name && w.shape == WallShape::Cylinder)
            t.fail(key, "= " + quote(name) + " is not allowed: it names a cylinder, and the rule measures the gap of "
                        "two planes along wall_a's normal (stop a jaw test by post_peak or run.steps)");
      }
      r.strain = t.number("strain", Range{0.0, 1.0, true, true, "-"});
    }
    t.finish();
    s.stops.push_back(r);
  }
}

void read_joints(SceneTable& root, Scene& s) {
  constexpr double deg = M_PI / 180.0;
  for (SceneTable t : root.tables("joints")) {
    SmoothJoint j;
    const std::string type = t.string("type", {"disc", "plane"});
    j.plane.point = t.vec3("centre", "m");
    const bool given_dip = t.has("dip"), given_direction = t.has("dip_direction");
    const bool by_dip = given_dip || given_direction;
    if (t.has("normal") && by_dip) t.fail("normal", "is not allowed with dip and dip_direction: give one of the two");
    if (!t.has("normal") && !by_dip) t.fail("normal", "is missing: give normal = [x, y, z] or dip and dip_direction [deg]");
    if (by_dip) {
      const double dip = t.number("dip", Range::closed(0.0, 90.0, "deg")) * deg;
      j.plane.normal = joint_normal(dip, t.number("dip_direction", Range{0.0, 360.0, false, true, "deg"}) * deg);
    } else {
      j.plane.normal = direction(t, "normal");
    }
    if (type == "disc") j.plane.radius = t.number("radius", Range::positive("m"));
    else if (t.has("radius")) t.fail("radius", "is not allowed with type = \"plane\" (unbounded): use type = \"disc\"");
    j.kn = t.number("kn", Range::positive("Pa/m"), 0.0, "the pair's parallel-bond k̄_n");
    j.ks = t.number("ks", Range::positive("Pa/m"), 0.0, "the pair's parallel-bond k̄_s");
    if ((j.kn == 0.0 || j.ks == 0.0) && s.bond.Ec == 0.0)
      t.fail(j.kn == 0.0 ? "kn" : "ks", "is missing: give kn and ks > 0 [Pa/m], or a [material.parallel_bond] table "
                                        "(default: the pair's bond stiffness)");
    j.mu = t.number("mu", Range::non_negative("-"));
    j.dilation = t.number("dilation", Range{0.0, 90.0, false, true, "deg"}, 0.0) * deg;
    j.bonded = t.boolean("bonded", false);
    if (j.bonded) {
      if (s.bonds_install != "touching")
        t.fail("bonded", "= true needs bonds.install = \"touching\": a bonded joint contact takes the place of a parallel bond");
      j.sigma_c = t.number("tensile_strength", Range::positive("Pa"));
      j.cohesion = t.number("cohesion", Range::non_negative("Pa"));
      j.friction_angle = t.number("friction_angle", Range{0.0, 90.0, false, true, "deg"}, 0.0) * deg;
    } else {
      for (const char* k : {"tensile_strength", "cohesion", "friction_angle"})
        if (t.has(k)) t.fail(k, "is not allowed with bonded = false: only a bonded joint has strengths");
    }
    t.finish();
    s.joints.push_back(j);
  }
}

}  // namespace

std::uint64_t text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

Scene parse_scene(const std::string& text, const std::string& path, KeySchema* schema) {
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << "scene error: " << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(m.str());
  }
  Scene s;
  s.path = path;
  s.text = text;
  SceneTable root(&doc, "", schema);
  {
    SceneTable r = root.table("run");
    s.seed = static_cast<std::uint64_t>(r.integer("seed", 0, INT64_MAX));
    s.steps = r.integer("steps", 0, INT64_MAX, 0);
    s.duration = r.number("time", Range::non_negative("s"), 0.0);
    if (s.steps == 0 && s.duration == 0.0) r.fail("steps", "is missing: give steps > 0 or time > 0 [s] to end the run");
    s.threads = static_cast<int>(r.integer("threads", 0, 1024, 0));
    s.gravity = r.vec3("gravity", "m/s^2", Vec3::Zero());
    s.skin = r.number("skin", Range::non_negative("m"), 0.0);
    r.finish();
  }
  if (auto t = root.optional_table("timestep")) {
    const std::string mode = t->string("mode", {"auto", "fixed"}, "auto");
    s.timestep.fixed = mode == "fixed";
    s.timestep.safety = t->number("safety", Range{0.0, kMaxSafety, true, false, "-"}, 0.8);
    s.timestep.interval = t->integer("interval", 1, INT64_MAX, 100);
    if (s.timestep.fixed) s.timestep.value = t->number("value", Range::positive("s"));
    t->finish();
  }
  read_material(root, s);
  std::vector<std::string> groups;  // ball group names, counted against kMaxGroups
  read_balls(root, s, groups);
  if (auto b = root.optional_table("bonds")) {
    s.bonds_install = b->string("install", {"none", "touching"});
    s.bond_gap = b->number("gap", Range::non_negative("-"), 1e-6);
    for (SceneTable t : b->tables("exclude")) s.bond_exclusions.push_back(read_pair_region(t));
    b->finish();
    if (s.bonds_install == "touching" && s.bond.Ec == 0.0)
      throw InputError("scene error: bonds.install = \"touching\" needs a [material.parallel_bond] table");
  }
  read_joints(root, s);
  read_walls(root, s);
  read_groups(root, s, groups);
  read_output(root, s);
  read_stops(root, s);
  read_waves(root, s, groups);
  if (auto m = root.optional_table("monitors")) {
    s.energy = m->boolean("energy", false);
    if (auto z = m->optional_table("joint_zone")) {
      if (!s.energy) m->fail("joint_zone", "needs energy = true: it splits the energy ledger's friction");
      s.joint_zone = read_pair_region(*z);
    }
    if (auto a = m->optional_table("acoustic_emission")) {
      s.ae_shear_wave_speed = a->number("shear_wave_speed", Range::positive("m/s"));
      s.ae_mw_constant = a->number("mw_constant", Range::closed(0.0, 20.0, "-"), 6.0);
      s.ae_p_wave_speed = a->number("p_wave_speed", Range::positive("m/s"), 0.0, "none: no measurement sphere");
      if (a->has("sphere_cap") && s.ae_p_wave_speed == 0.0)
        a->fail("sphere_cap", "needs p_wave_speed, which switches the measurement sphere on");
      s.ae_sphere_cap = a->number("sphere_cap", Range::positive("m"), 0.0, "2 V_P T_ev");
      s.ae_event_damping = a->number("event_damping", Range{0.0, 1.0, false, true, "-"}, -1.0, "none: off");
      s.ae_source_area = a->string("clustering", {"shared_ball", "source_area"}, "shared_ball") == "source_area";
      a->finish();
    }
    if (auto e = m->optional_table("slip_events")) {
      if (!s.joint_zone) m->fail("slip_events", "needs [monitors.joint_zone]: its contacts are the ones whose slip is watched");
      if (s.ae_shear_wave_speed == 0.0)
        m->fail("slip_events", "needs [monitors.acoustic_emission]: slip events are clustered by its rule and durations");
      s.slip_rate = e->number("slip_rate", Range::positive("m/s"));
      e->finish();
    }
    m->finish();
  }
  root.finish();
  return s;
}

namespace {

/// One step of a --set key path: a key, and an array index after it ("walls[1]"), or -1.
struct KeyStep {
  std::string key;
  long index = -1;
};

/// "walls[1].velocity" -> {walls, 1}, {velocity}; refused (naming the whole setting) if malformed.
std::vector<KeyStep> key_steps(const std::string& path, const std::string& setting) {
  std::vector<KeyStep> steps;
  std::size_t k = 0;
  const auto bad = [&](const std::string& why) {
    return InputError("scene error: --set " + quote(setting) + ": " + why +
                      " (a key path such as material.mu or walls[1].velocity, then = and a TOML value)");
  };
  while (k <= path.size()) {
    KeyStep st;
    while (k < path.size() && (std::isalnum(static_cast<unsigned char>(path[k])) || path[k] == '_' || path[k] == '-'))
      st.key += path[k++];
    if (st.key.empty()) throw bad("an empty or malformed key");
    if (k < path.size() && path[k] == '[') {
      const std::size_t close = path.find(']', k);
      const std::string digits = close == std::string::npos ? "" : path.substr(k + 1, close - k - 1);
      if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
        throw bad("an array index must be a number in brackets");
      st.index = std::stol(digits);
      k = close + 1;
    }
    steps.push_back(st);
    if (k == path.size()) break;
    if (path[k] != '.') throw bad("keys are separated by dots");
    ++k;
  }
  return steps;
}

/// The TOML value of a --set: the text read as a TOML value, or else as a string (--set timestep.mode=fixed).
toml::node_view<toml::node> set_value(toml::table& holder, const std::string& text) {
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    holder = toml::table{};
    holder.insert("v", text);
  }
  return holder["v"];
}

/// Apply `key.path=value` settings to a parsed scene, creating tables that are missing.
void apply_settings(toml::table& doc, const std::vector<std::string>& settings) {
  for (const std::string& setting : settings) {
    const std::size_t eq = setting.find('=');
    if (eq == std::string::npos)
      throw InputError("scene error: --set " + quote(setting) + " has no '=': give key.path=value");
    const std::vector<KeyStep> steps = key_steps(setting.substr(0, eq), setting);
    toml::table holder;
    toml::node_view<toml::node> value = set_value(holder, setting.substr(eq + 1));
    toml::table* t = &doc;
    std::string at;  // the key path so far, for messages
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const KeyStep& st = steps[s];
      at += (at.empty() ? "" : ".") + st.key;
      const bool last = s + 1 == steps.size();
      if (st.index < 0 && last) {
        t->insert_or_assign(st.key, *value.node());
        break;
      }
      if (st.index < 0) {
        if (!t->contains(st.key)) t->insert(st.key, toml::table{});
        t = (*t)[st.key].as_table();
        if (!t) throw InputError("scene error: --set " + quote(setting) + ": " + at + " is not a table");
        continue;
      }
      toml::array* a = (*t)[st.key].as_array();
      const long n = a ? static_cast<long>(a->size()) : 0;
      if (!a || st.index >= n)
        throw InputError("scene error: --set " + quote(setting) + ": " + at + "[" + std::to_string(st.index) +
                         "] does not exist: " + (a ? "allowed indices 0 to " + std::to_string(n - 1) : at + " is not an array"));
      at += "[" + std::to_string(st.index) + "]";
      if (last) {
        a->replace(a->cbegin() + st.index, *value.node());
        break;
      }
      t = (*a)[static_cast<std::size_t>(st.index)].as_table();
      if (!t) throw InputError("scene error: --set " + quote(setting) + ": " + at + " is not a table");
    }
  }
}

/// A relative path of a scene file is relative to the scene's folder.
void beside(std::string& file, const std::filesystem::path& folder) {
  if (!file.empty() && std::filesystem::path(file).is_relative() && !folder.empty())
    file = (folder / file).lexically_normal().string();
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& settings, KeySchema* schema) {
  std::ifstream in(path);
  if (!in) throw InputError("scene error: cannot open scene file " + quote(path));
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  if (!settings.empty()) {
    // The run's scene text is the scene with the settings applied, so that its checkpoint, its output's
    // identity and /provenance scene_text describe what ran.
    toml::table doc;
    try {
      doc = toml::parse(text, path);
    } catch (const toml::parse_error&) {
      return parse_scene(text, path);  // the file's own error, with its line and column
    }
    apply_settings(doc, settings);
    std::ostringstream out;
    out << "# " << path << " with";
    for (const std::string& s : settings) out << " --set " << s;
    out << "\n" << doc << "\n";
    text = out.str();
  }
  Scene scene = parse_scene(text, path, schema);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  beside(scene.balls.file, folder);
  beside(scene.output.file, folder);
  beside(scene.output.sample, folder);
  return scene;
}

}  // namespace bpm

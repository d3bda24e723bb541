// SPDX-License-Identifier: MIT
// Declarative scene: everything one solver run needs, read from TOML and validated before
// anything runs (docs/scenes.md).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "genesis/packing.hpp"
#include "lab/stop_rule.hpp"
#include "sim/simulation.hpp"

namespace bpm {

class KeySchema;  // io/scene_reader.hpp

struct BallSpec {  // one explicitly listed ball
  Vec3 x = Vec3::Zero(), v = Vec3::Zero(), w = Vec3::Zero();
  double R = 0.0;
  bool fixed = false;
  std::string group;
};

struct BallSource {
  enum class Kind { Packing, List, File } kind = Kind::List;
  PackingSpec packing;
  std::vector<BallSpec> list;
  std::string file;  ///< sample HDF5 file (/balls/position, /balls/radius)
};

struct GroupSpec {  // named selection of balls, made after the balls exist
  std::string name;
  enum class Shape { Box, Sphere, CylinderShell, Ids } shape = Shape::Box;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< box
  Vec3 centre = Vec3::Zero();                 ///< sphere, cylinder shell (axis along z)
  double radius = 0.0;                        ///< sphere radius; shell inner radius
  double outer = 0.0, z_lo = 0.0, z_hi = 0.0; ///< shell outer radius and z range
  std::vector<std::int64_t> ids;
  bool fixed = false;                         ///< make the group's balls velocity-controlled
  Vec3 velocity = Vec3::Zero();               ///< prescribed velocity when fixed [m/s]
};

/// One [[receivers]] entry: a ball by id, the ball nearest a position, or an array of such positions.
struct ReceiverSpec {
  enum class Kind { Ball, Position, Line, Ring, Grid } kind = Kind::Position;
  std::string name;
  std::int64_t ball = -1;
  Vec3 position = Vec3::Zero();               ///< position
  Vec3 from = Vec3::Zero(), to = Vec3::Zero(); ///< line ends
  Vec3 centre = Vec3::Zero(), axis = Vec3::UnitZ(), start = Vec3::UnitX();  ///< ring; start: direction of its first receiver
  double radius = 0.0;                        ///< ring
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< grid corners
  std::array<std::int64_t, 3> counts{1, 1, 1};  ///< line and ring: counts[0]; grid: per axis
  bool displacement = false;
};

/// One [[sources]] entry: the balls of a group, a ball by id or the ball nearest a position, driven by a pulse.
struct SourceSpec {
  WaveSource pulse;    ///< name, wavelet, frequency, delay, amplitude, direction (balls filled at build)
  std::string group;   ///< a group's balls, or
  std::int64_t ball = -1;
  bool by_position = false;
  Vec3 position = Vec3::Zero();
};

/// One [[quiet_boundaries]] entry: dashpots on a group's balls (one normal, a given area), or on the
/// outer shell of the sample's box or cylinder faces.
struct QuietSpec {
  std::string group;
  Vec3 normal = Vec3::UnitZ();
  double area = 0.0;                 ///< the group's boundary area [m^2]
  std::string shape;                 ///< "box" | "cylinder" (shell mode)
  std::vector<std::string> faces;    ///< box: x-, x+, y-, y+, z-, z+; cylinder: side, bottom, top
  double thickness = 0.0;            ///< shell: a ball is on a face when its surface is this close [m]
  double density = 0.0, vp = 0.0, vs = 0.0;  ///< rho [kg/m^3], V_P, V_S [m/s]
};

struct OutputSpec {
  std::string file;                         ///< HDF5 output
  std::int64_t history_interval = 100;      ///< steps between history rows
  std::int64_t snapshot_interval = 0;       ///< steps between ball snapshots (0: none besides first/last)
  std::vector<double> snapshot_times;       ///< also a snapshot at the first step reaching each of these times [s]
  bool end_snapshots = true;                ///< snapshots of the first and the last state
  std::int64_t checkpoint_interval = 0;     ///< steps between checkpoints (0: none)
  double flush_seconds = 5.0;               ///< wall-clock seconds between HDF5 flushes
  bool progress = true;                     ///< progress line on stderr
  double progress_seconds = 2.0;            ///< wall-clock seconds between progress lines
  std::string sample;                       ///< optional sample file written at the end
  std::vector<std::string> history_groups;  ///< groups whose mean position and radial distance go to the history
  std::int64_t receiver_interval = 1;       ///< steps between receiver samples
  bool receiver_float32 = false;            ///< store receiver velocity and displacement as float32
  std::vector<std::string> crack_columns;   ///< the /cracks datasets written (the reader's default: all; empty: none)
  /// Seconds between progress lines, 0 without them (genesis and run loop alike).
  double progress_period() const { return progress ? progress_seconds : 0.0; }
};

struct Scene {
  std::string path, text;
  std::uint64_t seed = 1;
  int threads = 0;                     ///< 0: OpenMP default
  std::int64_t steps = 0;              ///< stop after this many steps (0: no limit)
  double duration = 0.0;               ///< stop at this simulated time [s] (0: no limit)
  TimestepControl timestep;
  ContactParams contact;
  BondParams bond;
  double damping = 0.7;
  Vec3 gravity = Vec3::Zero();
  BallSource balls;
  std::string bonds_install = "none";  ///< "none" | "touching"
  double bond_gap = 1e-6;              ///< relative gap tolerance for installing bonds
  std::vector<PairRegion> bond_exclusions;  ///< [[bonds.exclude]]: unbonded regions and cut planes
  std::vector<SmoothJoint> joints;     ///< [[joints]]: smooth joints, installed after the bonds
  std::vector<Wall> walls;
  std::vector<GroupSpec> groups;
  OutputSpec output;
  std::vector<StopRule> stops;
  std::vector<ReceiverSpec> receivers;
  std::vector<SourceSpec> sources;
  std::vector<QuietSpec> quiet;
  bool energy = false;                 ///< [monitors] energy: the energy ledger
  std::optional<PairRegion> joint_zone;  ///< [monitors.joint_zone]: the ledger's joint contacts
  double ae_shear_wave_speed = 0.0;    ///< [monitors.acoustic_emission]: V_S [m/s]; 0: off
  double ae_mw_constant = 6.0;
  double ae_p_wave_speed = 0.0;        ///< V_P [m/s]: measurement-sphere estimate; 0: off
  double ae_sphere_cap = 0.0;          ///< r_cap [m]; 0: 2 V_P T_ev
  double ae_event_damping = -1.0;      ///< dynamic damping alpha near events; < 0: off
  bool ae_source_area = false;         ///< clustering = "source_area" (Hazzard & Young), else "shared_ball"
  double slip_rate = 0.0;              ///< [monitors.slip_events]: a slip's least slip rate [m/s]; 0: off
  double skin = 0.0;                   ///< Verlet skin [m]; 0: 0.4 x mean radius
  std::vector<std::string> warnings;   ///< what looks unintended but is allowed (bpm prints them)
};

/// A listed ball faster than this is warned of: rock tests move balls at well under 100 m/s [m/s].
constexpr double kSuspiciousSpeed = 100.0;

/// Parse and validate a scene file, with `settings` ("key.path=value", as `bpm run --set`) applied first;
/// throws InputError naming the key, value and allowed range. Relative paths in it (balls.file,
/// output.file, output.sample) are relative to the scene file's folder. A `schema` gathers every key
/// the validation reads (`bpm schema`).
Scene load_scene(const std::string& path, const std::vector<std::string>& settings = {}, KeySchema* schema = nullptr);
Scene parse_scene(const std::string& text, const std::string& path, KeySchema* schema = nullptr);

/// 64-bit FNV-1a hash of a text (scene identity in checkpoints).
std::uint64_t text_hash(const std::string& text);

}  // namespace bpm

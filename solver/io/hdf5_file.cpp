// SPDX-License-Identifier: MIT
#include "io/hdf5_file.hpp"

#include <algorithm>
#include <sys/resource.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "core/text.hpp"
#include "core/version.hpp"
#include "io/output_layout.hpp"
#include "io/scene.hpp"

namespace bpm {

namespace {

/// An HDF5 call's result: a failure is an OutputError naming the operation and, where the system gave
/// one, its reason (errno is cleared before each flush and snapshot, so it is the failing write's).
void check(herr_t e, const std::string& what) {
  if (e >= 0) return;
  const int err = errno;
  throw OutputError("cannot " + what + (err ? std::string(": ") + std::strerror(err) : std::string()));
}

/// HDF5 reports through the exceptions above, not by printing its error stack.
void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Creation properties of every object: no modification times, so two runs of one scene write
// identical objects; datasets of at least kCompressBytes are chunked with shuffle + deflate.
constexpr hsize_t kCompressBytes = 64 * 1024;
constexpr hsize_t kChunkBytes = 256 * 1024;
constexpr unsigned kDeflateLevel = 4;
constexpr hsize_t kChannelChunkRows = 4096;  // rows per chunk of a history, crack or event channel

hid_t group_plist() {
  hid_t p = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_obj_track_times(p, 0);
  return p;
}

/// Dataset creation properties: chunked (chunk rows x cols) and compressed when chunk_rows > 0.
hid_t dataset_plist(int rank, hsize_t chunk_rows, hsize_t cols) {
  hid_t p = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_obj_track_times(p, 0);
  if (chunk_rows > 0) {
    const hsize_t chunk[2] = {chunk_rows, cols};
    H5Pset_chunk(p, rank, chunk);
    H5Pset_shuffle(p);
    H5Pset_deflate(p, kDeflateLevel);
  }
  return p;
}

hid_t create_group(hid_t loc, const std::string& name) {
  hid_t gcpl = group_plist();
  hid_t id = H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  check(id, "create group " + name);
  return id;
}

hid_t ensure_groups(hid_t file, const std::string& path) {
  // Create intermediate groups of "a/b/c" (the last component is the dataset name).
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos) {
    const std::string g = path.substr(0, pos);
    if (H5Lexists(file, g.c_str(), H5P_DEFAULT) <= 0) H5Gclose(create_group(file, g));
  }
  return file;
}

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int8_t>) return H5T_NATIVE_INT8;
}

/// A string attribute: variable-length UTF-8 (h5py reads it as str).
void attr_string(hid_t loc, const char* name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* text = value.c_str();
  check(H5Awrite(a, type, &text), std::string("attribute ") + name);
  H5Aclose(a), H5Sclose(space), H5Tclose(type);
}

/// The `units` and `description` attributes of a dataset just created (io/output_layout.cpp).
void describe(hid_t dataset) {
  char name[512];
  const ssize_t n = H5Iget_name(dataset, name, sizeof name);
  if (n <= 0 || n >= static_cast<ssize_t>(sizeof name)) return;
  if (const DatasetDoc* doc = dataset_doc(name)) {
    attr_string(dataset, "units", doc->units);
    attr_string(dataset, "description", doc->description);
  }
}

template <class T>
void attr_number(hid_t loc, const char* name, T value) {
  hid_t type = std::is_integral<T>::value ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if constexpr (std::is_integral<T>::value) {
    const std::int64_t v = value;
    check(H5Awrite(a, type, &v), name);
  } else {
    const double v = value;
    check(H5Awrite(a, type, &v), name);
  }
  H5Aclose(a), H5Sclose(space);
}

/// Fixed-size dataset of rows x cols (cols 0: a vector); compressed from kCompressBytes on.
template <class T>
void write_array(hid_t loc, const std::string& name, const T* data, hsize_t rows, hsize_t cols) {
  ensure_groups(loc, name);
  const hsize_t dims[2] = {rows, cols};
  const int rank = cols ? 2 : 1;
  const hsize_t row_bytes = sizeof(T) * std::max<hsize_t>(cols, 1);
  const hsize_t chunk_rows = rows * row_bytes >= kCompressBytes ? std::min(rows, std::max<hsize_t>(1, kChunkBytes / row_bytes)) : 0;
  hid_t space = H5Screate_simple(rank, dims, nullptr);
  hid_t dcpl = dataset_plist(rank, chunk_rows, cols);
  hid_t d = H5Dcreate2(loc, name.c_str(), native_type<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  check(d, "create " + name);
  describe(d);
  if (rows > 0) check(H5Dwrite(d, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
  H5Dclose(d), H5Sclose(space);
}

/// True when dataset `path` of `file` holds exactly the values v.
template <class T>
bool holds(hid_t file, const std::string& path, const std::vector<T>& v) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) return false;
  hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t s = H5Dget_space(d);
  const bool same_size = H5Sget_simple_extent_npoints(s) == static_cast<hssize_t>(v.size());
  std::vector<T> old(same_size ? v.size() : 0);
  const bool read = same_size && (v.empty() || H5Dread(d, native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, old.data()) >= 0);
  H5Sclose(s), H5Dclose(d);
  return read && old == v;
}

/// Write v as g/name, or, where the previous snapshot `prev` holds the same values, a hard link to its
/// dataset, so per-ball constants and bond ends are stored once and again only when they change.
template <class T>
void write_or_link(hid_t file, hid_t g, const std::string& prev, const std::string& name, const std::vector<T>& v,
                   hsize_t cols) {
  const hsize_t rows = cols ? v.size() / cols : v.size();
  if (prev.empty() || !holds(file, prev + "/" + name, v)) return write_array(g, name, v.data(), rows, cols);
  ensure_groups(g, name);
  check(H5Lcreate_hard(file, (prev + "/" + name).c_str(), g, name.c_str(), H5P_DEFAULT, H5P_DEFAULT), "link " + name);
}

void write_vec3s(hid_t loc, const std::string& name, const std::vector<Vec3>& v) {
  std::vector<double> flat(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) flat[3 * i + c] = v[i][c];
  write_array(loc, name, flat.data(), v.size(), 3);
}

void write_provenance(hid_t file, const Scene& scene) {
  hid_t g = create_group(file, "/provenance");
  attr_string(g, "scene_text", scene.text);
  attr_string(g, "scene_path", scene.path);
  attr_number(g, "seed", static_cast<std::int64_t>(scene.seed));
  attr_string(g, "solver_version", solver_version());
  attr_string(g, "git_commit", git_commit());
  char when[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  attr_string(g, "created_utc", when);
  H5Gclose(g);
}

void attr_vec3(hid_t loc, const char* name, const Vec3& v) {
  const hsize_t n = 3;
  hid_t space = H5Screate_simple(1, &n, nullptr);
  hid_t a = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()), name);
  H5Aclose(a), H5Sclose(space);
}

/// What the receivers' records are: /receivers (sample interval, count) and each /receivers/NAME (its
/// ball, where it was asked for and where the ball was, units); /receivers/NAME/time links /receivers/time.
void write_receiver_attributes(hid_t file, const Simulation& sim) {
  if (!sim.receivers.on()) return;
  hid_t g = H5Gopen2(file, "/receivers", H5P_DEFAULT);
  attr_number(g, "sample_interval", sim.dt * static_cast<double>(sim.receivers.interval));
  attr_number(g, "interval_steps", sim.receivers.interval);
  attr_number(g, "count", static_cast<std::int64_t>(sim.receivers.list.size()));
  attr_string(g, "units_time", "s");
  attr_string(g, "time_base", "midpoint t - dt/2 of every interval_steps-th step (fixed dt)");
  H5Gclose(g);
  for (const Receiver& r : sim.receivers.list) {
    const std::string path = "/receivers/" + r.name;
    hid_t rg = H5Gopen2(file, path.c_str(), H5P_DEFAULT);
    attr_number(rg, "ball", static_cast<std::int64_t>(r.ball));
    attr_vec3(rg, "position", r.x0);
    attr_vec3(rg, "requested_position", r.requested);
    attr_string(rg, "array", r.array);
    attr_string(rg, "units_velocity", "m/s");
    if (r.displacement) attr_string(rg, "units_displacement", "m");
    check(H5Lcreate_hard(file, "/receivers/time", rg, "time", H5P_DEFAULT, H5P_DEFAULT), "link " + path + "/time");
    H5Gclose(rg);
  }
}

Channel make_channel(const std::string& path, int cols, bool integer) {
  Channel c;
  c.path = path, c.cols = cols, c.integer = integer;
  return c;
}

void put3(double* v, const Vec3& x) { v[0] = x.x(), v[1] = x.y(), v[2] = x.z(); }

/// The columns of /cracks, in dataset order: each writes its `cols` values of one crack.
struct CrackColumn {
  const char* name;
  int cols;
  bool integer;
  void (*get)(const Crack&, double*);
};
constexpr CrackColumn kCrackColumns[] = {
    {"step", 1, true, [](const Crack& c, double* v) { v[0] = static_cast<double>(c.step); }},
    {"time", 1, false, [](const Crack& c, double* v) { v[0] = c.time; }},
    {"position", 3, false, [](const Crack& c, double* v) { put3(v, c.x); }},
    {"normal", 3, false, [](const Crack& c, double* v) { put3(v, c.n); }},
    {"radius", 1, false, [](const Crack& c, double* v) { v[0] = c.R; }},
    {"balls", 2, true, [](const Crack& c, double* v) { v[0] = static_cast<double>(c.a), v[1] = static_cast<double>(c.b); }},
    {"mode", 1, true, [](const Crack& c, double* v) { v[0] = static_cast<double>(c.mode); }},
    {"sigma", 1, false, [](const Crack& c, double* v) { v[0] = c.sigma; }},
    {"tau", 1, false, [](const Crack& c, double* v) { v[0] = c.tau; }},
    {"Fn", 1, false, [](const Crack& c, double* v) { v[0] = c.Fn; }},
    {"Fs", 1, false, [](const Crack& c, double* v) { v[0] = c.Fs; }},
    {"Mt", 1, false, [](const Crack& c, double* v) { v[0] = c.Mt; }},
    {"Mb", 1, false, [](const Crack& c, double* v) { v[0] = c.Mb; }},
    {"energy", 1, false, [](const Crack& c, double* v) { v[0] = c.energy; }},
};

/// The columns of the event catalogues, in dataset order: their names in /events (of cracks) and in
/// /slip_events (of slips, which have no modes nor a measurement sphere; nullptr: not there).
struct EventColumn {
  const char* crack_name;
  const char* slip_name;
  int cols;
  bool integer;
  void (*get)(const AEEvent&, double*);
};
constexpr EventColumn kEventColumns[] = {
    {"t_start", "t_start", 1, false, [](const AEEvent& e, double* v) { v[0] = e.t_start; }},
    {"t_end", "t_end", 1, false, [](const AEEvent& e, double* v) { v[0] = e.t_end; }},
    {"step", "step", 1, true, [](const AEEvent& e, double* v) { v[0] = static_cast<double>(e.step_start); }},
    {"location", "location", 3, false, [](const AEEvent& e, double* v) { put3(v, e.location); }},
    {"tensor", "tensor", 6, false, [](const AEEvent& e, double* v) { std::copy(e.tensor.begin(), e.tensor.end(), v); }},
    {"M0", "M0", 1, false, [](const AEEvent& e, double* v) { v[0] = e.M0; }},
    {"Mw", "Mw", 1, false, [](const AEEvent& e, double* v) { v[0] = e.Mw; }},
    {"cracks", "slips", 1, true, [](const AEEvent& e, double* v) { v[0] = static_cast<double>(e.cracks); }},
    {"tension", nullptr, 1, true, [](const AEEvent& e, double* v) { v[0] = static_cast<double>(e.tension); }},
    {"shear", nullptr, 1, true, [](const AEEvent& e, double* v) { v[0] = static_cast<double>(e.shear); }},
    {"kinetic_energy", "kinetic_energy", 1, false, [](const AEEvent& e, double* v) { v[0] = e.kinetic_whole; }},
    {"kinetic_energy_per_crack", "kinetic_energy_per_slip", 1, false,
     [](const AEEvent& e, double* v) { v[0] = e.kinetic_per_crack; }},
    {"kinetic_energy_sphere", nullptr, 1, false, [](const AEEvent& e, double* v) { v[0] = e.kinetic_sphere; }},
    {"kanamori_energy", "kanamori_energy", 1, false, [](const AEEvent& e, double* v) { v[0] = e.kanamori; }},
    {"kinetic_energy_once", "kinetic_energy_once", 1, false, [](const AEEvent& e, double* v) { v[0] = e.kinetic_once; }},
    {"kinetic_energy_sphere_once", nullptr, 1, false, [](const AEEvent& e, double* v) { v[0] = e.kinetic_sphere_once; }},
};

constexpr int kMaxColumns = 6;  // the widest column's values (the tensor's)
template <class Table>
constexpr bool fits(const Table& table) {
  for (const auto& c : table)
    if (c.cols > kMaxColumns) return false;
  return true;
}
static_assert(fits(kCrackColumns) && fits(kEventColumns), "a catalogue column wider than kMaxColumns");

}  // namespace

std::vector<std::string> crack_column_names() {
  std::vector<std::string> out;
  for (const CrackColumn& c : kCrackColumns) out.emplace_back(c.name);
  return out;
}

namespace {

/// The column's name in the catalogue of slips (`slips`) or of cracks.
const char* event_column_name(const EventColumn& c, bool slips) { return slips ? c.slip_name : c.crack_name; }

/// Queue one row on `list`, whose channels are the columns of `table` in order.
template <class Row, class Table, class Included>
void queue_row(std::vector<Channel>& list, const Table& table, const Row& row, Included included) {
  std::size_t k = 0;
  double v[kMaxColumns];
  for (const auto& col : table) {
    if (!included(col)) continue;
    col.get(row, v);
    auto& b = list[k++].buf;
    b.insert(b.end(), v, v + col.cols);
  }
}

}  // namespace

OutputFile::~OutputFile() {
  try {
    close();
  } catch (...) {
  }
}

void OutputFile::define_channels(const Scene& scene, Simulation& sim) {
  history_.clear();
  cracks_.clear();
  events_.clear();
  slip_events_.clear();
  auto h = [&](const std::string& p, int cols = 1, bool integer = false) { history_.push_back(make_channel("/history/" + p, cols, integer)); };
  h("step", 1, true);
  h("time"), h("dt"), h("kinetic_energy"), h("unbalanced_ratio");
  h("contacts", 1, true), h("bonds", 1, true), h("cracks", 1, true);
  for (const Wall& w : sim.walls) {
    const std::string b = "walls/" + w.name + "/";
    h(b + "point", 3), h(b + "force", 3), h(b + "stress"), h(b + "radius"), h(b + "contacts", 1, true);
    if (w.slow.on) h(b + "speed_factor");
  }
  if (sim.energy.on) {
    for (const char* e : {"boundary_work", "body_work", "kinetic", "contact_strain", "bond_strain", "friction", "damping",
                          "bond_break", "lost_contact", "residual"})
      h(std::string("energy/") + e);
    if (sim.quiet.on()) h("energy/quiet_boundary");
    if (sim.energy.zone.on) {
      for (const char* z : {"friction", "slip", "rolling"}) h(std::string("energy/joint_zone/") + z);
      h("energy/joint_zone/contacts", 1, true), h("energy/joint_zone/slipping", 1, true);
      if (sim.slip_events.on) h("energy/joint_zone/fast_slip"), h("energy/joint_zone/slip_vector", 3), h("energy/joint_zone/fast_slip_vector", 3);
    }
  }
  group_bits_.clear();
  for (const std::string& g : scene.output.history_groups) {
    group_bits_.push_back(sim.group_bit(g));
    h("groups/" + g + "/mean_position", 3), h("groups/" + g + "/mean_radial_distance");
  }
  crack_column_on_.clear();
  for (const CrackColumn& c : kCrackColumns) {
    const auto& on = scene.output.crack_columns;
    crack_column_on_.push_back(std::find(on.begin(), on.end(), c.name) != on.end());
    if (crack_column_on_.back()) cracks_.push_back(make_channel(std::string("/cracks/") + c.name, c.cols, c.integer));
  }
  receivers_.clear();
  if (sim.receivers.on()) {
    receivers_.push_back(make_channel("/receivers/time", 1, false));
    for (const Receiver& r : sim.receivers.list) {
      receivers_.push_back(make_channel("/receivers/" + r.name + "/velocity", 3, false));
      if (r.displacement) receivers_.push_back(make_channel("/receivers/" + r.name + "/displacement", 3, false));
    }
    for (std::size_t k = 1; k < receivers_.size(); ++k)  // the time stays float64
      receivers_[k].float32 = scene.output.receiver_float32;
  }
  // The catalogues: /events of cracks, /slip_events of slips.
  const auto catalogue = [&](std::vector<Channel>& list, const std::string& group, bool slips) {
    for (const EventColumn& c : kEventColumns)
      if (const char* name = event_column_name(c, slips)) list.push_back(make_channel(group + name, c.cols, c.integer));
  };
  if (sim.ae.on) catalogue(events_, "/events/", false);
  if (sim.slip_events.on) catalogue(slip_events_, "/slip_events/", true);
}

void OutputFile::open_channels() {
  for (auto* list : {&history_, &cracks_, &events_, &slip_events_, &receivers_})
    for (Channel& ch : *list) {
      ensure_groups(file_, ch.path);
      hid_t type = ch.integer ? H5T_NATIVE_INT64 : ch.float32 ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
      // Extendable channels are always compressed: their final size is not known here.
      if (H5Lexists(file_, ch.path.c_str(), H5P_DEFAULT) > 0) {
        ch.id = H5Dopen2(file_, ch.path.c_str(), H5P_DEFAULT);
      } else {
        hsize_t dims[2] = {0, static_cast<hsize_t>(ch.cols)};
        hsize_t maxd[2] = {H5S_UNLIMITED, static_cast<hsize_t>(ch.cols)};
        const int rank = ch.cols > 1 ? 2 : 1;
        hid_t space = H5Screate_simple(rank, dims, maxd);
        hid_t plist = dataset_plist(rank, kChannelChunkRows, static_cast<hsize_t>(ch.cols));
        ch.id = H5Dcreate2(file_, ch.path.c_str(), type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
        H5Pclose(plist), H5Sclose(space);
        check(ch.id, "create " + ch.path);
        describe(ch.id);
      }
      check(ch.id, "open " + ch.path);
    }
}

namespace {
/// A new HDF5 file in the 1.8 format, whose attributes may exceed 64 KiB (a long scene_text);
/// `what` names it in the error.
hid_t create_hdf5(const std::string& path, const std::string& what) {
  quiet_hdf5();
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) throw InputError("output error: cannot create " + what);
  return f;
}
}  // namespace

void OutputFile::create(const std::string& path, const Scene& scene, Simulation& sim) {
  close();
  path_ = path;
  file_ = create_hdf5(path, quote(path));
  write_provenance(file_, scene);
  attr_string(file_, "status", "running");
  std::vector<std::int64_t> grp(sim.group_names.size());
  hid_t g = create_group(file_, "/groups");
  for (std::size_t k = 0; k < sim.group_names.size(); ++k) attr_number(g, sim.group_names[k].c_str(), static_cast<std::int64_t>(1) << k);
  H5Gclose(g);
  define_channels(scene, sim);
  open_channels();
  write_receiver_attributes(file_, sim);
  snapshots_ = 0;
  cracks_seen_ = 0;
  flush();
}

void OutputFile::reopen(const std::string& path, const Scene& scene, Simulation& sim, std::int64_t history_rows,
                        std::int64_t crack_rows, std::int64_t event_rows, std::int64_t slip_event_rows,
                        std::int64_t snapshots) {
  close();
  quiet_hdf5();
  path_ = path;
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0) throw InputError("restart error: cannot open output " + quote(path) + " for appending");
  define_channels(scene, sim);
  open_channels();
  for (auto* list : {&history_, &cracks_, &events_, &slip_events_, &receivers_}) {
    const std::int64_t rows = list == &history_       ? history_rows
                              : list == &cracks_      ? crack_rows
                              : list == &events_      ? event_rows
                              : list == &slip_events_ ? slip_event_rows
                                                      : sim.receivers.rows(sim.step);
    for (Channel& ch : *list) {
      hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(ch.cols)};
      check(H5Dset_extent(ch.id, dims), "truncate " + ch.path);
      ch.rows = rows;
    }
  }
  for (std::int64_t k = snapshots;; ++k) {  // drop snapshots taken after the checkpoint
    char name[64];
    std::snprintf(name, sizeof name, "/snapshots/%06lld", static_cast<long long>(k));
    if (H5Lexists(file_, "/snapshots", H5P_DEFAULT) <= 0 || H5Lexists(file_, name, H5P_DEFAULT) <= 0) break;
    H5Ldelete(file_, name, H5P_DEFAULT);
  }
  snapshots_ = snapshots;
  cracks_seen_ = 0;
  attr_string(file_, "status", "running");
  flush();
}

void OutputFile::history_row(const Simulation& sim) {
  std::size_t k = 0;
  auto put = [&](double v) { history_[k++].buf.push_back(v); };
  auto put3 = [&](const Vec3& v) {
    auto& b = history_[k++].buf;
    b.insert(b.end(), {v.x(), v.y(), v.z()});
  };
  put(static_cast<double>(sim.step));
  put(sim.time), put(sim.dt), put(sim.kinetic_energy()), put(sim.unbalanced_ratio());
  put(static_cast<double>(sim.n_contacts)), put(static_cast<double>(sim.n_bonds_intact));
  put(static_cast<double>(sim.crack_offset + static_cast<std::int64_t>(sim.cracks.size())));
  for (const Wall& w : sim.walls) {
    put3(w.point), put3(w.force), put(w.stress), put(w.radius), put(static_cast<double>(w.n_contacts));
    if (w.slow.on) put(w.slow.now);
  }
  if (sim.energy.on) {
    const EnergyLedger& e = sim.energy;
    put(e.boundary), put(e.body), put(e.kinetic), put(e.contact_strain), put(e.bond_strain), put(e.friction);
    put(e.damping), put(e.bond_break), put(e.lost_contact), put(e.residual());
    if (sim.quiet.on()) put(e.quiet);
    if (e.zone.on) {
      put(e.zone.friction), put(e.zone.slip), put(e.zone.rolling);
      put(static_cast<double>(e.zone.contacts)), put(static_cast<double>(e.zone.slipping));
      if (sim.slip_events.on) put(e.zone.fast_slip), put3(e.zone.slip_vector), put3(e.zone.fast_slip_vector);
    }
  }
  for (std::uint32_t bit : group_bits_) {  // mean position and distance from the z axis
    Vec3 mean = Vec3::Zero();
    double rho = 0.0;
    std::int64_t count = 0;
    for (std::size_t i = 0; i < sim.balls.size(); ++i)
      if (sim.balls.groups[i] & bit) mean += sim.balls.x[i], rho += sim.balls.x[i].head<2>().norm(), ++count;
    const double inv = count ? 1.0 / static_cast<double>(count) : 0.0;
    put3(mean * inv), put(rho * inv);
  }
}

void OutputFile::receiver_row(const Simulation& sim) {
  const double h = sim.dt_last, t = sim.time - 0.5 * h;  // the midpoint of the step just made
  std::size_t k = 0;
  receivers_[k++].buf.push_back(t);
  for (const Receiver& r : sim.receivers.list) {
    const Vec3& v = sim.balls.v[r.ball];
    auto& b = receivers_[k++].buf;
    b.insert(b.end(), {v.x(), v.y(), v.z()});
    if (r.displacement) {
      const Vec3 u = sim.balls.x[r.ball] - 0.5 * h * v - r.x0;  // x(t - dt/2) = x(t) - v dt/2
      auto& d = receivers_[k++].buf;
      d.insert(d.end(), {u.x(), u.y(), u.z()});
    }
  }
}

void OutputFile::collect_cracks(Simulation& sim) {
  const auto queue = [](std::vector<Channel>& list, std::vector<AEEvent>& closed, bool slips) {
    for (const AEEvent& ev : closed)
      queue_row(list, kEventColumns, ev, [slips](const EventColumn& c) { return event_column_name(c, slips) != nullptr; });
    closed.clear();
  };
  queue(events_, sim.ae.closed, false);
  queue(slip_events_, sim.slip_events.closed, true);
  for (; cracks_seen_ < sim.cracks.size(); ++cracks_seen_)
    queue_row(cracks_, kCrackColumns, sim.cracks[cracks_seen_],
              [this](const CrackColumn& c) { return crack_column_on_[&c - kCrackColumns] != 0; });
}

void OutputFile::ensure_room(std::uint64_t bytes) const {
  // twice the raw bytes (compression can expand random data) and 256 KiB for the metadata rewritten
  const std::uint64_t need = 2 * bytes + (1u << 18);
  struct statvfs fs;
  const std::string dir = std::filesystem::absolute(path_).parent_path().string();
  if (statvfs(dir.c_str(), &fs) == 0 && static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize < need)
    throw OutputError("cannot write " + quote(path_) + ": " + std::strerror(ENOSPC) + " (" +
                      std::to_string(static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize) + " bytes free, " +
                      std::to_string(need) + " wanted); it keeps everything up to its last flush");
  struct rlimit lim;
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  if (getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY && (ec || size + need > lim.rlim_cur))
    throw OutputError("cannot write " + quote(path_) + ": " + std::strerror(EFBIG) + " (the file-size limit is " +
                      std::to_string(lim.rlim_cur) + " bytes); it keeps everything up to its last flush");
}

void OutputFile::flush() {
  if (file_ < 0) return;
  std::uint64_t bytes = 0;
  for (auto* list : {&history_, &cracks_, &events_, &slip_events_, &receivers_})
    for (const Channel& ch : *list) bytes += 8 * ch.buf.size();
  ensure_room(bytes);
  errno = 0;
  for (auto* list : {&history_, &cracks_, &events_, &slip_events_, &receivers_})
    for (Channel& ch : *list) {
      const hsize_t add = ch.buf.size() / ch.cols;
      if (add == 0) continue;
      const int rank = ch.cols > 1 ? 2 : 1;
      hsize_t dims[2] = {static_cast<hsize_t>(ch.rows) + add, static_cast<hsize_t>(ch.cols)};
      check(H5Dset_extent(ch.id, dims), "extend " + ch.path);
      hid_t fspace = H5Dget_space(ch.id);
      hsize_t start[2] = {static_cast<hsize_t>(ch.rows), 0}, count[2] = {add, static_cast<hsize_t>(ch.cols)};
      H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
      hid_t mspace = H5Screate_simple(rank, count, nullptr);
      if (ch.integer) {
        std::vector<std::int64_t> iv(ch.buf.begin(), ch.buf.end());
        check(H5Dwrite(ch.id, H5T_NATIVE_INT64, mspace, fspace, H5P_DEFAULT, iv.data()), "write " + ch.path);
      } else {
        check(H5Dwrite(ch.id, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, ch.buf.data()), "write " + ch.path);
      }
      H5Sclose(mspace), H5Sclose(fspace);
      ch.rows += static_cast<std::int64_t>(add);
      ch.buf.clear();
    }
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
}

std::int64_t OutputFile::history_rows() const { return history_.empty() ? 0 : history_[0].rows; }
std::int64_t OutputFile::crack_rows() const { return cracks_.empty() ? 0 : cracks_[0].rows; }
std::int64_t OutputFile::event_rows() const { return events_.empty() ? 0 : events_[0].rows; }
std::int64_t OutputFile::slip_event_rows() const { return slip_events_.empty() ? 0 : slip_events_[0].rows; }

std::int64_t OutputFile::snapshot(const Simulation& sim) {
  ensure_room(8 * (15 * sim.balls.size() + 4 * sim.bonds.size()));  // the ball and bond arrays of a snapshot
  errno = 0;
  char name[64];
  std::snprintf(name, sizeof name, "/snapshots/%06lld", static_cast<long long>(snapshots_));
  ensure_groups(file_, std::string(name) + "/x");
  hid_t g = H5Gopen2(file_, name, H5P_DEFAULT);
  attr_number(g, "step", sim.step);
  attr_number(g, "time", sim.time);
  const Balls& b = sim.balls;
  write_vec3s(g, "position", b.x);
  write_vec3s(g, "velocity", b.v);
  write_vec3s(g, "spin", b.w);
  write_vec3s(g, "force", b.f);
  char prev[64] = "";
  if (snapshots_ > 0) std::snprintf(prev, sizeof prev, "/snapshots/%06lld", static_cast<long long>(snapshots_ - 1));
  write_or_link(file_, g, prev, "radius", b.R, 0);
  write_or_link(file_, g, prev, "group", std::vector<std::int64_t>(b.groups.begin(), b.groups.end()), 0);
  write_or_link(file_, g, prev, "fixed", std::vector<std::int8_t>(b.fixed.begin(), b.fixed.end()), 0);
  std::vector<std::int64_t> ends(2 * sim.bonds.size());
  std::vector<std::int8_t> intact(sim.bonds.size());
  std::vector<double> fn(sim.bonds.size());
  for (std::size_t k = 0; k < sim.bonds.size(); ++k) {
    ends[2 * k] = sim.bonds[k].a, ends[2 * k + 1] = sim.bonds[k].b;
    intact[k] = static_cast<std::int8_t>(sim.bonds[k].intact);
    fn[k] = sim.bonds[k].Fn;
  }
  write_or_link(file_, g, prev, "bonds/balls", ends, 2);
  write_array(g, "bonds/intact", intact.data(), sim.bonds.size(), 0);
  write_array(g, "bonds/normal_force", fn.data(), sim.bonds.size(), 0);
  H5Gclose(g);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
  return snapshots_++;
}

void OutputFile::set_status(const std::string& status) {
  if (file_ < 0) return;
  attr_string(file_, "status", status);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
}

void OutputFile::write_genesis(const PackingReport& r) {
  hid_t g = create_group(file_, "/genesis");
  attr_number(g, "balls", r.balls);
  attr_number(g, "porosity_packed", r.porosity_packed);
  attr_number(g, "porosity", r.porosity);
  attr_number(g, "mean_stress", r.mean_stress);
  attr_number(g, "stress_iterations", static_cast<std::int64_t>(r.stress_iterations));
  attr_number(g, "floaters_initial", r.floaters_initial);
  attr_number(g, "floaters_final", r.floaters_final);
  attr_number(g, "unbalanced_ratio", r.unbalanced_ratio);
  if (r.reduced) {  // genesis step 4, porosity reduction (thesis 4.4)
    attr_number(g, "porosity_before_insertion", r.porosity_before_insertion);
    attr_number(g, "porosity_after_insertion", r.porosity_after_insertion);
    attr_number(g, "inserted", r.inserted);
    attr_number(g, "insertion_attempts", r.insertion_attempts);
    attr_number(g, "floaters_after_insertion", r.floaters_after_insertion);
    attr_number(g, "floaters_locked", r.floaters_locked);
    attr_number(g, "inserted_r_max_in_larger_voids", r.filled_large);
    attr_number(g, "rejected_near_contact", r.rejected.near_contact);
    attr_number(g, "rejected_inside_ball", r.rejected.inside_ball);
    attr_number(g, "rejected_beyond_wall", r.rejected.beyond_wall);
    attr_number(g, "rejected_too_small", r.rejected.too_small);
    attr_number(g, "rejected_too_large", r.rejected.too_large);
  }
  H5Gclose(g);
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
}

void OutputFile::set_attribute(const std::string& name, const std::string& value) {
  if (file_ < 0) return;
  attr_string(file_, name.c_str(), value);
}

void OutputFile::set_provenance(const std::string& name, double value) {
  if (file_ < 0) return;
  hid_t g = H5Gopen2(file_, "/provenance", H5P_DEFAULT);
  check(g, "open /provenance");
  attr_number(g, name.c_str(), value);
  H5Gclose(g);
}

void OutputFile::close() {
  if (file_ < 0) return;
  flush();
  for (auto* list : {&history_, &cracks_, &events_, &slip_events_, &receivers_})
    for (Channel& ch : *list)
      if (ch.id >= 0) H5Dclose(ch.id), ch.id = -1;
  H5Fclose(file_);
  file_ = -1;
}

void write_sample(const std::string& path, const Scene& scene, const Simulation& sim) {
  const std::string tmp = path + ".tmp";
  hid_t f = create_hdf5(tmp, "sample " + quote(path));
  try {
    write_provenance(f, scene);
    const Balls& b = sim.balls;
    write_vec3s(f, "/balls/position", b.x);
    write_array(f, "/balls/radius", b.R.data(), b.size(), 0);
    std::vector<std::int64_t> grp(b.groups.begin(), b.groups.end());
    write_array(f, "/balls/group", grp.data(), b.size(), 0);
    std::vector<std::int64_t> ends;
    for (const ParallelBond& pb : sim.bonds)
      if (pb.intact) ends.push_back(pb.a), ends.push_back(pb.b);
    write_array(f, "/bonds/balls", ends.data(), ends.size() / 2, 2);
  } catch (...) {  // no half-written .tmp left behind
    H5Fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  H5Fclose(f);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp);
}

namespace {

/// Keeps HDF5 from printing its error stack while a sample file is probed; errors are ours to word.
struct QuietHdf5 {
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  QuietHdf5() { H5Eget_auto2(H5E_DEFAULT, &func, &data), H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

/// Sample files above this many balls are refused before anything is allocated.
constexpr hsize_t kMaxSampleBalls = kMaxBalls;

/// Read numeric dataset `name` of shape (n) (cols 0) or (n, cols), checked before allocating.
std::vector<double> read_checked(hid_t f, const std::string& where, const char* name, hsize_t cols) {
  const std::string what = where + ": dataset " + name;
  if (H5Lexists(f, "/balls", H5P_DEFAULT) <= 0 || H5Lexists(f, name, H5P_DEFAULT) <= 0)
    throw InputError(where + " has no dataset " + name);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d < 0) throw InputError(what + " is not a dataset");
  hid_t type = H5Dget_type(d), space = H5Dget_space(d);
  const H5T_class_t kind = H5Tget_class(type);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[H5S_MAX_RANK] = {};
  if (rank > 0) H5Sget_simple_extent_dims(space, dims, nullptr);
  const hsize_t storage = H5Dget_storage_size(d);
  H5Tclose(type), H5Sclose(space);
  auto refuse = [&](const std::string& why) {
    H5Dclose(d);
    throw InputError(what + " " + why);
  };
  if (kind != H5T_FLOAT && kind != H5T_INTEGER) refuse("does not hold numbers");
  std::string shape = "(";
  for (int k = 0; k < rank; ++k) shape += (k ? ", " : "") + std::to_string(dims[k]);
  shape += rank == 1 ? ",)" : ")";
  if (rank != (cols ? 2 : 1) || (cols && dims[1] != cols))
    refuse("has shape " + shape + "; " + (cols ? "(n, " + std::to_string(cols) + ")" : std::string("(n,)")) + " expected");
  if (dims[0] > kMaxSampleBalls) refuse("declares " + std::to_string(dims[0]) + " balls; at most " + std::to_string(kMaxSampleBalls));
  if (dims[0] > 0 && storage == 0) refuse("declares " + std::to_string(dims[0]) + " rows but holds no data");
  std::vector<double> out(dims[0] * std::max<hsize_t>(cols, 1));
  if (!out.empty() && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) refuse("cannot be read");
  H5Dclose(d);
  return out;
}

}  // namespace

namespace {

std::string read_string_attr(hid_t loc, const char* name) {
  if (H5Aexists(loc, name) <= 0) return "";
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t type = H5Aget_type(a);
  std::string value;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {
    char* text = nullptr;  // variable length: the present files
    hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    if (H5Aread(a, mem, &text) >= 0 && text) value = text;
    if (text) H5free_memory(text);
    H5Tclose(mem);
  } else if (H5Tget_class(type) == H5T_STRING) {  // fixed length: files written before
    value.resize(H5Tget_size(type));
    if (H5Aread(a, type, value.data()) < 0) value.clear();
    value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  }
  H5Tclose(type), H5Aclose(a);
  return value;
}

}  // namespace

ExistingOutput probe_output(const std::string& path) {
  ExistingOutput e;
  std::error_code ec;
  e.exists = std::filesystem::exists(path, ec);
  if (!e.exists) return e;
  QuietHdf5 quiet;
  hid_t f = std::filesystem::is_regular_file(path, ec) ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
  if (f < 0) return e;
  if (H5Lexists(f, "/provenance", H5P_DEFAULT) > 0) {
    hid_t g = H5Gopen2(f, "/provenance", H5P_DEFAULT);
    e.ours = g >= 0 && H5Aexists(g, "scene_text") > 0;
    if (e.ours) e.scene_text = read_string_attr(g, "scene_text");
    if (g >= 0) H5Gclose(g);
  }
  e.status = read_string_attr(f, "status");
  H5Fclose(f);
  return e;
}

void read_sample(const std::string& path, std::vector<Vec3>& x, std::vector<double>& R) {
  const std::string where = "scene error: balls.file = " + quote(path);
  QuietHdf5 quiet;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(where + " cannot be opened as an HDF5 file");
  std::vector<double> pos;
  try {
    pos = read_checked(f, where, "/balls/position", 3);
    R = read_checked(f, where, "/balls/radius", 0);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  if (pos.size() != 3 * R.size())
    throw InputError(where + ": /balls/position has " + std::to_string(pos.size() / 3) + " rows and /balls/radius " +
                     std::to_string(R.size()) + "; one row per ball expected in both");
  if (R.empty()) throw InputError(where + " holds no balls");
  x.resize(R.size());
  for (std::size_t i = 0; i < R.size(); ++i) {
    x[i] = Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    if (!x[i].allFinite()) throw InputError(where + ": ball " + std::to_string(i) + " has a position that is not finite");
    if (!(R[i] > 0.0) || !std::isfinite(R[i]))
      throw InputError(where + ": ball " + std::to_string(i) + " has radius " + number_text(R[i]) + "; a finite radius > 0 is required");
  }
}

}  // namespace bpm

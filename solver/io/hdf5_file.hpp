// SPDX-License-Identifier: MIT
// HDF5 output (layout in docs/output.md): provenance, time histories, the crack
// catalogue, receiver records and ball snapshots. Rows are buffered and appended to chunked, compressed, extendable datasets;
// flush() writes them and calls H5Fflush, so a killed run leaves a file h5py opens, holding
// everything up to its last flush.
#pragma once
#include <hdf5.h>

#include <string>
#include <vector>

#include "genesis/packing.hpp"
#include "sim/simulation.hpp"

namespace bpm {

struct Scene;

/// An extendable dataset of `cols` columns (1: a vector) with buffered rows.
struct Channel {
  std::string path;
  int cols = 1;
  bool integer = false;
  bool float32 = false;     ///< stored as float32 (written from the doubles of buf)
  std::vector<double> buf;  ///< pending values, row-major
  hid_t id = -1;
  std::int64_t rows = 0;    ///< rows on disk
};

class OutputFile {
 public:
  OutputFile() = default;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  /// Create (truncate) the file and write provenance; define the history channels for sim's walls.
  void create(const std::string& path, const Scene& scene, Simulation& sim);
  /// Reopen after a restart, cutting every channel back to the rows recorded at the checkpoint.
  void reopen(const std::string& path, const Scene& scene, Simulation& sim, std::int64_t history_rows,
              std::int64_t crack_rows, std::int64_t event_rows, std::int64_t slip_event_rows, std::int64_t snapshots);

  void history_row(const Simulation& sim);
  /// A sample of every receiver (velocity, displacement where asked) at the midpoint of the last step.
  void receiver_row(const Simulation& sim);
  /// Queue the cracks sim has logged since the last call, and the acoustic-emission and slip events closed.
  void collect_cracks(Simulation& sim);
  /// Write a ball snapshot group /snapshots/NNNNNN now (and return its index).
  std::int64_t snapshot(const Simulation& sim);
  void flush();
  void set_status(const std::string& status);
  void set_attribute(const std::string& name, const std::string& value);
  /// A number of /provenance that differs between two runs of one scene (the run's wall time).
  void set_provenance(const std::string& name, double value);
  /// Genesis results as attributes of /genesis.
  void write_genesis(const PackingReport& r);
  void close();

  std::int64_t history_rows() const;
  std::int64_t crack_rows() const;
  std::int64_t event_rows() const;
  std::int64_t slip_event_rows() const;
  std::int64_t snapshots() const { return snapshots_; }

 private:
  hid_t file_ = -1;
  std::vector<Channel> history_, cracks_, events_, slip_events_, receivers_;
  std::int64_t snapshots_ = 0;
  std::size_t cracks_seen_ = 0;  ///< entries of sim.cracks already queued
  std::vector<std::uint32_t> group_bits_;  ///< groups with history channels
  std::vector<std::uint8_t> crack_column_on_;  ///< per kCrackColumns entry: written (output.crack_columns)
  std::string path_;
  /// Refuse, before writing, a write of about `bytes` that the file system or the file-size limit could
  /// not hold: a write that fails half-way leaves an HDF5 file that no longer opens (libhdf5 1.10).
  void ensure_room(std::uint64_t bytes) const;
  void define_channels(const Scene& scene, Simulation& sim);
  void open_channels();
};

/// What an existing file at an output path is: absent, not a bpm file, or a bpm run or sample file
/// (HDF5 with /provenance) of the scene text `scene_text`, with its root `status` ("" for a sample).
struct ExistingOutput {
  bool exists = false;
  bool ours = false;
  std::string scene_text, status;
};
ExistingOutput probe_output(const std::string& path);

/// The datasets of /cracks the solver can write, in their order (output.crack_columns names some of them).
std::vector<std::string> crack_column_names();

/// Write a sample file: balls (position, radius, group) and bonds, with provenance.
void write_sample(const std::string& path, const Scene& scene, const Simulation& sim);
/// Read ball positions and radii from a sample or output file (/balls/position, /balls/radius), checking
/// shapes, types, the declared size (before allocating) and that every value is finite; InputError otherwise.
void read_sample(const std::string& path, std::vector<Vec3>& x, std::vector<double>& R);

}  // namespace bpm

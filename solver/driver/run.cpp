// SPDX-License-Identifier: MIT
#include "driver/run.hpp"

#include "driver/build.hpp"
#include "lab/stop_rule.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <utility>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "core/every.hpp"
#include "core/memory.hpp"
#include "core/text.hpp"
#include "io/hdf5_file.hpp"

namespace bpm {

namespace {

// Checkpoint formats, newest first: version 9 holds the state with the slip events (state layout 5) and the
// slip-event catalogue's row count among the output counters; version 8 the state with the acoustic-emission
// clustering rule and its open events' source radii and durations (layout 4), and like all from 5 on, it
// ends with a checksum of all that precedes it; version 7 the state with the joint zone's sums (layout 3); version 6 the state with
// receivers, sources and the quiet boundary (layout 2); version 5 the older state (layout 1) with the
// checksum, version 4 the same without it. Genesis checkpoints: version 5, 4, 3, 2 and 1 likewise,
// version 6 layout 4 with the genesis report's insertion counts (PackingReport from filled_large on), and
// version 7 the same with layout 5. All are read.
struct CheckpointFormat {
  char magic[8];
  bool summed;
  int layout;              ///< Simulation::load_state's layout
  std::size_t report = 0;  ///< genesis: bytes of the PackingReport it holds (a prefix of today's)
  std::size_t counters = 0;  ///< run: bytes of the OutputCounters it holds (a prefix of today's)
};
/// A genesis checkpoint's PackingReport up to format 5: the fields before filled_large, the 120 bytes
/// those formats wrote (a field added before filled_large would misread them: this stops the build).
constexpr std::size_t kReportV5 = offsetof(PackingReport, filled_large);
static_assert(kReportV5 == 120, "genesis checkpoints of formats 1-5 hold 120 bytes of PackingReport");
struct OutputCounters {
  std::int64_t history_rows = 0, crack_rows = 0, event_rows = 0, snapshots = 0;
  std::int64_t slip_event_rows = 0;  ///< (from format 9 on)
};
/// A checkpoint's OutputCounters up to format 8: the fields before slip_event_rows.
constexpr std::size_t kCountersV8 = offsetof(OutputCounters, slip_event_rows);
static_assert(kCountersV8 == 32, "checkpoints of formats 4-8 hold 32 bytes of OutputCounters");
constexpr CheckpointFormat kFormats[] = {{{'B', 'P', 'M', 'C', 'K', 'P', 'T', '9'}, true, 5, 0, sizeof(OutputCounters)},
                                         {{'B', 'P', 'M', 'C', 'K', 'P', 'T', '8'}, true, 4, 0, kCountersV8},
                                         {{'B', 'P', 'M', 'C', 'K', 'P', 'T', '7'}, true, 3, 0, kCountersV8},
                                         {{'B', 'P', 'M', 'C', 'K', 'P', 'T', '6'}, true, 2, 0, kCountersV8},
                                         {{'B', 'P', 'M', 'C', 'K', 'P', 'T', '5'}, true, 1, 0, kCountersV8},
                                         {{'B', 'P', 'M', 'C', 'K', 'P', 'T', '4'}, false, 1, 0, kCountersV8}};
constexpr CheckpointFormat kGenesisFormats[] = {{{'B', 'P', 'M', 'G', 'E', 'N', 'C', '7'}, true, 5, sizeof(PackingReport)},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '6'}, true, 4, sizeof(PackingReport)},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '5'}, true, 4, kReportV5},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '4'}, true, 3, kReportV5},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '3'}, true, 2, kReportV5},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '2'}, true, 1, kReportV5},
                                                {{'B', 'P', 'M', 'G', 'E', 'N', 'C', '1'}, false, 1, kReportV5}};

/// A testing hook's way out of a genesis, as if the process were killed after a stage.
struct GenesisAbandoned {};



/// Wall time of a run over all its processes: the earlier ones up to their last checkpoint (carried
/// in the checkpoint) plus this one's.
struct RunClock {
  using clock = std::chrono::steady_clock;
  clock::time_point start = clock::now();
  double earlier = 0.0;  ///< [s] of earlier processes, read from the checkpoint resumed
  double process() const { return std::chrono::duration<double>(clock::now() - start).count(); }
  double total() const { return earlier + process(); }
};

/// Write `bytes` to `path` and fsync it; a failure names the file and the system's reason.
void write_durably(const std::string& path, const std::string& bytes, const char* kind) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  std::size_t done = 0;
  while (fd >= 0 && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  const int err = fd < 0 || done < bytes.size() || ::fsync(fd) != 0 ? errno : 0;
  if (fd >= 0) ::close(fd);
  if (err != 0 || done < bytes.size()) {
    std::filesystem::remove(path);
    throw OutputError(std::string("cannot write ") + kind + " " + quote(path) + ": " + std::strerror(err ? err : EIO));
  }
}

/// Write a checkpoint file (`kind` names it in messages): magic, scene hash, what `body` writes, the
/// run's wall time so far [s], then the FNV-1a checksum of all of that; written to a temporary file,
/// fsynced and renamed over the old one, so a kill or a full disk leaves the old or the new file.
template <class Body>
void write_checkpoint_file(const std::string& path, const char (&magic)[8], std::uint64_t hash, const char* kind,
                           const RunClock& wall, Body body) {
  std::ostringstream o(std::ios::binary);
  o.write(magic, sizeof magic);
  o.write(reinterpret_cast<const char*>(&hash), sizeof hash);
  body(o);
  const double seconds = wall.total();
  o.write(reinterpret_cast<const char*>(&seconds), sizeof seconds);
  std::string bytes = o.str();
  const std::uint64_t sum = text_hash(bytes);
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  const std::string tmp = path + ".tmp";
  write_durably(tmp, bytes, kind);
  std::filesystem::rename(tmp, path);
}

/// A checkpoint file's body after checking its magic (one of `formats`; `found` gets that one), its
/// checksum where the format has one and its scene hash; InputError otherwise.
template <std::size_t N>
std::istringstream read_checkpoint_file(const std::string& path, const CheckpointFormat (&formats)[N], std::uint64_t hash,
                                        const std::string& kind, const CheckpointFormat*& found) {
  std::ifstream in(path, std::ios::binary);
  const bool opened = static_cast<bool>(in);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string again = "; delete it or run with --fresh";
  const CheckpointFormat* format = nullptr;
  for (const CheckpointFormat& f : formats)
    if (!format && bytes.size() >= 8 && bytes.compare(0, 8, f.magic, 8) == 0) format = &f;
  if (!opened || bytes.size() < 16 || !format)
    throw InputError("restart error: " + quote(path) + " is not a " + kind + " of this bpm version" + again);
  found = format;
  if (format->summed) {
    std::uint64_t sum = 0;
    if (bytes.size() >= 24) std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
    bytes.resize(bytes.size() - sizeof sum);
    if (bytes.size() < 16 || text_hash(bytes) != sum)
      throw InputError("restart error: " + kind + " " + quote(path) + " is corrupt (its checksum does not match)" + again);
  }
  std::uint64_t h = 0;
  std::memcpy(&h, bytes.data() + 8, sizeof h);
  if (h != hash) throw InputError("restart error: " + kind + " " + quote(path) + " was written for a different scene text" + again);
  std::istringstream body(std::move(bytes), std::ios::binary);
  body.seekg(16);  // past the magic and the scene hash
  return body;
}

/// The wall time that ends a checkpoint read up to it; 0 where an older file has none.
double read_wall_time(std::istream& in) {
  double seconds = 0.0;
  return in.read(reinterpret_cast<char*>(&seconds), sizeof seconds) ? seconds : 0.0;
}

void save_checkpoint(const std::string& path, std::uint64_t hash, const Simulation& sim, const OutputCounters& c,
                     const std::vector<StopRule>& stops, const RunClock& wall) {
  write_checkpoint_file(path, kFormats[0].magic, hash, "checkpoint", wall, [&](std::ostream& o) {
    o.write(reinterpret_cast<const char*>(&c), sizeof c);
    sim.save_state(o);
    for (const StopRule& r : stops) o.write(reinterpret_cast<const char*>(&r.peak), sizeof r.peak),
                                   o.write(reinterpret_cast<const char*>(&r.h0), sizeof r.h0);
  });
}

OutputCounters load_checkpoint(const std::string& path, std::uint64_t hash, Simulation& sim,
                               std::vector<StopRule>& stops, RunClock& wall) {
  const CheckpointFormat* format = nullptr;
  std::istringstream in = read_checkpoint_file(path, kFormats, hash, "checkpoint", format);
  OutputCounters c;  // the fields an older format lacks stay zero
  in.read(reinterpret_cast<char*>(&c), static_cast<std::streamsize>(format->counters));
  sim.load_state(in, format->layout);
  for (StopRule& r : stops) in.read(reinterpret_cast<char*>(&r.peak), sizeof r.peak), in.read(reinterpret_cast<char*>(&r.h0), sizeof r.h0);
  if (!in) throw InputError("restart error: checkpoint " + quote(path) + " is truncated");
  wall.earlier = read_wall_time(in);
  return c;
}

/// Genesis checkpoints at `path`: written atomically at the end of each stage, read back when
/// the file exists (and was written for the same scene text).
GenesisCheckpoint genesis_checkpoint(const std::string& path, std::uint64_t hash, int abandon_at, int& saves,
                                     RunClock& wall) {
  GenesisCheckpoint ck;
  ck.save = [=, &saves, &wall](const GenesisStage& st, const Simulation& sim) {
    write_checkpoint_file(path, kGenesisFormats[0].magic, hash, "genesis checkpoint", wall, [&](std::ostream& o) {
      o.write(reinterpret_cast<const char*>(&st.stage), sizeof st.stage);
      o.write(reinterpret_cast<const char*>(&st.round), sizeof st.round);
      o.write(reinterpret_cast<const char*>(&st.rep), sizeof st.rep);
      const std::uint64_t n = st.floaters.size();
      o.write(reinterpret_cast<const char*>(&n), sizeof n);
      o.write(reinterpret_cast<const char*>(st.floaters.data()), static_cast<std::streamsize>(n * sizeof(Index)));
      sim.save_state(o);
    });
    if (++saves == abandon_at) throw GenesisAbandoned{};
  };
  ck.load = [=, &wall](GenesisStage& st, Simulation& sim) {
    if (!std::filesystem::exists(path)) return false;
    const CheckpointFormat* format = nullptr;
    std::istringstream in = read_checkpoint_file(path, kGenesisFormats, hash, "genesis checkpoint", format);
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&st.stage), sizeof st.stage);
    in.read(reinterpret_cast<char*>(&st.round), sizeof st.round);
    st.rep = PackingReport{};  // the fields a format before 6 lacks stay zero (only step 4 sets them)
    in.read(reinterpret_cast<char*>(&st.rep), static_cast<std::streamsize>(format->report));
    in.read(reinterpret_cast<char*>(&n), sizeof n);
    if (!in || n > (1ULL << 40)) throw InputError("restart error: genesis checkpoint " + quote(path) + " is truncated");
    st.floaters.resize(n);
    in.read(reinterpret_cast<char*>(st.floaters.data()), static_cast<std::streamsize>(n * sizeof(Index)));
    sim.load_state(in, format->layout);
    if (!in) throw InputError("restart error: genesis checkpoint " + quote(path) + " is truncated");
    wall.earlier = read_wall_time(in);
    return true;
  };
  return ck;
}

std::string duration_text(double s) {
  char buf[64];
  if (!std::isfinite(s)) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

bool finished(const Scene& s, const Simulation& sim) {
  return (s.steps > 0 && sim.step >= s.steps) || (s.duration > 0.0 && sim.time >= s.duration);
}

/// Fraction of the run done: the furthest of its step bound, its time bound and its axial-strain stop
/// rules (a post-peak rule cannot be foreseen and does not count).
double fraction_done(const Scene& s, const Simulation& sim, const std::vector<StopRule>& stops) {
  double f = 0.0;
  if (s.steps > 0) f = std::max(f, static_cast<double>(sim.step) / static_cast<double>(s.steps));
  if (s.duration > 0.0) f = std::max(f, sim.time / s.duration);
  return std::min(std::max(f, stop_fraction(stops, sim)), 1.0);
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

/// An output may not be an input, and an existing file there is replaced only when it is a bpm file
/// of this scene (or with --fresh). Throws InputError naming the key and the file, before anything is written.
void check_output_paths(const Scene& scene, const RunOptions& options) {
  std::vector<std::pair<std::string, std::string>> inputs = {{"the scene file", scene.path}};
  if (scene.balls.kind == BallSource::Kind::File) inputs.push_back({"balls.file", scene.balls.file});
  std::vector<std::pair<std::string, std::string>> outputs = {{"output.file", scene.output.file}};
  if (!scene.output.sample.empty()) outputs.push_back({"output.sample", scene.output.sample});
  for (const auto& [key, path] : outputs) {
    for (const auto& [what, input] : inputs)
      if (same_file(path, input))
        throw InputError("scene error: " + key + " = " + quote(path) + " is " + what + "; an output may not overwrite an input");
    const ExistingOutput e = probe_output(path);
    if (!e.exists || options.fresh) continue;
    if (!e.ours)
      throw InputError("output error: " + key + " = " + quote(path) + " exists and is not a bpm output; it is left as it is "
                       "(choose another " + key + ", or run with --fresh to replace it)");
    if (e.scene_text != scene.text)
      throw InputError("output error: " + key + " = " + quote(path) + " holds a run of another scene text; it is left as it is "
                       "(run with --fresh to replace it)");
  }
  if (outputs.size() > 1 && same_file(outputs[0].second, outputs[1].second))
    throw InputError("scene error: output.sample = " + quote(scene.output.sample) + " is output.file");
}

/// While it lives, SIGINT and SIGTERM go to `handler`; the former handlers come back after.
class OnSignal {
 public:
  explicit OnSignal(void (*handler)(int)) {
    struct sigaction sa = {};
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_), sigaction(SIGTERM, &sa, &old_term_);
  }
  ~OnSignal() { sigaction(SIGINT, &old_int_, nullptr), sigaction(SIGTERM, &old_term_, nullptr); }
  OnSignal(const OnSignal&) = delete;
  OnSignal& operator=(const OnSignal&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

/// While cycling, SIGINT and SIGTERM only set g_signal: the cycle loop then finishes its step, flushes,
/// checkpoints and stops (docs/output.md).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void note_signal(int sig) { g_signal = sig; }

/// During a genesis, whose stages checkpoint only as they end, SIGINT and SIGTERM end the process at once,
/// with a run's interrupted status (130, 143) and a message: the stages finished are in the genesis
/// checkpoint, and the same command resumes after the last of them, doing the one under way again.
/// Nothing else is open then (the output file is created after the genesis); a checkpoint being written
/// is written to a temporary file first, so the last one stays whole.
std::string g_genesis_note[2];  ///< the message for SIGINT, SIGTERM: made before the handler is installed
extern "C" void exit_in_genesis(int sig) {
  const std::string& m = g_genesis_note[sig == SIGINT ? 0 : 1];
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, m.data(), m.size());  // async-signal-safe
  _exit(128 + sig);
}
void write_genesis_note(const std::string& checkpoint) {
  for (int k = 0; k < 2; ++k)
    g_genesis_note[k] = std::string("\ninterrupted by ") + (k == 0 ? "SIGINT" : "SIGTERM") +
                        " during the genesis: `bpm run` of the scene (without --fresh) resumes after its last finished"
                        " stage (" + quote(checkpoint) + "), or starts it again if none has finished\n";
}

/// An advisory lock on OUTPUT.lock, held while this process writes the output: a second run of
/// the same output is refused at once, before it touches anything.
class OutputLock {
 public:
  explicit OutputLock(const std::string& output) : path_(output + ".lock") {
    fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError("output error: cannot create " + quote(path_) + ": " + std::strerror(errno) + " (output.file's folder must exist)");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError("output error: " + quote(output) + " is being written by another bpm process (it holds " + quote(path_) + ")");
    }
  }
  ~OutputLock() { ::close(fd_); }
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

/// run.threads, capped at the processors this process may use (a note says so): results are the
/// same for any thread count, and more threads than processors only cost (libgomp may fail to make them).
void set_threads(int threads) {
  if (threads <= 0) return;
  const int procs = omp_get_num_procs();
  if (threads > procs)
    std::fprintf(stderr, "note: run.threads = %d is more than the %d processors this process may use; running %d threads\n",
                 threads, procs, procs);
  omp_set_num_threads(std::min(threads, procs));
}

}  // namespace

void check_output_folders(const Scene& scene) {
  for (const auto& [key, path] : {std::pair<std::string, std::string>{"output.file", scene.output.file},
                                  {"output.sample", scene.output.sample}}) {
    if (path.empty()) continue;
    const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
    if (!std::filesystem::is_directory(dir))
      throw InputError("output error: " + key + " = " + quote(path) + ": its folder " + quote(dir.string()) + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0)
      throw InputError("output error: " + key + " = " + quote(path) + ": its folder " + quote(dir.string()) +
                       " may not be written (" + std::strerror(errno) + ")");
  }
}

std::string checkpoint_path(const Scene& scene) { return scene.output.file + ".ckpt"; }
std::string genesis_checkpoint_path(const Scene& scene) { return scene.output.file + ".genesis.ckpt"; }

RunResult run_scene(const Scene& scene, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  set_threads(scene.threads);
  RunClock wall;
  const std::string ckpt = checkpoint_path(scene);
  const std::uint64_t hash = text_hash(scene.text);
  RunResult result;
  check_output_folders(scene);
  const OutputLock lock(scene.output.file);
  check_output_paths(scene, options);
  if (!options.fresh && !std::filesystem::exists(ckpt) && !std::filesystem::exists(genesis_checkpoint_path(scene)) &&
      probe_output(scene.output.file).status == "complete") {
    result.complete = result.already_complete = true;  // a finished run is kept, not run again (nor a rerun's genesis left)
    return result;
  }
  Simulation sim;
  OutputFile out;
  std::vector<StopRule> stops = scene.stops;
  std::string stop_reason = "end of run";
  const bool resume = !options.fresh && std::filesystem::exists(ckpt) && std::filesystem::exists(scene.output.file);
  if (resume) {
    sim.walls = scene.walls;  // static wall and joint data; the dynamic part comes from the checkpoint
    sim.joints = scene.joints;
    sim.contact = scene.contact, sim.bond = scene.bond, sim.damping = scene.damping;
    sim.gravity = scene.gravity, sim.timestep = scene.timestep;
    if (scene.joint_zone) sim.energy.zone.on = true, sim.energy.zone.region = *scene.joint_zone;  // its sums: the checkpoint's
    const OutputCounters c = load_checkpoint(ckpt, hash, sim, stops, wall);
    out.reopen(scene.output.file, scene, sim, c.history_rows, c.crack_rows, c.event_rows, c.slip_event_rows, c.snapshots);
    result.resumed = true;
    if (scene.output.progress) std::fprintf(stderr, "resuming %s from step %lld\n", scene.path.c_str(), static_cast<long long>(sim.step));
  } else {
    std::filesystem::remove(ckpt);
    const std::string gckpt = genesis_checkpoint_path(scene);
    if (options.fresh) std::filesystem::remove(gckpt);
    int saves = 0;
    PackingReport genesis;
    try {
      std::optional<OnSignal> on_signal;  // a packing only: a sample file or ball list is read at once
      if (scene.balls.kind == BallSource::Kind::Packing) write_genesis_note(gckpt), on_signal.emplace(exit_in_genesis);
      genesis = build_simulation(scene, sim, genesis_checkpoint(gckpt, hash, options.abandon_genesis_at, saves, wall));
    } catch (const GenesisAbandoned&) {
      result.wall_seconds = wall.total();
      return result;  // as if killed after a genesis stage: its checkpoint kept
    }
    out.create(scene.output.file, scene, sim);
    if (scene.balls.kind == BallSource::Kind::Packing) out.write_genesis(genesis);
    for (StopRule& r : stops)
      if (r.kind == StopRule::Kind::AxialStrain) r.h0 = platen_gap(sim, r);
    out.history_row(sim);
    if (scene.output.end_snapshots) out.snapshot(sim);
  }
  const bool tty = isatty(fileno(stderr));
  Every flush_due(scene.output.flush_seconds), progress_due(scene.output.progress_period());
  const std::int64_t step_at_start = sim.step;
  const double f_at_start = fraction_done(scene, sim, stops);
  const auto cycle_start = clock::now();
  g_signal = 0;
  const OnSignal on_signal(note_signal);
  try {
    bool stopped = false;
    while (!stopped && !finished(scene, sim)) {
      const double t_before = sim.time;
      sim.cycle();
      const std::int64_t s = sim.step;
      for (StopRule& r : stops) stopped = stop_reached(r, sim, stop_reason) || stopped;
      if (s % 100 == 0) sim.check_finite(), sim.check_walls_hold(), sim.check_energy();
      if (s % scene.output.history_interval == 0) out.history_row(sim);
      if (sim.receivers.due(s)) out.receiver_row(sim);
      out.collect_cracks(sim);
      bool snap = scene.output.snapshot_interval > 0 && s % scene.output.snapshot_interval == 0;
      for (double t : scene.output.snapshot_times) snap = snap || (t_before < t && t <= sim.time);
      if (snap) out.snapshot(sim);
      const auto now = clock::now();
      if (flush_due.due(now)) out.flush();
      if (scene.output.checkpoint_interval > 0 && s % scene.output.checkpoint_interval == 0) {
        out.flush();
        save_checkpoint(ckpt, hash, sim, {out.history_rows(), out.crack_rows(), out.event_rows(), out.snapshots(), out.slip_event_rows()}, stops,
                        wall);
      }
      if (progress_due.due(now)) {
        const double el = std::chrono::duration<double>(now - cycle_start).count();
        const double rate = static_cast<double>(s - step_at_start) / std::max(el, 1e-9);
        const double f = fraction_done(scene, sim, stops);
        const double eta = f > f_at_start ? el * (1.0 - f) / (f - f_at_start) : NAN;
        // done by the step or time bound while a post-peak rule may end the run sooner: the ETA is only a bound
        const bool bound = has_post_peak(stops) && f > stop_fraction(stops, sim);
        std::fprintf(stderr, "%sstep %lld  t = %.4e s  %5.1f %%  %.0f steps/s  ETA %s%s%s%s%s", tty ? "\r" : "",
                     static_cast<long long>(s), sim.time, 100.0 * f, rate, bound ? "at most " : "",
                     duration_text(eta).c_str(), bound ? " (step or time bound)" : "", post_peak_notes(stops, sim).c_str(),
                     tty ? "   " : "\n");
      }
      if (g_signal != 0) {  // interrupted: this step is finished; keep everything up to it
        out.flush();
        if (scene.output.checkpoint_interval > 0)
          save_checkpoint(ckpt, hash, sim, {out.history_rows(), out.crack_rows(), out.event_rows(), out.snapshots(), out.slip_event_rows()},
                          stops, wall);
        out.set_status("interrupted");
        result.steps = s;
        result.time = sim.time;
        result.wall_seconds = wall.total();
        result.signal = g_signal;
        return result;
      }
      if (options.abandon_at >= 0 && s >= options.abandon_at) {
        out.flush();
        result.steps = s;
        result.time = sim.time;
        result.wall_seconds = wall.total();
        return result;  // as if killed: no final rows, checkpoint kept
      }
    }
    sim.check_finite(), sim.check_walls_hold(), sim.check_energy();  // the last steps, since the last check
  } catch (const InstabilityError& e) {
    out.collect_cracks(sim);
    out.flush();
    out.set_status(std::string("failed: ") + e.what());
    throw;
  }
  if (scene.output.progress && tty) std::fprintf(stderr, "\n");
  if (sim.step % scene.output.history_interval != 0) out.history_row(sim);
  sim.ae.close_all(), sim.slip_events.close_all();
  out.collect_cracks(sim);
  if (scene.output.end_snapshots &&
      (scene.output.snapshot_interval == 0 || sim.step % scene.output.snapshot_interval != 0))
    out.snapshot(sim);  // the last state, unless the interval just wrote it
  result.process_seconds = wall.process();
  result.wall_seconds = wall.earlier + result.process_seconds;
  out.set_status("complete");
  out.set_attribute("stop_reason", stop_reason);
  out.set_provenance("wall_seconds", result.wall_seconds);
  result.peak_memory_mib = peak_memory_mib();
  out.set_provenance("peak_memory_MiB", result.peak_memory_mib);
  out.close();
  if (!scene.output.sample.empty()) write_sample(scene.output.sample, scene, sim);
  std::filesystem::remove(ckpt);
  std::filesystem::remove(genesis_checkpoint_path(scene));
  result.steps = sim.step;
  result.time = sim.time;
  result.complete = true;
  return result;
}

}  // namespace bpm

#include "freeflight/app/time_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "freeflight/app/run_state.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/parallel/decomposition.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace fs = std::filesystem;

TimeSeries::TimeSeries(std::string out_dir, std::int64_t resume_after, std::string earlier_dir)
    : m_out(std::move(out_dir)), m_earlier(std::move(earlier_dir)), m_resume(resume_after) {}

io::CsvWriter* TimeSeries::open(const std::string& name, const std::vector<std::string>& columns,
                                const std::string& units) {
  if (parallel::world_rank() != 0) return nullptr;
  const std::string path = (fs::path(m_out) / name).string();
  if (m_resume < 0) {
    m_files.push_back(std::make_unique<io::CsvWriter>(path, columns, units));
  } else {
    const std::string earlier = m_earlier.empty() ? std::string() : (fs::path(m_earlier) / name).string();
    m_files.push_back(std::make_unique<io::CsvWriter>(path, columns, units, m_resume, earlier));
  }
  return m_files.back().get();
}

void TimeSeries::flush() {
  for (auto& f : m_files) f->flush();
}

void TimeSeries::sync() {
  for (auto& f : m_files) f->sync();
}

bool snapshot_due(const config::SnapshotConfig& s, const Clock& clock, std::int64_t n) {
  const bool at_cycle = s.every_cycles > 0 && clock.per_cycle > 0 && n % (clock.per_cycle * s.every_cycles) == 0;
  const bool at_step = s.every_steps > 0 && n % s.every_steps == 0;
  return at_cycle || at_step || (n == clock.steps && (s.every_steps > 0 || s.every_cycles > 0));
}

namespace {

/// "t/T = 1.25" for runs with cycles, "t = 0.5" otherwise (the time in messages).
std::string when(const Clock& k, double t) {
  return k.period > 0 ? fmt::format("t/T = {:.6g}", t / k.period) : fmt::format("t = {:.6g}", t);
}

/// The loop's state between steps: the snapshot series, the last snapshot kept, the timers.
class Loop {
 public:
  Loop(RunKind& kind, const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
       bool other_grid)
      : m_kind(kind), m_c(c), m_d(d), m_clock(kind.clock()), m_blocks(kind.block_list()), m_other_grid(other_grid),
        m_series(out_dir, c.output.snapshots.keep) {}

  int run(const std::string& restart);

 private:
  std::int64_t begin(const std::string& restart);
  std::int64_t renumbered(const io::SnapshotReader& r, const std::string& earlier) const;
  void snapshot(std::int64_t n, double t);
  void check_space(const std::string& path, std::int64_t n) const;
  bool step(std::int64_t n);
  void line(std::int64_t n, double t, double wall0) const;

  RunKind& m_kind;
  const config::CaseConfig& m_c;
  const config::Derived& m_d;
  const Clock m_clock;
  const std::string m_blocks;
  const bool m_other_grid;
  SnapshotSeries m_series;
  std::unique_ptr<TimeSeries> m_csv;
  std::string m_last_snapshot;
  Timers m_timers;
  double m_snapshot_bytes = 0.0;  ///< the largest snapshot written by this run (rank 0)
};

/// A snapshot of another time step (--restart-interpolate): its time as a step of this run, which must
/// be a whole one and before the end; its folder's series count other steps, so another --output is needed.
std::int64_t Loop::renumbered(const io::SnapshotReader& r, const std::string& earlier) const {
  const double t = r.info().time, steps = (t - m_clock.start) / m_clock.dt;
  const auto n = static_cast<std::int64_t>(std::llround(steps));
  const std::string where = fmt::format("--restart {}", r.path());
  if (std::abs(steps - static_cast<double>(n)) > 1e-6) {
    throw core::InputError(fmt::format("{}: its time {:.9g} is not a whole number of this case's steps of {:.9g} "
                                       "(step {:.6g} from time.start)",
                                       where, t, m_clock.dt, steps));
  }
  if (n >= m_clock.steps) {
    throw core::InputError(fmt::format("{}: the snapshot's time is this case's step {} and the case ends at step {}: "
                                       "nothing to continue",
                                       where, n, m_clock.steps));
  }
  std::error_code ec;
  if (fs::equivalent(fs::path(earlier), fs::path(m_series.out_dir()), ec)) {
    throw core::InputError(fmt::format("{}: with another time step the run's steps are counted anew (the snapshot's "
                                       "step {} is this case's step {}); write it to another --output than the "
                                       "snapshot's folder, whose series count the old steps",
                                       where, r.info().step, n));
  }
  core::logger().info("{}: the snapshot's step {} is this case's step {} (t = {:.9g})", where, r.info().step, n, t);
  return n;
}

/// The state at the first step: restored from the snapshot (checked against the case) or fresh.
std::int64_t Loop::begin(const std::string& restart) {
  auto& log = core::logger();
  std::int64_t first = 0;
  std::string earlier;
  if (!restart.empty()) {
    const io::SnapshotReader r(restart);
    check_restart(r, m_c, m_d, m_blocks, m_other_grid);
    first = m_kind.restore(r);
    earlier = fs::path(restart).parent_path().parent_path().string();
    if (m_clock.dt > 0.0 && std::abs(r.info().dt - m_clock.dt) > 1e-12 * m_clock.dt) {
      first = renumbered(r, earlier);
      earlier.clear();  // the earlier rows count other steps: this run's series starts at the restart
    }
    const io::SnapshotInfo& i = r.info();
    log.info("restart from {}: step {}, t = {:.9g}{}, written by {} on {} rank{}", restart, i.step, i.time,
             i.phase.empty() ? "" : fmt::format(", t/T = {:.6g}, phase {}", i.cycle, i.phase), i.code_version,
             i.ranks, i.ranks == 1 ? "" : "s");
    m_last_snapshot = restart;
  } else {
    m_kind.start();
  }
  m_csv = std::make_unique<TimeSeries>(m_series.out_dir(), restart.empty() ? -1 : first, earlier);
  m_kind.open(*m_csv);
  if (restart.empty() && m_clock.row_at_start) m_kind.rows(0, m_clock.start);
  return first;
}

void Loop::snapshot(std::int64_t n, double t) {
  Timers::Scope scope(m_timers, "snapshots");
  m_csv->sync();
  const SnapshotLabel l = m_kind.label(n, t);
  const std::string path = m_series.path(n);
  check_space(path, n);
  std::vector<io::XdmfBlock> xdmf;
  {
    io::SnapshotWriter w(path);
    w.info(snapshot_info(m_c, n, t, m_clock.dt, l.cycle, l.phase, l.time_levels));
    w.attribute("/", "blocks", m_blocks);
    xdmf = m_kind.write_state(w);
    core::crash_point("snapshot_written", n);  // the temporary file complete, not renamed
    w.commit();
  }
  core::crash_point("snapshot_renamed", n);  // in place, not in the index
  m_series.add(n, t, xdmf);
  m_last_snapshot = path;
  if (parallel::world_rank() == 0) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (!ec) m_snapshot_bytes = std::max(m_snapshot_bytes, static_cast<double>(size));
  }
  core::logger().info("snapshot written: {} (step {}, {}{})", path, n, when(m_clock, t),
                      l.phase.empty() ? "" : ", phase " + l.phase);
}

/// A snapshot that cannot fit is refused before HDF5 sees a full disk (which it does not survive in
/// parallel: its collective calls part ways on the rank that fails): the size of the largest written so
/// far, or for the first an estimate from the block list, against what the file system has free.
void Loop::check_space(const std::string& path, std::int64_t n) const {
  double need = m_snapshot_bytes;
  if (need <= 0) {
    double points = 0;
    std::stringstream in(m_blocks);
    for (std::string item; std::getline(in, item, ';');) {
      std::stringstream f(item);
      std::string name;
      double ni = 0, nj = 0, nk = 0;
      if (f >> name >> ni >> nj >> nk) points += ni * nj * nk;
    }
    need = points * (14 * 8 + 1) * 1.1 + (1 << 20);  // 14 double fields and iblank, chunk and header overhead
  }
  int short_of_space = 0;
  double free = 0;
  if (parallel::world_rank() == 0) {
    std::error_code ec;
    const auto info = fs::space(fs::path(path).parent_path(), ec);
    free = ec ? -1.0 : static_cast<double>(info.available);
    short_of_space = !ec && free < need ? 1 : 0;
  }
  if (parallel::max_over_ranks(short_of_space) == 0) return;
  const double MiB = 1024.0 * 1024.0;
  throw core::IoError(fmt::format(
      "no space for snapshot {} ({}): its file system has {:.1f} MiB free and a snapshot takes about {:.1f} MiB; the "
      "run stops here{}; free some space (or lower output.snapshots.keep) and continue with --restart",
      n, path, free / MiB, need / MiB,
      m_last_snapshot.empty() ? "" : fmt::format(" with its last snapshot {} intact", m_last_snapshot)));
}

/// Step n: advance, rows, the line. Returns false when the run is complete early.
bool Loop::step(std::int64_t n) {
  const double t = m_clock.time(n), wall0 = core::wall_seconds();
  bool go_on = true;
  try {
    go_on = m_kind.advance(n, t, m_timers);
  } catch (const core::DivergedError& e) {
    throw core::DivergedError(fmt::format(
        "step {} ({}): {}{}", n, when(m_clock, t), e.what(),
        m_last_snapshot.empty() ? std::string() : "; the last good snapshot is kept: " + m_last_snapshot));
  }
  const bool last = n == m_clock.steps || !go_on;
  {
    Timers::Scope scope(m_timers, "output");
    if (n % m_clock.rows_every == 0 || last) m_kind.rows(n, t);
    if (m_clock.sample_every > 0 && n % m_clock.sample_every == 0 && !last) m_kind.sample(n, t);
  }
  if (n % m_clock.line_every == 0 || last) line(n, t, wall0);
  if (m_clock.per_cycle > 0 && n % m_clock.per_cycle == 0) m_kind.on_cycle_end(n / m_clock.per_cycle, t);
  return go_on;
}

void Loop::line(std::int64_t n, double t, double wall0) const {
  auto& log = core::logger();
  const auto level = m_clock.debug_lines ? spdlog::level::debug : spdlog::level::info;
  if (!log.should_log(level)) return;
  core::KeyValueLine kv;
  m_kind.step_line(n, t, kv);
  kv.add("dt_wall", core::wall_seconds() - wall0, "{:.3f}");
  log.log(level, "{}", kv.str());
}

int Loop::run(const std::string& restart) {
  auto& log = core::logger();
  for (const auto& f : m_series.remove_stale_temporaries()) log.warn("removed {}, left half-written by an interrupted run", f);
  if (restart.empty()) {
    if (const auto old = m_series.remove_earlier_run(); !old.empty()) {
      log.warn("removed {} snapshot(s) of an earlier run from {} ({} to {}): this run starts afresh and replaces its "
               "series (give --restart to continue it instead)",
               old.size(), m_series.out_dir(), std::filesystem::path(old.front()).filename().string(),
               std::filesystem::path(old.back()).filename().string());
    }
  }
  const std::int64_t first = begin(restart);
  log.info("{}", m_kind.banner());
  if (first > 0) log.info("continuing from step {} to step {}", first, m_clock.steps);
  core::Progress progress(std::max<std::int64_t>(m_clock.steps - first, 1), m_c.output.progress_interval_s);
  const double wall0 = core::wall_seconds();
  std::int64_t n = first;
  bool go_on = true;
  while (go_on && n < m_clock.steps) {
    go_on = step(++n);
    const double t = m_clock.time(n);
    const int stopped = parallel::max_over_ranks(core::stop_signal());
    const bool end = n == m_clock.steps || !go_on;
    if (stopped || snapshot_due(m_c.output.snapshots, m_clock, n) || (end && m_clock.snapshot_at_end)) {
      snapshot(n, t);
    }
    if (stopped) {
      m_csv->flush();
      log.warn("stopped by {} after step {} of {} ({}); continue with --restart {}", core::signal_name(stopped), n,
               m_clock.steps, when(m_clock, t), m_series.path(n));
      for (const auto& l : m_timers.report(core::wall_seconds() - wall0)) log.info("{}", l);
      return 0;
    }
    if (auto p = progress.update(n - first, core::wall_seconds() - wall0)) log.info("{}", *p);
  }
  m_csv->flush();
  std::string details;
  {
    Timers::Scope scope(m_timers, "output");
    details = m_kind.finish(n, m_clock.time(n));
    m_csv->flush();
  }
  const double wall = core::wall_seconds() - wall0;
  log.info("done: {} steps in {:.3f} s wall{}", n, wall, details.empty() ? "" : "; " + details);
  // Peak resident memory of every rank (from the OS), in one slot per rank.
  std::vector<double> peaks(static_cast<std::size_t>(parallel::world_size()), 0.0);
  peaks[static_cast<std::size_t>(parallel::world_rank())] = core::peak_resident_bytes();
  parallel::sum_all(peaks.data(), static_cast<int>(peaks.size()));
  const double peak = *std::max_element(peaks.begin(), peaks.end());
  if (peak > 0) log.info("peak resident memory {:.1f} MiB (the largest rank)", peak / (1024.0 * 1024.0));
  if (peak > 0 && peaks.size() > 1) {
    std::string list;
    for (double v : peaks) list += fmt::format("{}{:.1f}", list.empty() ? "" : ", ", v / (1024.0 * 1024.0));
    log.info("peak resident memory per rank: {} MiB", list);
  }
  for (const auto& l : m_timers.report(wall)) log.info("{}", l);
  return 0;
}

}  // namespace

int run_time_loop(RunKind& kind, const config::CaseConfig& c, const config::Derived& d, const std::string& out_dir,
                  const std::string& restart, bool other_grid) {
  Loop loop(kind, c, d, out_dir, other_grid);
  return loop.run(restart);
}

}  // namespace freeflight::app

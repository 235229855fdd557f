#include "freeflight/app/snapshots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/app/cli.hpp"
#include "freeflight/config/loader.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::app {
namespace fs = std::filesystem;

SnapshotSeries::SnapshotSeries(std::string out_dir, std::int64_t keep)
    : m_dir((fs::path(out_dir) / "snapshots").string()), m_out(std::move(out_dir)), m_keep(keep) {}

std::vector<std::string> SnapshotSeries::remove_stale_temporaries() const {
  std::vector<std::string> removed;
  if (parallel::world_rank() != 0) return removed;
  for (const std::string& dir : {m_out, m_dir}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (!e.is_regular_file(ec)) continue;
      const std::string name = e.path().filename().string();
      const auto at = name.rfind(".tmp");
      if (at == std::string::npos) continue;
      const std::string rest = name.substr(at + 4);  // "" or ".PID"
      const bool pid = rest.size() > 1 && rest[0] == '.' &&
                       rest.find_first_not_of("0123456789", 1) == std::string::npos;
      if (!rest.empty() && !pid) continue;
      if (fs::remove(e.path(), ec)) removed.push_back(e.path().string());
    }
  }
  return removed;
}

bool is_snapshot_name(const std::string& name) {
  const bool h5 = name.size() == 20 && name.ends_with(".h5"), xmf = name.size() == 21 && name.ends_with(".xmf");
  return (h5 || xmf) && name.rfind("snapshot_", 0) == 0 &&
         name.substr(9, 8).find_first_not_of("0123456789") == std::string::npos;
}

std::vector<std::string> SnapshotSeries::remove_earlier_run() const {
  std::vector<std::string> removed;
  if (parallel::world_rank() != 0) return removed;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(m_dir, ec)) {
    if (!e.is_regular_file(ec) || !is_snapshot_name(e.path().filename().string())) continue;
    if (fs::remove(e.path(), ec) && e.path().extension() == ".h5") removed.push_back(e.path().string());
  }
  fs::remove(fs::path(m_dir) / "index.csv", ec);
  if (!removed.empty()) fs::remove(fs::path(m_out) / "snapshots.xmf", ec);
  std::sort(removed.begin(), removed.end());
  return removed;
}

std::string SnapshotSeries::path(std::int64_t step) const {
  if (parallel::world_rank() == 0) core::ensure_directory(m_dir);
  parallel::barrier();
  return (fs::path(m_dir) / fmt::format("snapshot_{:08}.h5", step)).string();
}

void SnapshotSeries::add(std::int64_t step, double time, const std::vector<io::XdmfBlock>& blocks) {
  if (parallel::world_rank() != 0) return;
  const std::string h5 = fmt::format("snapshot_{:08}.h5", step);
  core::write_file_atomically((fs::path(m_dir) / fmt::format("snapshot_{:08}.xmf", step)).string(),
                              io::xdmf_snapshot(h5, time, blocks));
  core::crash_point("snapshot_xmf", step);
  // The index: step, time and file of every snapshot of this folder, in step order. Entries after this
  // step are from a run this one restarted before; they are dropped (their files are overwritten or
  // outdated).
  const std::string index = (fs::path(m_dir) / "index.csv").string();
  std::vector<std::pair<std::int64_t, double>> entries;
  {
    std::ifstream in(index);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 's') continue;
      std::stringstream s(line);
      std::string a, b;
      std::getline(s, a, ',');
      std::getline(s, b, ',');
      try {
        const std::int64_t n = std::stoll(a);
        if (n < step) entries.emplace_back(n, std::stod(b));
      } catch (const std::exception&) {
      }
    }
  }
  adopt_orphans(entries, step, blocks);
  entries.emplace_back(step, time);
  std::vector<std::pair<std::int64_t, double>> kept;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto [n, t] = entries[i];
    const fs::path file = fs::path(m_dir) / fmt::format("snapshot_{:08}.h5", n);
    if (i + static_cast<std::size_t>(m_keep) < entries.size()) {
      std::error_code ec;
      fs::remove(file, ec);
      fs::remove(fs::path(file).replace_extension(".xmf"), ec);
      continue;
    }
    if (fs::exists(file)) kept.emplace_back(n, t);
  }
  core::crash_point("snapshot_pruned", step);
  std::string text = "# freeflight snapshots of this folder: step, time (case units), file\nstep,time,file\n";
  std::vector<std::pair<std::string, double>> series;
  for (const auto& [n, t] : kept) {
    text += fmt::format("{},{:.17g},snapshot_{:08}.h5\n", n, t, n);
    series.emplace_back(fmt::format("snapshots/snapshot_{:08}.h5", n), t);
  }
  core::write_file_atomically(index, text);
  core::crash_point("snapshot_indexed", step);
  core::write_file_atomically((fs::path(m_out) / "snapshots.xmf").string(), io::xdmf_series(series, blocks));
}

/// Snapshots of this folder before `step` that the index does not list (a run killed between a
/// snapshot's rename and its index entry): a complete one is listed again (its XDMF written if missing;
/// the same grid as `blocks`) and pruned like the others, a damaged one removed.
void SnapshotSeries::adopt_orphans(std::vector<std::pair<std::int64_t, double>>& entries, std::int64_t step,
                                   const std::vector<io::XdmfBlock>& blocks) const {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(m_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() != 20 || name.rfind("snapshot_", 0) != 0 || name.substr(17) != ".h5") continue;
    if (name.substr(9, 8).find_first_not_of("0123456789") != std::string::npos) continue;
    const std::int64_t n = std::stoll(name.substr(9, 8));
    if (n >= step || std::any_of(entries.begin(), entries.end(), [&](const auto& x) { return x.first == n; })) continue;
    if (const auto t = io::snapshot_time(e.path().string())) {
      entries.emplace_back(n, *t);
      const fs::path xmf = fs::path(e.path()).replace_extension(".xmf");
      if (!fs::exists(xmf)) core::write_file_atomically(xmf.string(), io::xdmf_snapshot(name, *t, blocks));
      core::logger().info("snapshot {} was not in the index (an interrupted run): listed again", e.path().string());
    } else {
      fs::remove(e.path(), ec);
      fs::remove(fs::path(e.path()).replace_extension(".xmf"), ec);
      core::logger().warn("removed {}: a damaged snapshot the index did not list", e.path().string());
    }
  }
  std::sort(entries.begin(), entries.end());
}

std::string block_list(const std::vector<grid::Block>& blocks) {
  std::string s;
  for (std::size_t n = 0; n < blocks.size(); ++n) {
    const grid::Dims d = blocks[n].dims();
    s += fmt::format("{}{} {} {} {}", n ? "; " : "", blocks[n].name(), d.ni, d.nj, d.nk);
  }
  return s;
}

void check_restart(const io::SnapshotReader& r, const config::CaseConfig& c, const config::Derived& d,
                   const std::string& blocks, bool other_grid) {
  const io::SnapshotInfo& s = r.info();
  const std::string where = fmt::format("--restart {}", r.path());
  if (s.case_type != c.case_.type) {
    throw core::InputError(fmt::format("{}: the snapshot is of a '{}' case, this case is a '{}' case", where,
                                       s.case_type, c.case_.type));
  }
  const bool steady = config::time_mode(c) == config::TimeMode::kSteady;
  if (steady != (s.dt == 0.0) && config::case_type(c) == config::CaseType::kFlow) {
    throw core::InputError(fmt::format("{}: the snapshot comes from a {} run and this case is {} (time.mode)", where,
                                       s.dt == 0.0 ? "steady" : "unsteady", steady ? "steady" : "unsteady"));
  }
  const bool other_dt = !steady && std::abs(s.dt - d.dt_case) > 1e-12 * std::max(std::abs(d.dt_case), 1e-300);
  if (other_dt && other_grid) {
    core::logger().info("{}: the snapshot's time step {:.9g} becomes this case's {:.9g}; the first step is BDF1 "
                        "(--restart-interpolate)",
                        where, s.dt, d.dt_case);
  } else if (other_dt) {
    throw core::InputError(fmt::format("{}: the snapshot's time step is {:.17g} and this case's is {:.17g}; a restart "
                                       "keeps the time step (BDF2 uses two equal steps) unless --restart-interpolate, "
                                       "which starts from one time level",
                                       where, s.dt, d.dt_case));
  }
  const std::string stored = r.attribute("/", "blocks");
  if (stored != blocks && other_grid) {
    core::logger().info("{}: the snapshot's grid [{}] is interpolated onto this case's [{}] (--restart-interpolate)",
                        where, stored, blocks);
  } else if (stored != blocks) {
    throw core::InputError(fmt::format("{}: the grid differs from the snapshot's (a restart cannot change the block "
                                       "list or the point counts): the snapshot has [{}], this case [{}]; --restart-interpolate "
                                       "interpolates its flow onto this case's grids",
                                       where, stored, blocks));
  }
  if (!steady && !other_dt && s.step >= d.steps) {
    throw core::InputError(fmt::format("{}: the snapshot is at step {} (t = {:.6g}) and this case ends at step {}: "
                                       "nothing to continue (raise time.end, time.steps or the last phase)",
                                       where, s.step, s.time, d.steps));
  }
}

}  // namespace freeflight::app

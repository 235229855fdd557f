#include "freeflight/app/driver.hpp"
#include "freeflight/app/kinematics_export.hpp"
#include "freeflight/app/modes.hpp"
#include "freeflight/app/trim.hpp"
#include "freeflight/app/run_kinds.hpp"
#include "freeflight/app/snapshots.hpp"
#include "freeflight/app/time_loop.hpp"
#include "freeflight/app/wall_time.hpp"
#include "freeflight/config/options.hpp"
#include "freeflight/app/grids.hpp"
#include "freeflight/grid/plot3d.hpp"
#include "freeflight/io/grid_file.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/core/signals.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "freeflight/config/derived.hpp"
#include "freeflight/config/loader.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/core/progress.hpp"
#include "freeflight/parallel/environment.hpp"
#include "freeflight/version.hpp"

namespace freeflight::app {
namespace {

/// Runs `work` on rank 0 only and makes every rank agree on the outcome: rank 0 rethrows its error,
/// the others throw an error with the same exit code and no message of their own.
template <class F>
void on_root(F&& work) {
  int code = 0;
  std::exception_ptr failure;
  if (parallel::world_rank() == 0) {
    try {
      work();
    } catch (const core::Error& e) {
      code = static_cast<int>(e.code());
      failure = std::current_exception();
    } catch (...) {
      code = static_cast<int>(core::ExitCode::kInternal);
      failure = std::current_exception();
    }
  }
  code = parallel::max_over_ranks(code);
  if (code == 0) return;
  if (failure) std::rethrow_exception(failure);
  throw core::Error(static_cast<core::ExitCode>(code), "");
}

/// The case text, read on rank 0 and broadcast, so every rank parses the same bytes.
config::CaseSource read_source(const std::string& path) {
  config::CaseSource source{path, {}};
  std::string message;
  if (parallel::world_rank() == 0) {
    try {
      source = config::read_case_file(path);
    } catch (const core::InputError& e) {
      message = e.what();
    }
  }
  message = parallel::broadcast_from_root(message);
  if (!message.empty()) throw core::InputError(message);
  source.text = parallel::broadcast_from_root(source.text);
  return source;
}

/// A stop request received during start-up (every rank asks, so all stop together): logged, and the
/// exit code 128 + its number; 0 when none came.
int stopped_during(const char* stage) {
  const int s = parallel::max_over_ranks(core::stop_signal());
  if (s == 0) return 0;
  core::logger().warn("stopped by {} during start-up ({}): nothing was run", core::signal_name(s), stage);
  return 128 + s;
}

/// Empty when the case's memory estimate, split over the ranks, fits what this node has available for
/// each of its ranks (or the system does not say); otherwise what is wrong, for every rank alike.
std::string memory_shortfall(const config::Derived& d) {
  const double per_rank = d.memory_bytes / parallel::world_size() + d.memory_bytes_every_rank;
  const double available = core::available_memory_bytes() / parallel::ranks_on_this_node();
  const bool short_here = available > 0 && per_rank > available;
  if (parallel::max_over_ranks(short_here ? 1 : 0) == 0) return "";
  constexpr double GiB = 1024.0 * 1024.0 * 1024.0;
  return fmt::format("the case needs about {:.1f} GiB per rank ({} points with ghosts over {} rank{}; the dry run's "
                     "estimate) but {} {:.1f} GiB available per rank: use more ranks (or nodes) or coarser grids",
                     per_rank / GiB, d.grid_points_with_ghosts, parallel::world_size(),
                     parallel::world_size() == 1 ? "" : "s", short_here ? "this node has" : "a node has only",
                     available / GiB);
}

/// Whether `name`, at the top of an output folder, is a file freeflight writes there.
bool written_by_a_run(const std::string& name) {
  static const std::set<std::string> files = {
      "case.resolved.yaml", "freeflight.log", "timeseries.csv", "forces.csv", "flow_history.csv", "probes.csv",
      "control.csv", "trim.csv", "trim_cfd.csv", "modes.csv", "modes_open_loop.csv", "kinematics.csv", "grid.h5",
      "grid.xmf", "grid.xyz", "snapshots.xmf"};
  return files.count(name) > 0;
}

/// Removes, by name, what a run wrote into `dir`: the files of written_by_a_run, snapshots/ (its snapshot_N.h5
/// and .xmf, index.csv, half-written *.tmp), lines/*.csv and the CFD trim's cfd_eval_NN/ folders (each a run
/// folder); a folder is removed when nothing else is left in it. A user's own files stay. Returns the files removed.
int remove_run_files(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  auto remove_if = [&](const fs::path& p, bool ours) {
    if (ours && fs::remove(p, ec)) ++removed;
  };
  auto numbered = [](const std::string& s, std::size_t from, std::size_t n) {
    return s.size() >= from + n && s.substr(from, n).find_first_not_of("0123456789") == std::string::npos;
  };
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file(ec)) {
      remove_if(e.path(), written_by_a_run(name) || name.ends_with(".tmp"));
    } else if (e.is_directory(ec) && (name == "snapshots" || name == "lines")) {
      for (const auto& f : fs::directory_iterator(e.path(), ec)) {
        const std::string n = f.path().filename().string();
        const bool ours = name == "lines" ? n.ends_with(".csv")
                                          : is_snapshot_name(n) || n == "index.csv" || n.find(".tmp") != std::string::npos;
        remove_if(f.path(), f.is_regular_file(ec) && ours);
      }
      if (fs::is_empty(e.path(), ec)) fs::remove(e.path(), ec);
    } else if (e.is_directory(ec) && name.size() == 11 && name.rfind("cfd_eval_", 0) == 0 && numbered(name, 9, 2)) {
      removed += remove_run_files(e.path());
      if (fs::is_empty(e.path(), ec)) fs::remove(e.path(), ec);
    }
  }
  return removed;
}

/// The output folder may hold this case's earlier run (continued or rerun) but not another case's: its
/// snapshots and time series would mix. With --overwrite the other run's files go first (not in a dry
/// run, and never the snapshot this run restarts from). Returns false for a dry run that must leave the
/// other run alone (its resolved case included). Rank 0 only (on_root).
bool claim_output_folder(const std::string& out_dir, const config::CaseConfig& cfg, const CliOptions& o) {
  namespace fs = std::filesystem;
  const fs::path resolved = fs::path(out_dir) / "case.resolved.yaml";
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec)) return true;
  std::ifstream in(resolved);
  std::stringstream text;
  text << in.rdbuf();
  const std::string other = config::case_name_in(text.str());
  if (other.empty() || other == cfg.case_.name) return true;
  if (!o.overwrite) {
    throw core::InputError(fmt::format("the output folder {} holds a run of another case, '{}' (its case.resolved.yaml); "
                                       "this case is '{}': choose another --output, or give --overwrite to replace "
                                       "that run",
                                       out_dir, other, cfg.case_.name));
  }
  if (!o.restart.empty()) {
    const fs::path r = fs::weakly_canonical(o.restart, ec), d = fs::weakly_canonical(out_dir, ec);
    if (std::mismatch(d.begin(), d.end(), r.begin(), r.end()).first == d.end()) {
      throw core::InputError(fmt::format("--overwrite would delete the restart snapshot {}: it lies in the output "
                                         "folder {} (another case's run); copy it out first or choose another --output",
                                         o.restart, out_dir));
    }
  }
  if (o.dry_run) {
    core::logger().warn("the output folder {} holds a run of case '{}': a run with --overwrite replaces it; the dry "
                        "run leaves it as it is (no resolved case written)", out_dir, other);
    return false;
  }
  const int removed = remove_run_files(out_dir);
  core::logger().warn("--overwrite: removed the run of case '{}' from {} ({} files; files freeflight does not write "
                      "were left)", other, out_dir, removed);
  return true;
}

/// A restart continues the same physical problem: the snapshot's case had this case's fluid, flier and
/// grid generators (the kinematics, phases, time, numerics, boundary values and prescribed motions may
/// change: tethered -> free is the intended use).
/// --restart-any-case allows the rest, with a warning naming what differs.
void check_same_physics(const io::SnapshotInfo& s, const config::CaseConfig& cfg, const CliOptions& o) {
  if (s.case_type != cfg.case_.type) return;  // the run's own check names the case types
  std::vector<std::string> differ =
      config::differing_keys(s.case_yaml, config::to_yaml(cfg), {"fluid", "flier", "grid"}, {"boundaries", "motion"});
  if (o.restart_interpolate) {  // other grids are what it is for: named, not refused
    const auto grid = std::stable_partition(differ.begin(), differ.end(), [](const std::string& d) { return d.rfind("grid", 0) != 0; });
    for (auto it = grid; it != differ.end(); ++it) core::logger().info("--restart-interpolate: {}", *it);
    differ.erase(grid, differ.end());
  }
  if (differ.empty()) return;
  std::string list;
  for (const auto& d : differ) list += (list.empty() ? "" : "; ") + d;
  const std::string what = fmt::format("--restart {}: the snapshot's case '{}' had another fluid, flier or grid: {} "
                                       "(snapshot's value against this case's)",
                                       o.restart, s.case_name, list);
  if (!o.restart_any_case) {
    throw core::InputError(what + "; give --restart-any-case to continue from it anyway");
  }
  core::logger().warn("{}; continuing as --restart-any-case asks", what);
}

std::string resolved_header(const CliOptions& o) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::string h = fmt::format("# Resolved case: every value this run used, defaults filled in.\n"
                              "# Written by {} on {} from {}\n",
                              version_text(), stamp, o.case_file);
  for (const auto& s : o.sets) h += fmt::format("#   --set {}\n", s);
  if (!o.output.empty()) h += fmt::format("#   --output {}\n", o.output);
  h += "# Rerun exactly with: freeflight case.resolved.yaml\n";
  return h;
}

}  // namespace

int run(const CliOptions& options) {
  auto& log = core::logger();
  if (options.print_case_reference) {
    if (parallel::world_rank() == 0) fmt::print("{}", config::case_reference_markdown());
    return 0;
  }

  std::vector<config::Override> overrides;
  for (const auto& s : options.sets) overrides.push_back(config::parse_override(s));
  if (!options.output.empty()) {
    overrides.push_back(config::string_override("output.directory", options.output, "--output " + options.output));
  }

  core::install_stop_handlers();
  const config::CaseSource source = read_source(options.case_file);
  const config::CaseConfig cfg = config::load_case(source, overrides);
  const config::Derived derived = config::derive(cfg);

  const std::string& out_dir = cfg.output.directory;
  bool write_resolved = true;
  on_root([&] {
    core::ensure_directory(out_dir);
    core::lock_output_folder(out_dir);  // held to the end of the process
    write_resolved = claim_output_folder(out_dir, cfg, options);
    if (write_resolved) core::add_log_file((std::filesystem::path(out_dir) / "freeflight.log").string());
  });
  write_resolved = parallel::broadcast_from_root(write_resolved ? std::string("1") : std::string()) == "1";

  log.info("{} on {} rank{}", version_text(), parallel::world_size(), parallel::world_size() == 1 ? "" : "s");
  log.info("case '{}' ({}) from {}", cfg.case_.name, cfg.case_.type, options.case_file);
  for (const auto& line : config::describe(cfg, derived)) log.info("  {}", line);

  const std::string resolved = (std::filesystem::path(out_dir) / "case.resolved.yaml").string();
  if (write_resolved) {
    on_root([&] { core::write_file_atomically(resolved, resolved_header(options) + config::to_yaml(cfg)); });
    log.info("resolved case written to {}", resolved);
  }

  // What cannot fit is refused before anything is allocated; a dry run says so and skips the grid.
  const std::string shortfall = memory_shortfall(derived);
  if (!shortfall.empty() && !options.dry_run) throw core::InputError(shortfall);
  if (!shortfall.empty()) log.warn("{}; the dry run does not generate the grid", shortfall);

  // The grid: generated and checked in every mode that has one (a bad grid is bad input, exit 2).
  std::vector<grid::Block> blocks;
  if (cfg.grid && shortfall.empty()) {
    const double t0 = core::wall_seconds();
    blocks = build_grids(cfg, derived, std::filesystem::path(options.case_file).parent_path().string());
    const auto quality = check_grids(cfg, derived, blocks);
    for (std::size_t n = 0; n < blocks.size(); ++n) log.info("  grid {}", grid::describe(blocks[n], quality[n]));
    log.info("  grid generated and checked in {:.2f} s", core::wall_seconds() - t0);
  }
  if (const int code = stopped_during("after the grid")) return code;
  if (options.command == Command::kGrid) {
    if (!cfg.grid) {
      throw core::InputError(fmt::format("freeflight grid: the case '{}' has no grid section", options.case_file));
    }
    for (auto& b : blocks)  // a block held as grid lines is written with its points and metrics
      if (b.lines_only()) b = grid::cut(b, {0, 0, 0}, {b.dims().ni, b.dims().nj, b.dims().nk});
    on_root([&] {
      io::write_grid_files(out_dir, "grid", blocks);
      grid::write_plot3d((std::filesystem::path(out_dir) / "grid.xyz").string(), blocks, true);
    });
    log.info("grid written: {0}/grid.xmf (ParaView; data in {0}/grid.h5) and {0}/grid.xyz (binary Plot3D)", out_dir);
    return 0;
  }

  std::int64_t restart_step = 0;
  if (!options.restart.empty()) {
    // Read and verified now (a damaged file is exit 4 before anything runs); checked against the case
    // by the run itself, which knows its blocks.
    const io::SnapshotReader r(options.restart);
    restart_step = r.info().step;
    const double dt = derived.dt_case, dt_snapshot = r.info().dt;
    if (options.restart_interpolate && dt > 0.0 && std::abs(dt_snapshot - dt) > 1e-12 * dt)  // steps counted anew
      restart_step = static_cast<std::int64_t>(std::llround((r.info().time - cfg.time.start) / dt));
    check_same_physics(r.info(), cfg, options);
    log.info("restart snapshot {}: a '{}' case at step {}, t = {:.6g}{}", options.restart, r.info().case_type,
             r.info().step, r.info().time, r.info().phase.empty() ? "" : fmt::format(", phase {}", r.info().phase));
  }

  if (const int code = stopped_during(options.dry_run ? "the dry run" : "after reading the case")) return code;
  if (options.dry_run) {
    if (shortfall.empty()) {
      for (const auto& line : wall_time_forecast(cfg, derived, calibrate_flow_rate(), parallel::world_size(), restart_step))
        log.info("{}", line);
    }
    if (options.restart.empty()) {
      if (const std::string w = release_workflow(cfg, options.case_file); !w.empty()) log.info("{}", w);
    }
    log.info("dry run: the case is valid; nothing was solved");
    return 0;
  }
  if (options.command == Command::kTrim)
    return run_trim(cfg, out_dir, std::filesystem::path(options.case_file).parent_path().string(), options.restart);
  if (options.command == Command::kModes) return run_modes(cfg, out_dir);
  if (options.command == Command::kKinematics) {
    if (config::case_type(cfg) != config::CaseType::kFlier) {
      throw core::InputError(fmt::format("freeflight kinematics needs a flier case; '{}' is a '{}' case",
                                         options.case_file, cfg.case_.type));
    }
    return export_kinematics(cfg, derived, out_dir);
  }
  const std::unique_ptr<RunKind> kind = make_run_kind(cfg, derived, std::move(blocks));  // the run holds the grid now
  if (const int code = stopped_during("setting up the solvers")) return code;
  return run_time_loop(*kind, cfg, derived, out_dir, options.restart, options.restart_interpolate);
}

}  // namespace freeflight::app

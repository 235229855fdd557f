#include "freeflight/app/cli.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>

#include "freeflight/core/logger.hpp"
#include "freeflight/version.hpp"

namespace freeflight::app {

std::string version_text() { return fmt::format("freeflight {} (git {})", kVersion, kGitHash); }

namespace {

/// --restart takes a snapshot file: an empty name or a folder is refused, naming the folder's newest
/// snapshot when it (or its snapshots/ folder) holds any.
std::string restart_file(const std::string& s) {
  namespace fs = std::filesystem;
  if (s.empty()) return "an empty file name";
  std::error_code ec;
  if (!fs::is_directory(s, ec)) return "";
  std::string newest;
  for (const fs::path& dir : {fs::path(s), fs::path(s) / "snapshots"}) {
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with("snapshot_") && e.path().extension() == ".h5" && e.path().string() > newest) {
        newest = e.path().string();
      }
    }
  }
  return fmt::format("'{}' is a folder; give a snapshot file{}", s,
                     newest.empty() ? std::string(" (it holds none)") : fmt::format(", e.g. its newest: {}", newest));
}

/// Options shared by the run and the subcommands.
void add_case_options(CLI::App& app, CliOptions& o) {
  app.add_option("case", o.case_file, "Case file (YAML); keys are documented in docs/case-reference.md")
      ->type_name("CASE.yaml");
  app.add_option("--set", o.sets,
                 "Override a case value, YAML syntax for the value (repeatable), e.g. --set time.steps=20 "
                 "--set flier.inertia=[1,2,3]")
      ->type_name("KEY.PATH=VALUE")
      ->allow_extra_args(false);
  app.add_option("--output", o.output, "Output folder (overrides output.directory)")
      ->type_name("DIR")
      ->check([](const std::string& s) { return s.empty() ? std::string("an empty folder name") : std::string(); });
  app.add_flag("--overwrite", o.overwrite,
               "Replace another case's run in the output folder (its snapshots, CSV and HDF5 files, log and resolved "
               "case); without it such a folder is refused");
  app.add_flag("-q,--quiet", o.quiet, "Print warnings and errors only");
  app.add_option("--log-level", o.log_level, std::string("Log level: ") + core::kLogLevels)
      ->type_name("LEVEL")
      ->capture_default_str();
}

}  // namespace

std::optional<int> parse_cli(int argc, char** argv, CliOptions& o) {
  CLI::App cli{
      "freeflight: 6-DOF free-flight simulation of insect flapping flight (overset pseudo-compressibility "
      "Navier-Stokes coupled to quaternion rigid-body dynamics).\n\n"
      "Typical use: mpirun -n N freeflight CASE.yaml [options]\n"
      "             freeflight kinematics CASE.yaml [options]   (wing kinematics to OUTPUT/kinematics.csv)\n"
      "             freeflight grid CASE.yaml [options]         (grid blocks to OUTPUT/grid.xmf for ParaView)\n"
      "             freeflight trim CASE.yaml [options]         (hover kinematics on the quasi-steady model)\n"
      "             freeflight modes CASE.yaml [options]        (flight modes about that trim)\n"
      "Exit codes: 0 done (also after a stop by SIGTERM, SIGUSR1 or Ctrl-C, with a snapshot), 1 internal error, "
      "2 bad input, 3 diverged, 4 I/O failure, 128 + N stopped by signal N before the run began.",
      "freeflight"};
  add_case_options(cli, o);
  cli.add_flag("--dry-run", o.dry_run,
               "Parse and validate the case, print derived quantities and a memory estimate, write "
               "OUTPUT/case.resolved.yaml, and exit");
  cli.add_option("--restart", o.restart, "Continue from an HDF5 snapshot")->type_name("FILE")->check(restart_file);
  cli.add_flag("--restart-any-case", o.restart_any_case,
               "Continue from a snapshot whose case had another fluid, flier or grid (refused without it; logged)")
      ->needs("--restart");
  cli.add_flag("--restart-interpolate", o.restart_interpolate,
               "Continue from a snapshot of other grids (point counts, extents, blocks) or another time step: its "
               "flow interpolated onto this case's grids, the first step BDF1; other grid keys are then allowed "
               "without --restart-any-case")
      ->needs("--restart");
  cli.add_flag("--print-case-reference", o.print_case_reference,
               "Print the reference of every case key (Markdown) and exit");
  cli.set_version_flag("--version", version_text(), "Print the version and git hash, and exit");
  CLI::App* kin = cli.add_subcommand(
      "kinematics", "Write the wing angles of both wings, their rates and the body-oscillation offset over the "
                    "scheduled cycles to OUTPUT/kinematics.csv (flier cases); plot with scripts/plot_kinematics.py");
  add_case_options(*kin, o);
  CLI::App* grd = cli.add_subcommand(
      "grid", "Generate (or read) the case's grid blocks, check their quality, and write OUTPUT/grid.h5 + grid.xmf "
              "(open the .xmf in ParaView) and OUTPUT/grid.xyz (binary multi-block Plot3D); nothing is solved");
  add_case_options(*grd, o);
  CLI::App* trm = cli.add_subcommand(
      "trim", "Find the amplitude, mean positional angle and ASPA for which the held fly's cycle-mean force and "
              "pitch torque balance its weight at its body angle (flier cases on the quasi-steady model; "
              "OUTPUT/trim.csv; docs/trim.md)");
  add_case_options(*trm, o);
  CLI::App* mod = cli.add_subcommand(
      "modes", "Trim the fly, then the eigenvalues of the cycle-averaged longitudinal and lateral motion about "
               "hover from the stability derivatives, and an open-loop flight that checks the unstable mode's growth "
               "(quasi-steady model; OUTPUT/modes.csv, modes_open_loop.csv; docs/trim.md)");
  add_case_options(*mod, o);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    cli.exit(e);
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    cli.exit(e);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    cli.exit(e);
    return 0;
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "freeflight: error: {}\nRun 'freeflight --help' for the options.\n", e.what());
    return 2;
  }
  if (kin->parsed()) o.command = Command::kKinematics;
  if (grd->parsed()) o.command = Command::kGrid;
  if (trm->parsed()) o.command = Command::kTrim;
  if (mod->parsed()) o.command = Command::kModes;
  if (o.case_file.empty() && !o.print_case_reference) {
    fmt::print(stderr, "freeflight: error: no case file given\nUsage: freeflight CASE.yaml [options]; "
                       "'freeflight --help' lists the options.\n");
    return 2;
  }
  return std::nullopt;
}

}  // namespace freeflight::app

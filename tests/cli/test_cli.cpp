// The executable as a user meets it: exit codes (design.md) and what the messages say.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <vector>
#include <fstream>
#include <sstream>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs freeflight with `args` (shell syntax) and collects its output and exit code.
Result run(const std::string& args) {
  const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(FREEFLIGHT_TEST_TMP) / "cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using freeflight::test::slurp;

const std::string kTethered = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/tethered.yaml";
/// The shipped fly on the coarse demonstration grids (scripts/run-paper.sh --coarse), quiet, no snapshots.
const std::string kCoarseFly =
    " -q --set output.snapshots.every_steps=0 --set 'grid.blocks[0].dims=[25,30,21]' --set 'grid.blocks[1].dims=[17,17,7]'"
    " --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]'";

// Table 3's tethered row in place of the shipped CFD trim's (163.31, 8.61, 49.16 deg), for the measurements made on it.
const std::string kPaperRow = " --set 'kinematics.schedule[0]={cycles: [1, 5], amplitude: 132.5, mean_positional: 8.0, aspa: 50.0}'";

bool contains(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

}  // namespace

TEST(Cli, HelpAndVersion) {
  const Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* opt : {"--dry-run", "--set", "--output", "--restart", "--quiet", "--log-level", "--version"}) {
    EXPECT_TRUE(contains(help, opt)) << opt << "\n" << help.output;
  }
  const Result version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_TRUE(contains(version, "freeflight 0.")) << version.output;
  EXPECT_TRUE(contains(version, "(git ")) << version.output;
}

TEST(Cli, CommandLineErrorsExit2) {
  const Result unknown = run(kTethered + " --no-such-option");
  EXPECT_EQ(unknown.code, 2) << unknown.output;
  EXPECT_TRUE(contains(unknown, "--no-such-option")) << unknown.output;
  const Result none = run("");
  EXPECT_EQ(none.code, 2);
  EXPECT_TRUE(contains(none, "no case file given")) << none.output;
  const Result bad_set = run(kTethered + " --dry-run --set time.steps");
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_TRUE(contains(bad_set, "expected key.path=value")) << bad_set.output;
  const Result level = run(kTethered + " --dry-run --log-level loud");
  EXPECT_EQ(level.code, 2);
  EXPECT_TRUE(contains(level, "unknown level 'loud'")) << level.output;
}

TEST(Cli, WhatIsNotACaseFileExits2WithAMessage) {
  const fs::path dir = scratch("not_a_case");
  std::ofstream(dir / "empty.yaml").close();
  {
    std::ofstream bin(dir / "binary.yaml", std::ios::binary);
    const char bytes[] = {'\x7f', 'E', 'L', 'F', '\0', '\x01', '\xff', '\xfe'};
    bin.write(bytes, sizeof bytes);
  }
  const struct {
    std::string path, message;
  } cases[] = {{(dir / "missing.yaml").string(), "does not exist"},
               {dir.string(), "is a directory, not a case file"},
               {(dir / "empty.yaml").string(), "is empty"},
               {(dir / "binary.yaml").string(), "is not a text file"}};
  for (const auto& c : cases) {
    const Result r = run(c.path + " --dry-run");
    EXPECT_EQ(r.code, 2) << c.path << "\n" << r.output;
    EXPECT_TRUE(contains(r, c.message)) << r.output;
    EXPECT_FALSE(contains(r, "internal error")) << r.output;
  }
}

// Misused options and values, each with its exit code and a message that says what is wrong (issue 43 item 9): a
// restart from what is not a file (exit 4, as for a damaged snapshot; /dev/null had been "no such file"),
// --restart-any-case alone, a --set value of two YAML documents (it had been cut to the first), and time.dt in a
// steady case (it had been ignored): exit 2.
TEST(Cli, MisusedOptionsExitSayingWhatIsWrong) {
  const std::string cavity = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/validation/cavity.yaml";
  const fs::path out = scratch("misused");
  const struct {
    std::string args, message;
    int code;
  } cases[] = {
      {" --restart /dev/null", "--restart /dev/null: not a regular file (a snapshot is an HDF5 file)", 4},
      {" --restart " + (out / "none.h5").string(), "no such file", 4},
      {" --restart-any-case --dry-run", "--restart-any-case requires --restart", 2},
      {" --dry-run --set 'flow.beta=1\n---\n2'", "holds a second YAML document", 2},
      {" --dry-run --set time.dt=0.01", "time.dt is for unsteady runs", 2},
  };
  for (const auto& c : cases) {
    const Result r = run(cavity + c.args + " --output " + (out / "run").string());
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r, c.message)) << c.args << "\n" << r.output;
  }
}

TEST(Cli, MisspeltKeyExits2WithLocationPathAndSuggestion) {
  const fs::path dir = scratch("misspelt");
  std::string text = slurp(kTethered);
  const std::string from = "  steps_per_cycle: 400";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "  stpes_per_cycle: 400");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  std::ofstream(dir / "case.yaml") << text;
  const Result r = run((dir / "case.yaml").string() + " --dry-run --output " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "case.yaml:" + std::to_string(line) +
                              ":3: unknown key 'time.stpes_per_cycle'; did you mean 'time.steps_per_cycle'?"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "case.resolved.yaml"));
}

TEST(Cli, NegativeViscosityExits2NamingTheKey) {
  const Result r = run(kTethered + " --dry-run --set fluid.kinematic_viscosity=-1.5e-5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "fluid.kinematic_viscosity = -1.5e-5: must be > 0")) << r.output;
}

TEST(Cli, DryRunPrintsTable2QuantitiesAndWritesTheResolvedCase) {
  const fs::path out = scratch("dry_run");
  // Table 2's u_ref, Re and k are those of Table 3's tethered amplitude (132.5 deg); the shipped case flies the
  // CFD trim's 163.31 deg.
  const Result paper = run(kTethered + " --dry-run --set kinematics.schedule[0].amplitude=132.5 --output " +
                           (out / "paper").string());
  ASSERT_EQ(paper.code, 0) << paper.output;
  EXPECT_TRUE(contains(paper, "u_ref = 2*Phi*R*f = 2.41 m/s")) << paper.output;
  EXPECT_TRUE(contains(paper, "Re = c_m*u_ref/nu = 129")) << paper.output;
  EXPECT_TRUE(contains(paper, "k = pi*f*c_m/u_ref = 0.23")) << paper.output;
  const Result r = run(kTethered + " --dry-run --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "u_ref = 2*Phi*R*f = 2.97 m/s (2.97012; Phi = 163.31 deg of cycle 1)")) << r.output;
  EXPECT_TRUE(contains(r, "Re = c_m*u_ref/nu = 158")) << r.output;
  EXPECT_TRUE(contains(r, "k = pi*f*c_m/u_ref = 0.18")) << r.output;
  EXPECT_TRUE(contains(r, "memory estimate:")) << r.output;
  ASSERT_TRUE(fs::exists(out / "case.resolved.yaml"));
  const std::string resolved = slurp(out / "case.resolved.yaml");
  EXPECT_NE(resolved.find("steps_per_cycle: 400"), std::string::npos);
  EXPECT_NE(resolved.find("beta: 10"), std::string::npos);  // a default, written out

  // The resolved case reruns to the same resolved case (its own folder included).
  const Result r2 = run((out / "case.resolved.yaml").string() + " --dry-run");
  ASSERT_EQ(r2.code, 0) << r2.output;
  auto body = [](const std::string& s) { return s.substr(s.find("\ncase:")); };
  EXPECT_EQ(body(slurp(out / "case.resolved.yaml")), body(resolved));
}

// The dry run's forecast: steps x sub-iterations x points (the body and wing blocks' 9801 + 2 x 15015
// points four times) over the rate it measured, times the overset factor 1.4, consistent with the
// figures it prints; none without a fluid; the release workflow of a
// free case that starts tethered.
TEST(Cli, DryRunForecastsTheWallTimeAndTheReleaseWorkflow) {
  const fs::path out = scratch("forecast");
  const Result r = run(kTethered + " --dry-run --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string key = "2000 steps x up to 45 sub-iterations x 262908 points (those of body-fitted blocks x 4) at ";
  const std::size_t at = r.output.find(key);
  ASSERT_NE(at, std::string::npos) << r.output;
  const double rate = std::stod(r.output.substr(at + key.size()));
  const std::size_t t = r.output.find("at most about ");
  ASSERT_NE(t, std::string::npos);
  std::istringstream in(r.output.substr(t + 14));
  double value = 0.0;
  std::string unit;
  in >> value >> unit;
  const double seconds = value * (unit == "h" ? 3600.0 : unit == "min" ? 60.0 : 1.0);
  const double expected = 2000.0 * 45 * (262908 + 3 * 39831) * 1.4 / rate;
  EXPECT_NEAR(seconds / expected, 1.0, 0.06) << r.output;  // the printed rate and time are rounded
  EXPECT_GT(rate, 1e5);
  EXPECT_FALSE(contains(r, "released from its tethered phase"));

  const Result none = run(kTethered + " --dry-run --set dynamics.aerodynamics=none --output " + out.string());
  ASSERT_EQ(none.code, 0) << none.output;
  EXPECT_FALSE(contains(none, "estimated wall time")) << none.output;

  const Result free = run(std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/case1.yaml --dry-run --output " +
                          (out / "case1").string());
  ASSERT_EQ(free.code, 0) << free.output;
  EXPECT_TRUE(contains(free, "4800 steps x up to 45 sub-iterations")) << free.output;
  EXPECT_TRUE(contains(free, "released from its tethered phase at t/T = 5 (step 2000)")) << free.output;
  EXPECT_TRUE(contains(free, "--restart <tethered output>/snapshots/snapshot_00002000.h5")) << free.output;
}

// An output folder that holds another case's run is refused (its files untouched) unless --overwrite,
// which removes that run first; a dry run never touches it; the same case may run there again.
TEST(Cli, AnotherCasesOutputFolderIsRefusedUnlessOverwrite) {
  const fs::path out = scratch("claim");
  const std::string fall = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/verification/free_fall.yaml --quiet --output " +
                           out.string();
  ASSERT_EQ(run(fall).code, 0);
  const std::string series = slurp(out / "timeseries.csv");
  const Result other = run(fall + " --set case.name=other");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_TRUE(contains(other, "holds a run of another case, 'free_fall'")) << other.output;
  EXPECT_TRUE(contains(other, "--overwrite")) << other.output;
  EXPECT_NE(slurp(out / "case.resolved.yaml").find("name: free_fall"), std::string::npos);
  EXPECT_EQ(slurp(out / "timeseries.csv"), series);
  EXPECT_EQ(run(fall).code, 0);  // the same case again

  const Result dry = run(fall + " --set case.name=other --overwrite --dry-run");
  EXPECT_EQ(dry.code, 0) << dry.output;
  EXPECT_NE(slurp(out / "case.resolved.yaml").find("name: free_fall"), std::string::npos);

  const Result replaced = run(fall + " --set case.name=other --set time.end=0.01 --overwrite");
  EXPECT_EQ(replaced.code, 0) << replaced.output;
  EXPECT_TRUE(contains(replaced, "removed the run of case 'free_fall'")) << replaced.output;
  EXPECT_NE(slurp(out / "case.resolved.yaml").find("name: other"), std::string::npos);
  EXPECT_NE(slurp(out / "timeseries.csv"), series);
}

// A run owns its output folder (issue 43 item 7): a second run into it, or a dry run that would rewrite its resolved
// case, is refused with exit 2 naming the first run's pid and host; once the first is killed with SIGKILL the
// kernel has dropped its lock and the folder is free.
TEST(Cli, ARunOwnsItsOutputFolderUntilItEndsHoweverItEnds) {
  const fs::path out = scratch("owned");
  const std::string cavity = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/validation/cavity.yaml --output " + out.string();
  const fs::path pid_file = out.parent_path() / "owned.pid";
  ASSERT_EQ(std::system((std::string(FREEFLIGHT_BINARY) + " " + cavity + " -q > /dev/null 2>&1 & echo $! > " +
                         pid_file.string()).c_str()),
            0);
  const std::string lock = (out / ".freeflight.lock").string();
  for (int i = 0; i < 200 && slurp(lock).find("pid ") == std::string::npos; ++i) usleep(50000);
  const std::string holder = slurp(lock);
  const long pid = std::stol(slurp(pid_file));
  ASSERT_NE(holder.find("pid " + std::to_string(pid) + " on host "), std::string::npos) << holder;
  for (const char* how : {"", " --dry-run"}) {
    const Result second = run(cavity + how);
    EXPECT_EQ(second.code, 2) << how << "\n" << second.output;
    EXPECT_TRUE(contains(second, "is in use by another freeflight run (pid " + std::to_string(pid) + " on host "))
        << second.output;
  }
  ASSERT_EQ(kill(static_cast<pid_t>(pid), SIGKILL), 0);
  for (int i = 0; i < 100 && kill(static_cast<pid_t>(pid), 0) == 0; ++i) usleep(50000);
  const Result free_again = run(cavity + " --dry-run");
  EXPECT_EQ(free_again.code, 0) << free_again.output;
}

TEST(Cli, SetOverridesReachTheResolvedCase) {
  const fs::path out = scratch("sweep");
  const Result r = run(kTethered + " --dry-run --output " + out.string() +
                       " --set time.steps_per_cycle=200 --set 'flier.inertia=[1e-13, 2e-12, 2e-12]'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "T/200; 1000 steps")) << r.output;
  const std::string resolved = slurp(out / "case.resolved.yaml");
  EXPECT_NE(resolved.find("steps_per_cycle: 200"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("inertia: [1.0e-13, 2.0e-12, 2.0e-12]"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("#   --set time.steps_per_cycle=200"), std::string::npos);
}

TEST(Cli, BadInputNeverDamagesAnExistingResolvedCase) {
  const fs::path out = scratch("keep");
  ASSERT_EQ(run(kTethered + " --dry-run --output " + out.string()).code, 0);
  const std::string before = slurp(out / "case.resolved.yaml");
  const Result r = run(kTethered + " --dry-run --output " + out.string() + " --set flier.mass=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(slurp(out / "case.resolved.yaml"), before);
}

TEST(Cli, UnwritableOutputIsAnIoError) {
  const fs::path dir = scratch("io");
  std::ofstream(dir / "a_file") << "x";
  const Result r = run(kTethered + " --dry-run --output " + (dir / "a_file").string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(contains(r, "exists and is not a folder")) << r.output;
}

namespace {
/// Rows of a timeseries/kinematics CSV: the '#' units line, the header, then numbers ("" -> NaN).
struct Csv {
  std::string units;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& col) const {
    const auto it = std::find(header.begin(), header.end(), col);
    return rows.at(row).at(static_cast<std::size_t>(it - header.begin()));
  }
};
Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  std::getline(in, c.units);
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) c.header.push_back(f);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream r(line);
    for (std::string f; std::getline(r, f, ',');) row.push_back(f.empty() ? std::nan("") : std::stod(f));
    if (line.back() == ',') row.push_back(std::nan(""));
    c.rows.push_back(row);
  }
  return c;
}

const std::string kCases = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/";
}  // namespace

// A fresh run (no --restart) into a folder of its case's earlier run removes that run's snapshots, which had stayed
// beside the new ones where a script taking the newest by name took the stale one (issue 43 item 6); --overwrite
// removes another case's run by name and leaves files freeflight does not write (it had removed every .csv, .h5,
// .xmf and .log: item 5). The fly without the fluid: seconds.
TEST(Cli, AFreshRunReplacesItsEarlierSnapshotsAndOverwriteOnlyWhatARunWrote) {
  const fs::path out = scratch("fresh_rerun");
  const std::string fly = kTethered + " --set dynamics.aerodynamics=none --set output.snapshots.every_steps=5 "
                                      "--set output.snapshots.keep=10 --output " + out.string();
  ASSERT_EQ(run(fly + " -q --set time.steps=20").code, 0);
  ASSERT_TRUE(fs::exists(out / "snapshots" / "snapshot_00000020.h5"));
  const Result again = run(fly + " --set time.steps=10");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(contains(again, "removed 4 snapshot(s) of an earlier run")) << again.output;
  for (const char* gone : {"snapshot_00000015.h5", "snapshot_00000015.xmf", "snapshot_00000020.h5"}) {
    EXPECT_FALSE(fs::exists(out / "snapshots" / gone)) << gone;
  }
  EXPECT_TRUE(fs::exists(out / "snapshots" / "snapshot_00000010.h5"));
  const std::string index = slurp(out / "snapshots" / "index.csv");
  EXPECT_EQ(std::count(index.begin(), index.end(), '\n'), 4) << index;  // a comment, the header, steps 5 and 10

  for (const fs::path& mine : {out / "my_results.csv", out / "archived_by_user.h5", out / "snapshots" / "archived.h5",
                               out / "notes.log"}) {
    std::ofstream(mine) << "the user's\n";
  }
  const Result other = run(fly + " --set case.name=other --overwrite --set time.steps=4");
  ASSERT_EQ(other.code, 0) << other.output;
  EXPECT_TRUE(contains(other, "files freeflight does not write were left")) << other.output;
  for (const char* kept : {"my_results.csv", "archived_by_user.h5", "snapshots/archived.h5", "notes.log"}) {
    EXPECT_EQ(slurp(out / kept), "the user's\n") << kept;
  }
  EXPECT_FALSE(fs::exists(out / "snapshots" / "snapshot_00000010.h5"));
  EXPECT_NE(slurp(out / "case.resolved.yaml").find("name: other"), std::string::npos);
  EXPECT_EQ(read_csv(out / "timeseries.csv").rows.size(), 5u);  // steps 0-4 of the new run
}

TEST(Cli, TorqueFreeCaseRunsWithEveryKnobSettable) {
  const fs::path out = scratch("torque_free");
  const Result r = run(kCases + "verification/rigid_body_torque_free.yaml --output " + out.string() +
                       " --set 'flier.inertia=[1, 2, 3]' --set 'dynamics.initial.angular_velocity=[0.1, 1.0, 0.0]'"
                       " --set dynamics.initial.pitch_deg=10 --set time.dt=0.005 --set dynamics.substeps=2"
                       " --set time.end=60 --set output.timeseries_every_steps=1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "progress=100.0%")) << r.output;
  EXPECT_TRUE(contains(r, "timing phase=dynamics")) << r.output;
  const Csv c = read_csv(out / "timeseries.csv");
  const std::vector<std::string> expected{"step", "t", "t_over_T", "X", "Y", "Z", "Vx", "Vy", "Vz",
                                          "e0", "e1", "e2", "e3", "Wx", "Wy", "Wz", "pitch_deg", "roll_deg",
                                          "yaw_deg", "Fx", "Fy", "Fz", "Nx", "Ny", "Nz"};
  EXPECT_EQ(c.header, expected);
  EXPECT_NE(c.units.find("[m/s]"), std::string::npos);
  ASSERT_EQ(c.rows.size(), 12001u);  // step 0 and 12000 steps
  EXPECT_TRUE(std::isnan(c.at(0, "t_over_T")));  // no wingbeat
  EXPECT_NEAR(c.at(0, "pitch_deg"), 10.0, 1e-12);
  // The spin about y' flips: Wy changes sign within the 60 s (the period is 25.5 s).
  double lo = 1e9, hi = -1e9, e = 0.0;
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    lo = std::min(lo, c.at(i, "Wy")), hi = std::max(hi, c.at(i, "Wy"));
    const double wx = c.at(i, "Wx"), wy = c.at(i, "Wy"), wz = c.at(i, "Wz");
    const double energy = 0.5 * (wx * wx + 2 * wy * wy + 3 * wz * wz);
    if (i == 0) e = energy;
    EXPECT_NEAR(energy, e, 1e-12 * e);
  }
  EXPECT_LT(lo, -0.9);
  EXPECT_GT(hi, 0.9);
}

TEST(Cli, FreeFallCaseMatchesTheParabola) {
  const fs::path out = scratch("free_fall");
  const Result r = run(kCases + "verification/free_fall.yaml --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Csv c = read_csv(out / "timeseries.csv");
  ASSERT_EQ(c.rows.size(), 501u);
  for (std::size_t i = 0; i < c.rows.size(); i += 50) {
    const double t = c.at(i, "t");
    EXPECT_NEAR(c.at(i, "X"), 0.1 * t, 1e-15);
    EXPECT_NEAR(c.at(i, "Z"), 0.02 - 0.5 * 9.80665 * t * t, 1e-15);
    EXPECT_NEAR(c.at(i, "Vz"), -9.80665 * t, 1e-13);
    EXPECT_NEAR(c.at(i, "pitch_deg"), 45.0, 1e-12);
  }
}

TEST(Cli, ADisturbanceAddsItsImpulseExactly) {
  // dynamics.disturbance on the free fall: an upward force F over [0.01, 0.02) s (whole steps of 1e-4 s)
  // adds F d / M to V_z; a torque N about y' over the same window spins the body at N d / I_y'.
  const fs::path out = scratch("disturbance");
  const Result r = run(kCases + "verification/free_fall.yaml --output " + out.string() +
                       " --set 'dynamics.disturbance={force: [0, 0, 2.0e-5], torque: [0, 3.0e-12, 0], start: 0.01, duration: 0.01}'");
  ASSERT_EQ(r.code, 0) << r.output;
  const Csv c = read_csv(out / "timeseries.csv");
  const double M = 0.96e-6, dv = 2.0e-5 * 0.01 / M, dw = 3.0e-12 * 0.01 / 1.12e-12;
  EXPECT_NEAR(c.at(500, "Vz"), -9.80665 * 0.05 + dv, 1e-12);
  EXPECT_NEAR(c.at(500, "Wy"), dw, 1e-12);
  EXPECT_NEAR(c.at(100, "Vz"), -9.80665 * 0.01, 1e-13);  // nothing before the window
  // Refused with the CFD (not built there yet).
  const Result cfd = run(kTethered + " --dry-run --output " + scratch("disturbance_cfd").string() +
                         " --set 'dynamics.disturbance={torque: [0, 1e-9, 0], duration: 0.001}'");
  EXPECT_EQ(cfd.code, 2) << cfd.output;
}

TEST(Cli, TheControllersBoundsAreCheckedForOrderAndRoom) {
  // Each bound pair lower < upper; the stroke's extremes wide enough for the smallest amplitude.
  const std::string c = kCases + "drosophila/case1.yaml --dry-run --set control.mode=lqr --output " +
                        scratch("control_bounds").string();
  const Result order = run(c + " --set 'control.stroke_extremes_deg=[80, -75]' --set 'control.aspa_bounds_deg=[70, 30]'");
  EXPECT_EQ(order.code, 2) << order.output;
  EXPECT_NE(order.output.find("control.stroke_extremes_deg=[80, -75]: the lower bound 80 is not below the upper -75"),
            std::string::npos) << order.output;
  EXPECT_NE(order.output.find("control.aspa_bounds_deg"), std::string::npos) << order.output;
  const Result room = run(c + " --set 'control.stroke_extremes_deg=[-40, 40]'");
  EXPECT_EQ(room.code, 2) << room.output;
  EXPECT_NE(room.output.find("spans 80 deg, less than the smallest amplitude allowed (100 deg"), std::string::npos)
      << room.output;
  EXPECT_EQ(run(c).code, 0);
}

TEST(Cli, FlierWithoutFluidIsHeldWhileTetheredThenFalls) {
  const fs::path out = scratch("flier_no_fluid");
  const Result r = run(kCases + "drosophila/case1.yaml --output " + out.string() +
                       " --set dynamics.aerodynamics=none --set time.steps_per_cycle=20");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "phase=tethered mode=tethered")) << r.output;
  EXPECT_TRUE(contains(r, "phase=free mode=free from t/T=5")) << r.output;
  const Csv c = read_csv(out / "timeseries.csv");
  ASSERT_EQ(c.rows.size(), 241u);  // 12 cycles of 20 steps
  const double Z0 = c.at(0, "Z");  // dynamics.initial.position
  EXPECT_EQ(c.at(100, "Z"), Z0);   // t/T = 5: still where it was tethered
  EXPECT_NEAR(c.at(100, "t_over_T"), 5.0, 1e-12);
  const double T = 1.0 / 218.0, t = 7.0 * T;  // seven free cycles of free fall
  EXPECT_NEAR(c.at(240, "Z") - Z0, -0.5 * 9.80665 * t * t, 1e-15);
  EXPECT_NEAR(c.at(240, "pitch_deg"), 50.0, 1e-12);
}

TEST(Cli, KinematicsExportCoversTheSchedule) {
  const fs::path out = scratch("kinematics");
  const Result r = run("kinematics " + kCases + "drosophila/case2.yaml --output " + out.string() +
                       " --set time.steps_per_cycle=100");
  ASSERT_EQ(r.code, 0) << r.output;
  const Csv c = read_csv(out / "kinematics.csv");
  ASSERT_EQ(c.rows.size(), 1201u);  // 12 cycles of 100 samples, and the end point
  EXPECT_NEAR(c.at(1200, "t_over_T"), 12.0, 1e-12);
  EXPECT_NEAR(c.at(250, "aspa_deg"), 49.16, 1e-9);   // cycle 3: the trim's
  EXPECT_NEAR(c.at(550, "aspa_deg"), 61.16, 1e-6);   // cycle 6, mid-cycle: the trim's + 12 (Table 3)
  EXPECT_NEAR(c.at(950, "amplitude_deg"), 167.31, 1e-6);  // cycle 10: + 4.0
  // The left wing's angles come from its own frame (the pose's mirror image, taken apart again), the
  // right's from the schedule: they agree where the frames are right.
  for (std::size_t i = 0; i < c.rows.size(); i += 37) {
    for (const char* a : {"positional", "elevation", "feathering"}) {
      EXPECT_NEAR(c.at(i, std::string("left_") + a + "_deg"), c.at(i, std::string("right_") + a + "_deg"), 1e-9)
          << a << " row " << i;
    }
  }
  const Result bad = run("kinematics " + kCases + "verification/free_fall.yaml --output " + (out / "free_fall").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad, "needs a flier case")) << bad.output;
}

TEST(Cli, AWingOutsideAFlierCaseNeedsItsLengthAndAFlierRefusesOne) {
  const std::string wing = "--set 'grid.blocks[1].wing={side: right, thickness: 0.02, outer_distance: 1.0, wall_spacing: 0.005}'";
  const Result flow = run(kCases + "validation/stokes_wing.yaml --dry-run " + wing + " --output " + scratch("wing_len").string());
  EXPECT_EQ(flow.code, 2) << flow.output;
  EXPECT_TRUE(contains(flow, "block 'wing': a wing outside a flier case needs wing.length")) << flow.output;
  const Result flier = run(kCases + "drosophila/tethered.yaml --dry-run --set 'grid.blocks[2].wing.length=3.0' --output " +
                           scratch("wing_len_flier").string());
  EXPECT_EQ(flier.code, 2) << flier.output;
  EXPECT_TRUE(contains(flier, "remove wing.length")) << flier.output;
  const Result ok = run(kCases + "validation/stokes_wing.yaml --dry-run --output " + scratch("wing_len_ok").string());
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(contains(ok, "grid block 'wing' 33x35x13")) << ok.output;
}

TEST(Cli, GridCommandWritesTheFourBlocksOfThePaper) {
  const fs::path out = scratch("grid");
  const Result r = run("grid " + kCases + "drosophila/tethered.yaml --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* block : {"background' 61x69x53", "body' 33x33x9", "right_wing' 33x35x13", "left_wing' 33x35x13"}) {
    EXPECT_TRUE(contains(r, std::string("grid block '") + block)) << block << "\n" << r.output;
  }
  const std::string xmf = slurp(out / "grid.xmf");
  EXPECT_NE(xmf.find("<Topology TopologyType=\"3DSMesh\" Dimensions=\"53 69 61\"/>"), std::string::npos) << xmf;
  EXPECT_NE(xmf.find("grid.h5:/right_wing/x"), std::string::npos);
  // The HDF5 file holds what the XDMF file points to (checked with the HDF5 tools).
  const std::string h5ls = "h5ls -r " + (out / "grid.h5").string() + " 2>&1";
  FILE* p = popen(h5ls.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string listing;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) listing += buf.data();
  pclose(p);
  EXPECT_NE(listing.find("/left_wing/volume"), std::string::npos) << listing;
  EXPECT_NE(listing.find("{13, 35, 33}"), std::string::npos) << listing;
  EXPECT_TRUE(fs::file_size(out / "grid.xyz") > 4u + 48u);
}

TEST(Cli, Plot3dGridsAreCheckedAndBadOnesRefused) {
  const fs::path dir = scratch("plot3d_case");
  // A 3 x 3 x 3 unit-spaced block, once valid and once folded at its centre point.
  auto write = [&](const std::string& name, bool folded) {
    std::ofstream f(dir / name);
    f << "1\n3 3 3\n";
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) {
            double v = c == 0 ? i : (c == 1 ? j : k);
            if (folded && c == 0 && i == 1 && j == 1 && k == 1) v = 5.0;
            f << v << "\n";
          }
  };
  write("good.xyz", false);
  write("folded.xyz", true);
  std::ofstream(dir / "truncated.xyz") << "1\n3 3 3\n0 1 2\n";
  auto case_text = [](const std::string& file) {
    return "case: {name: p3d, type: flow}\nfluid: {reynolds: 100}\ntime: {mode: steady}\n"
           "grid:\n  blocks:\n    - {name: cube, generator: plot3d, plot3d: {file: " + file + ", format: ascii}}\n";
  };
  std::ofstream(dir / "good.yaml") << case_text("good.xyz");
  std::ofstream(dir / "folded.yaml") << case_text("folded.xyz");
  std::ofstream(dir / "truncated.yaml") << case_text("truncated.xyz");
  const Result good = run("grid " + (dir / "good.yaml").string() + " --output " + (dir / "out").string());
  EXPECT_EQ(good.code, 0) << good.output;
  EXPECT_TRUE(contains(good, "grid block 'cube' 3x3x3")) << good.output;
  const Result folded = run("grid " + (dir / "folded.yaml").string() + " --output " + (dir / "out2").string());
  EXPECT_EQ(folded.code, 2) << folded.output;
  EXPECT_TRUE(contains(folded, "grid block 'cube': non-positive Jacobian")) << folded.output;
  const Result truncated = run((dir / "truncated.yaml").string() + " --dry-run --output " + (dir / "out3").string());
  EXPECT_EQ(truncated.code, 2) << truncated.output;
  EXPECT_TRUE(contains(truncated, "truncated")) << truncated.output;
}

TEST(Cli, FlowRunWritesLinesAndProbesAndRefusesOutsidePoints) {
  const fs::path out = scratch("probes");
  const std::string small = kCases + "validation/cavity.yaml --output " + out.string() +
                            " --set 'grid.blocks[0].dims=[17,17,3]' --set flow.steady_max_iterations=300"
                            " --set 'output.probes=[{name: centre, point: [0.5, 0.5, 0.0]}, {name: lid, point: [0.5, 1.0, 0.0]}]'";
  const Result r = run(small);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "it=100 rel_res=")) << r.output;  // the key=value monitor line
  const Csv probes = read_csv(out / "probes.csv");
  ASSERT_EQ(probes.rows.size(), 2u);
  EXPECT_EQ(probes.at(1, "u"), 1.0);  // on the lid
  const Csv line = read_csv(out / "lines" / "u_vertical.csv");
  EXPECT_NEAR(probes.at(0, "u"), line.at(64, "u"), 1e-12);  // the same point through the line
  EXPECT_NEAR(line.at(64, "s"), 0.5, 1e-12);
  const Result bad = run(small + " --set 'output.probes=[{name: far, point: [3.0, 0.5, 0.0]}]'");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_TRUE(contains(bad, "output.probes: point (3, 0.5, 0) lies outside the grid")) << bad.output;
}

TEST(Cli, StepsAtTheSubIterationCapAreWarnedOfOnceAndCounted) {
  // Taylor-Green with 3 sub-iterations a step cannot reach its tolerances: one warning naming the keys
  // at the first step, the count in the final report; with enough sub-iterations neither.
  const fs::path out = scratch("cap");
  const std::string tg = kCases + "validation/taylor_green.yaml --output " + out.string() +
                         " --set 'grid.blocks[0].dims=[17,17,3]' --set time.end=0.25";
  const Result r = run(tg + " --set flow.max_subiterations=3");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "step 1 (t = 0.05) ended at the sub-iteration cap (flow.max_subiterations = 3)")) << r.output;
  EXPECT_TRUE(contains(r, "5 of 5 steps ended at the sub-iteration cap (3)")) << r.output;
  const std::size_t first = r.output.find("ended at the sub-iteration cap (flow.max_subiterations");
  EXPECT_EQ(r.output.find("ended at the sub-iteration cap (flow.max_subiterations", first + 1), std::string::npos);
  const Result ok = run(tg + " --set flow.max_subiterations=400");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_FALSE(contains(ok, "sub-iteration cap")) << ok.output;
  // An unconverged steady run says so at warning level (and exits 0: it did what it was asked).
  const Result steady = run(kCases + "validation/cavity.yaml -q --output " + (out / "cavity").string() +
                            " --set 'grid.blocks[0].dims=[17,17,3]' --set flow.steady_max_iterations=50");
  EXPECT_EQ(steady.code, 0) << steady.output;
  EXPECT_TRUE(contains(steady, "NOT converged (flow.steady_max_iterations reached)")) << steady.output;
}

TEST(Cli, AbsurdSizesAndStepCountsExit2NamingTheKey) {
  // Values that overflowed silently before (issue 15): a dimension past 32 bits, a time step that makes
  // more steps than a 64-bit count holds, one longer than the run.
  const std::string tg = kCases + "validation/taylor_green.yaml --dry-run --output " + scratch("absurd").string();
  const Result dims = run(tg + " --set 'grid.blocks[0].dims=[4294967297,2,3]'");
  EXPECT_EQ(dims.code, 2) << dims.output;
  EXPECT_TRUE(contains(dims, "grid.blocks[0].dims[0] = 4294967297: must be in [2, 100000]")) << dims.output;
  const Result tiny = run(tg + " --set time.dt=1e-300");
  EXPECT_EQ(tiny.code, 2) << tiny.output;
  EXPECT_TRUE(contains(tiny, "time.dt = 1e-300 makes 1e+300 steps from time.start to time.end: at most 1e+09"))
      << tiny.output;
  const Result longer = run(tg + " --set time.dt=5");
  EXPECT_EQ(longer.code, 2) << longer.output;
  EXPECT_TRUE(contains(longer, "is longer than the run")) << longer.output;
  const Result flier = run(kTethered + " --dry-run --output " + scratch("absurd_flier").string() +
                           " --set time.steps_per_cycle=null --set time.dt=1e-300");
  EXPECT_EQ(flier.code, 2) << flier.output;
  EXPECT_TRUE(contains(flier, "steps from time.start to the phases' end")) << flier.output;
  const Result steps = run(tg + " --set time.steps=99999999999");
  EXPECT_EQ(steps.code, 2) << steps.output;
  EXPECT_TRUE(contains(steps, "time.steps")) << steps.output;
}

TEST(Cli, AmbiguousInputsAreRefusedWithExit2) {
  // Accepted silently before (issue 15): an empty --output or --set value, a folder as --restart, a
  // second YAML document in the case file.
  const fs::path dir = scratch("ambiguous");
  const std::string tg = kCases + "validation/taylor_green.yaml --dry-run";
  const Result out = run(tg + " --output ''");
  EXPECT_EQ(out.code, 2) << out.output;
  EXPECT_TRUE(contains(out, "--output: an empty folder name")) << out.output;
  const Result set = run(tg + " --output " + dir.string() + " --set time.steps=");
  EXPECT_EQ(set.code, 2) << set.output;
  EXPECT_TRUE(contains(set, "--set 'time.steps=': no value after '='")) << set.output;
  fs::create_directories(dir / "snapshots");
  { std::ofstream(dir / "snapshots" / "snapshot_00000040.h5") << "x"; }
  const Result folder = run(tg + " --output " + dir.string() + " --restart " + dir.string());
  EXPECT_EQ(folder.code, 2) << folder.output;
  EXPECT_TRUE(contains(folder, "is a folder; give a snapshot file, e.g. its newest: " +
                                   (dir / "snapshots" / "snapshot_00000040.h5").string()))
      << folder.output;
  const fs::path two = dir / "two.yaml";
  { std::ofstream(two) << "case: {name: a, type: flow}\n---\ncase: {name: b, type: flow}\n"; }
  const Result docs = run(two.string() + " --dry-run --output " + dir.string());
  EXPECT_EQ(docs.code, 2) << docs.output;
  EXPECT_TRUE(contains(docs, "two.yaml:2: a second YAML document begins here")) << docs.output;
}

TEST(Cli, ACaseTooLargeForTheMachineIsRefusedBeforeItAllocates) {
  // 4e9 points need about 4 TiB: a run is exit 2 naming the estimate and what is available (before,
  // std::bad_alloc as an internal error); a dry run stays valid, warns, and does not build the grid.
  const std::string big = kCases + "validation/taylor_green.yaml --output " + scratch("too_large").string() +
                          " --set 'grid.blocks[0].dims=[2000,2000,1000]'";
  const Result r = run(big);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "the case needs about 4085.6 GiB per rank")) << r.output;
  EXPECT_TRUE(contains(r, "available per rank: use more ranks (or nodes) or coarser grids")) << r.output;
  const Result dry = run(big + " --dry-run");
  EXPECT_EQ(dry.code, 0) << dry.output;
  EXPECT_TRUE(contains(dry, "the dry run does not generate the grid")) << dry.output;
  EXPECT_FALSE(contains(dry, "grid generated and checked")) << dry.output;
}

TEST(Cli, HelpHasOneUsageBlock) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::size_t first = r.output.find("Usage:");
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Usage:", first + 1), std::string::npos) << r.output;
  EXPECT_TRUE(contains(r, "128 + N stopped by signal N")) << r.output;
}

// The junction watch as a user meets it (docs/overset.md, "The wing-body junction"): the shipped hinge keeps
// the wing roots clear of the body, and the run's end says how close they came; a hinge moved into the body
// makes wall nodes of the wing lie inside the body's solid, which the run warns about (exit 0: a warning).
TEST(Cli, TheFlierRunReportsHowCloseTheWingsCameToTheBody) {
  const fs::path out = scratch("junction");
  const std::string fly = kTethered + kCoarseFly + " --set time.steps=1 --set flow.max_subiterations=3";
  const Result shipped = run(fly + " --output " + (out / "shipped").string());
  ASSERT_EQ(shipped.code, 0) << shipped.output;
  const std::string log = slurp(out / "shipped" / "freeflight.log");
  // 0.2686 c_m at the shipped amplitude (163.31 deg), 0.2931 at Table 3's 132.5, on these coarse grids at step 1.
  EXPECT_NE(log.find("junction: the walls of 'body' and 'right_wing' came within 0.26"), std::string::npos) << log;
  EXPECT_NE(log.find("no wall node inside the other solid"), std::string::npos);
  EXPECT_EQ(log.find("lie inside the other's solid"), std::string::npos);
  const Result inward = run(fly + " --set 'flier.hinge=[-1.729e-4, -1.5e-4, 2.8405e-4]' --output " + (out / "inward").string());
  ASSERT_EQ(inward.code, 0) << inward.output;
  EXPECT_NE(inward.output.find("wall nodes of 'body' and 'right_wing' lie inside the other's solid"), std::string::npos)
      << inward.output;
  EXPECT_NE(slurp(out / "inward" / "freeflight.log").find("the walls cross"), std::string::npos);
}

// flow.wall_block_subiterations: the coarse fly's first two steps from rest on Table 3's tethered row (on the trim's
// larger stroke both take about 1030 and the residual rule's F_z parts by 4%) reach the same tolerance in
// about half the system sub-iterations with 3 (measured 75 with 1 and 31 with 3 over both steps; before the
// set-up of 25 Dec 2026, docs/results.md: 218 + 901 and 185 + 340). With the default
// mass-correction rule the converged state depends on the iteration's path (measured: F_x, F_z within
// 0.3%, the small F_y 2.3% of |F| apart, and F_y = 17% of |F| where the symmetric fly has none); with
// flow.mass_correction_rule: receiver_flux it does not (measured 2.4e-5 of |F| apart, |F_y| = 1.2e-4 |F|),
// docs/method.md, "The fly's step".
TEST(Cli, WallBlockSubiterationsConvergeTheFlyInFewerSystemSubiterations) {
  const fs::path out = scratch("wall_block");
  const std::string fly = kTethered + kCoarseFly + kPaperRow +
                          " --set time.steps=2 --set flow.max_subiterations=2000 --set flow.residual_drop=1e-6 "
                          "--set flow.divergence_tolerance=1e-4";
  double subits[2][2] = {}, F[2][2][3] = {};
  for (int rule = 0; rule < 2; ++rule)
    for (int v = 0; v < 2; ++v) {
      const fs::path dir = out / ((rule == 0 ? "residual_" : "flux_") + std::string(v == 0 ? "one" : "three"));
      const Result r = run(fly + " --set flow.wall_block_subiterations=" + (v == 0 ? "1" : "3") +
                           " --set flow.mass_correction_rule=" + (rule == 0 ? "residual" : "receiver_flux") + " --output " +
                           dir.string());
      ASSERT_TRUE(r.code == 0) << r.output;
      const Csv h = read_csv(dir / "flow_history.csv");
      ASSERT_EQ(h.rows.size(), 2u);
      for (std::size_t s = 0; s < 2; ++s) {
        subits[rule][v] += h.at(s, "subiterations");
        // receiver_flux converges more slowly: the cap ends its step 2 at 1e-6..4e-6.
        EXPECT_LT(h.at(s, "relative_residual"), rule == 0 ? 1e-6 : 1e-5);
      }
      const Csv t = read_csv(dir / "timeseries.csv");
      for (int c = 0; c < 3; ++c) F[rule][v][c] = t.at(t.rows.size() - 1, std::string("F") + "xyz"[c]);
    }
  std::printf("wall_block_subiterations 1 / 3: %.0f / %.0f system sub-iterations over 2 steps (receiver_flux %.0f / %.0f)\n",
              subits[0][0], subits[0][1], subits[1][0], subits[1][1]);
  EXPECT_LT(subits[0][1], 0.75 * subits[0][0]);
  const double norm = std::sqrt(F[1][0][0] * F[1][0][0] + F[1][0][1] * F[1][0][1] + F[1][0][2] * F[1][0][2]);
  for (int c = 0; c < 3; ++c) {
    std::printf("F%c: residual rule %.6e / %.6e, receiver_flux rule %.6e / %.6e\n", "xyz"[c], F[0][0][c], F[0][1][c],
                F[1][0][c], F[1][1][c]);
    EXPECT_NEAR(F[1][1][c], F[1][0][c], 1e-3 * norm) << "F" << "xyz"[c];
    if (c != 1) {
      EXPECT_NEAR(F[0][1][c], F[0][0][c], 0.01 * norm) << "F" << "xyz"[c];
    }
  }
  EXPECT_LT(std::abs(F[1][0][1]), 1e-3 * norm);  // the fly is symmetric about its xz-plane
  EXPECT_LT(std::abs(F[1][1][1]), 1e-3 * norm);
}

TEST(Cli, TrimOnTheQuasiSteadyModelBalancesTheWeightAndTheRunAgrees) {
  // freeflight trim (issue 18 item 2): Newton + Broyden within 5 steps to 1e-3; the trimmed row, run as
  // the tethered case through the ordinary run path, carries the weight with no mean horizontal force
  // or pitch torque (cycle 2's means from timeseries.csv, within the trim's 1e-3: the run's rows sample
  // the cycle at the step ends, the trim at the mid-steps; measured 1e-5 to 1.5e-4).
  const fs::path out = scratch("trim"), run_dir = scratch("trim_run");
  const std::string qs = " --set dynamics.aerodynamics=quasi_steady";
  const Result r = run("trim " + kTethered + qs + " --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "trim: condition number")) << r.output;
  const Csv t = read_csv(out / "trim.csv");
  ASSERT_GE(t.rows.size(), 2u);
  ASSERT_LE(t.rows.size(), 6u);  // step 0 and at most 5 steps
  const std::size_t last = t.rows.size() - 1;
  for (const char* col : {"Fx_over_W", "Fz_minus_W_over_W", "Ny_over_W_cm"}) EXPECT_LT(std::abs(t.at(last, col)), 1e-3) << col;
  const double phi = t.at(last, "amplitude_deg"), bar = t.at(last, "mean_positional_deg"), aspa = t.at(last, "aspa_deg");
  char row[256];
  std::snprintf(row, sizeof row, "'kinematics.schedule=[{cycles: [1, 5], amplitude: %.10g, mean_positional: %.10g, aspa: %.10g}]'",
                phi, bar, aspa);
  const Result go = run(kTethered + qs + " --set phases[0].until_cycle=2 --set " + row + " -q --output " + run_dir.string());
  ASSERT_EQ(go.code, 0) << go.output;
  const Csv c = read_csv(run_dir / "timeseries.csv");
  const double W = 0.96e-6 * 9.80665, cm = 0.8e-3;
  double fx = 0, fz = 0, ny = 0;
  for (std::size_t n = 401; n <= 800; ++n) fx += c.at(n, "Fx") / 400, fz += c.at(n, "Fz") / 400, ny += c.at(n, "Ny") / 400;
  EXPECT_NEAR(fx / W, 0.0, 1e-3);
  EXPECT_NEAR(fz / W, 1.0, 1e-3);
  EXPECT_NEAR(ny / (W * cm), 0.0, 1e-3);
}

TEST(Cli, TheCfdTrimStartsAtTheModelsTrimAndContinuesAnInterruptedTrimExactly) {
  // freeflight trim on the CFD (issue 41 item 4), as software on the coarse fly at 8 steps a cycle (no
  // physics: its residuals are the coarse grid's): the first evaluation runs at the quasi-steady trim of the
  // same case (the model's trim.csv row), each later one continues from the one before's last snapshot in its
  // own folder with a runnable case.resolved.yaml. Stopped after 2 evaluations (cfd_max_iterations 1, exit 3)
  // and run again with 2, the trim gives the rows of an uninterrupted run to the last digit; a table whose row
  // was lost after its evaluation finished is rebuilt from that evaluation's folder without running it again.
  const std::string coarse = kTethered + kCoarseFly +
                             " --set time.steps_per_cycle=8 --set flow.max_subiterations=5"
                             " --set kinematics.trim.cfd_first_cycles=1 --set kinematics.trim.cfd_cycles=1";
  const fs::path whole = scratch("trim_cfd_whole"), split = scratch("trim_cfd_split"), model = scratch("trim_cfd_qs");
  const Result a = run("trim " + coarse + " --set kinematics.trim.cfd_max_iterations=2 --output " + whole.string());
  ASSERT_EQ(a.code, 3) << a.output;  // not reached on this grid within 2 steps
  const Result q = run("trim " + coarse + " --set dynamics.aerodynamics=quasi_steady --output " + model.string());
  ASSERT_EQ(q.code, 0) << q.output;
  const Csv qs = read_csv(model / "trim.csv"), t = read_csv(whole / "trim_cfd.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  const std::size_t last = qs.rows.size() - 1;
  EXPECT_NEAR(t.at(0, "amplitude_deg"), qs.at(last, "amplitude_deg"), 1e-9);
  EXPECT_NEAR(t.at(0, "mean_positional_deg"), qs.at(last, "mean_positional_deg"), 1e-9);
  EXPECT_NEAR(t.at(0, "aspa_deg"), qs.at(last, "aspa_deg"), 1e-9);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(t.at(k, "first_cycle"), k + 1.0);
    EXPECT_EQ(t.at(k, "last_cycle"), k + 1.0);
    EXPECT_TRUE(fs::exists(whole / ("cfd_eval_0" + std::to_string(k)) / "case.resolved.yaml")) << k;
    char snapshot[32];
    std::snprintf(snapshot, sizeof snapshot, "snapshot_%08zu.h5", 8 * (k + 1));
    EXPECT_TRUE(fs::exists(whole / ("cfd_eval_0" + std::to_string(k)) / "snapshots" / snapshot)) << k;
  }
  const auto rows_of = [](const fs::path& csv) {
    std::string text = slurp(csv), out;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";  // not wall_s
    return out;
  };
  ASSERT_EQ(run("trim " + coarse + " --set kinematics.trim.cfd_max_iterations=1 --output " + split.string()).code, 3);
  EXPECT_EQ(read_csv(split / "trim_cfd.csv").rows.size(), 2u);
  const Result go = run("trim " + coarse + " --set kinematics.trim.cfd_max_iterations=2 --output " + split.string());
  EXPECT_EQ(go.code, 3) << go.output;
  EXPECT_NE(slurp(split / "freeflight.log").find("continuing after 2 evaluations"), std::string::npos);
  EXPECT_EQ(rows_of(whole / "trim_cfd.csv"), rows_of(split / "trim_cfd.csv"));
  // The last row lost: evaluation 2's folder holds its run, which is read, not run again.
  std::string text = slurp(split / "trim_cfd.csv");
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  std::ofstream(split / "trim_cfd.csv") << text;
  const auto stamp = fs::last_write_time(split / "cfd_eval_02" / "timeseries.csv");
  EXPECT_EQ(run("trim " + coarse + " --set kinematics.trim.cfd_max_iterations=2 --output " + split.string()).code, 3);
  EXPECT_EQ(rows_of(whole / "trim_cfd.csv"), rows_of(split / "trim_cfd.csv"));
  EXPECT_EQ(fs::last_write_time(split / "cfd_eval_02" / "timeseries.csv"), stamp);
  // An amplitude beyond kinematics.trim.max_amplitude_deg stops the trim (exit 3) saying what asked for it:
  // the start (the model's trim, 115.6 deg at 8 steps a cycle), or a later step. With the model's lift tripled
  // its trim starts at 71.3 deg, where the coarse grid lifts 0.41 W, and Broyden climbs (92.6, 109.5, then
  // 134.6 deg asked after evaluation 2): a limit of 120 deg stops it there.
  const Result start = run("trim " + coarse + " --set kinematics.trim.max_amplitude_deg=110 --output " +
                           scratch("trim_cfd_start").string());
  EXPECT_EQ(start.code, 3) << start.output;
  EXPECT_TRUE(contains(start, "the quasi-steady trim asks for an amplitude of 115.")) << start.output;
  const Result wide = run("trim " + coarse + " --set kinematics.trim.cfd_max_iterations=3 --set dynamics.quasi_steady.lift_factor=3"
                          " --set kinematics.trim.max_amplitude_deg=120 --output " + scratch("trim_cfd_wide").string());
  EXPECT_EQ(wide.code, 3) << wide.output;
  const std::string asks = "the step after evaluation 2 asks for an amplitude of ";
  const std::size_t at = wide.output.find(asks);
  ASSERT_NE(at, std::string::npos) << wide.output;
  EXPECT_GT(std::stod(wide.output.substr(at + asks.size())), 120.0) << wide.output;
  EXPECT_TRUE(contains(wide, "beyond kinematics.trim.max_amplitude_deg = 120")) << wide.output;
  // Another trim's table in the folder is refused, naming it.
  const Result other = run("trim " + coarse + " --set dynamics.initial.pitch_deg=45 --output " + split.string());
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_TRUE(contains(other, "is another trim's")) << other.output;
}

TEST(Cli, ModesOfHoverOnTheModelHaveTheExpectedStructureAndTheOpenLoopFlightGrowsAsPredicted) {
  // freeflight modes (issue 18 item 3): about the trim, the longitudinal system has an unstable
  // oscillatory pair doubling in 5-30 wingbeats and two stable real modes (Sun & Xiong 2005; control.md
  // 4.1, 7.5); the full model flown open loop from trim grows along that mode at the averaged model's
  // rate within 20% over cycles 2-10.
  const fs::path out = scratch("modes");
  const Result r = run("modes " + kTethered + " --set dynamics.aerodynamics=quasi_steady --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Csv m = read_csv(out / "modes.csv");
  ASSERT_EQ(m.rows.size(), 8u);
  int unstable_pair = 0, stable_real = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    ASSERT_EQ(m.at(i, "lateral"), 0.0);
    const double re = m.at(i, "re_per_wingbeat"), im = m.at(i, "im_per_wingbeat");
    if (re > 0 && std::abs(im) > 0) {
      ++unstable_pair;
      EXPECT_GT(m.at(i, "doubling_wingbeats"), 5.0);
      EXPECT_LT(m.at(i, "doubling_wingbeats"), 30.0);
    }
    if (re < 0 && std::abs(im) < 1e-12) ++stable_real;
  }
  EXPECT_EQ(unstable_pair, 2) << r.output;
  EXPECT_EQ(stable_real, 2) << r.output;
  const auto at = r.output.find(": ratio ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NEAR(std::stod(r.output.substr(at + 8)), 1.0, 0.2) << r.output;
  const Csv ol = read_csv(out / "modes_open_loop.csv");
  EXPECT_EQ(ol.rows.size(), 12u);
}

TEST(Cli, ASolidsBlocksMustMoveWithItAndItsRunEndsBeforeThemLeavingTheBox) {
  const fs::path dir = scratch("solid");
  const std::string coarse = kCases + "validation/settling_sphere.yaml -q --set grid.blocks[0].dims=[25,25,41] " +
                             "--set grid.blocks[1].dims=[25,13,13] --set time.dt=0.008";
  // The sphere's O-grid left fixed: refused before the first step, naming the block and the key.
  const Result fixed = run(coarse + " --set grid.blocks[1].attached_to=none --output " + (dir / "a").string());
  EXPECT_EQ(fixed.code, 2) << fixed.output;
  EXPECT_TRUE(contains(fixed, "grid.blocks[1] ('sphere') encloses a wall but is not attached to the solid: set "
                              "attached_to: body"))
      << fixed.output;
  // Released 1.6 D above the floor: the O-grid (1.5 D) would cross it once the sphere has fallen 0.1 D, after
  // some 7 steps (a = 0.98 m/s^2); the run ends there with a warning and exit 0, its rows complete.
  const Result floor = run(coarse + " --set time.steps=20 --set 'dynamics.initial.position=[0, 0, 0.024]' --output " +
                           (dir / "b").string());
  EXPECT_EQ(floor.code, 0) << floor.output;
  EXPECT_TRUE(contains(floor, "would cross the boundary of the fixed blocks")) << floor.output;
  const auto rows = freeflight::test::read_csv_rows(dir / "b" / "timeseries.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_LT(rows.size(), 12u);
  EXPECT_GT(rows.back()[5] - 1.5 * 0.015, 0.0);  // the O-grid still inside: z - 1.5 D > 0
}

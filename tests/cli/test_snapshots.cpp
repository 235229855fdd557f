// Snapshots and restart as a user runs them (issue 6): a run of 2N steps against N steps + restart +
// N steps (bitwise at 1 and at 2 ranks; a 1-rank snapshot continued on 2 ranks within the
// sub-iteration tolerance), damaged and foreign files refused with exit 4, a run stopped by SIGTERM
// and continued, a tethered snapshot starting free flight, and what a restart must refuse (exit 2).
// Snapshots are compared with h5diff (hdf5-tools): exit 0 when the datasets are equal.
#include <gtest/gtest.h>

#include <cmath>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& cmd, std::string& out) { return freeflight::test::run_command(cmd, out); }

int run(const std::string& cmd) {
  std::string out;
  return run(cmd, out);
}

std::string bin() { return FREEFLIGHT_BINARY; }
std::string mpi(int n) { return std::string(FREEFLIGHT_MPIEXEC) + " -n " + std::to_string(n) + " " + bin(); }
std::string case_file(const std::string& name) { return std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/" + name; }

fs::path tmp(const std::string& name) {
  const fs::path p = fs::path(FREEFLIGHT_TEST_TMP) / "snapshots" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string snap(const fs::path& out, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%08ld.h5", step);
  return (out / "snapshots" / name).string();
}

/// h5diff of one object of two files, with an optional absolute tolerance; 0 when equal.
int h5diff(const std::string& a, const std::string& b, const std::string& object, const std::string& delta = "") {
  std::string out;
  const std::string cmd = "h5diff " + (delta.empty() ? std::string("-r") : "-d " + delta) + " " + a + " " + b + " " + object;
  const int code = run(cmd, out);
  if (code != 0) std::printf("%s\n%s\n", cmd.c_str(), out.substr(0, 2000).c_str());
  return code;
}

/// The first column of a CSV written by freeflight (the steps).
std::vector<long> steps_of(const fs::path& csv) {
  std::vector<long> steps;
  for (const auto& row : freeflight::test::read_csv_rows(csv)) steps.push_back(static_cast<long>(row.at(0)));
  return steps;
}

using freeflight::test::slurp;

/// Runs `launcher case_args` for 20 steps into `full`, and for 10 steps, then restarted from the step-10
/// snapshot to step 20, into `split` (the case must write a snapshot every 10 steps).
void run_straight_and_split(const std::string& launcher, const std::string& case_args, const fs::path& full,
                            const fs::path& split) {
  std::string log;
  ASSERT_EQ(run(launcher + " " + case_args + " --set time.steps=20 --output " + full.string(), log), 0) << log;
  ASSERT_EQ(run(launcher + " " + case_args + " --set time.steps=10 --output " + split.string(), log), 0) << log;
  ASSERT_EQ(run(launcher + " " + case_args + " --set time.steps=20 --output " + split.string() + " --restart " +
                    snap(split, 10),
                log),
            0)
      << log;
}

}  // namespace

TEST(Snapshots, RestartIsBitwiseIdenticalOnOneRank) {
  // Taylor-Green (BDF2, so the restart needs both time levels): 20 steps, against 10 + restart + 10.
  const fs::path a = tmp("tg_full"), b = tmp("tg_split");
  const std::string c = case_file("validation/taylor_green.yaml") + " -q --set output.snapshots.every_steps=10";
  run_straight_and_split(bin(), c, a, b);
  EXPECT_EQ(h5diff(snap(a, 20), snap(b, 20), "/blocks"), 0);
  // The history continues in the same file: every step 0..20 once, the same numbers.
  std::vector<long> expected;
  for (long n = 0; n <= 20; ++n) expected.push_back(n);
  EXPECT_EQ(steps_of(b / "flow_history.csv"), expected);
  EXPECT_EQ(slurp(a / "flow_history.csv"), slurp(b / "flow_history.csv"));
  // Both snapshots are kept (keep = 3), each with its XDMF file, and the series lists them.
  EXPECT_TRUE(fs::exists(fs::path(snap(b, 10)).replace_extension(".xmf")));
  const std::string series = slurp(b / "snapshots.xmf");
  EXPECT_NE(series.find("snapshot_00000010.h5"), std::string::npos);
  EXPECT_NE(series.find("snapshot_00000020.h5"), std::string::npos);
  EXPECT_NE(series.find("vorticity"), std::string::npos);
}

TEST(Snapshots, RestartIsBitwiseIdenticalOnTwoRanksAndAgreesFromOneRank) {
  // Stokes' plate, split over 2 ranks along y.
  const fs::path a = tmp("stokes_full2"), b = tmp("stokes_split2"), c1 = tmp("stokes_1rank"), d = tmp("stokes_1to2"),
                 ref = tmp("stokes_full1");
  const std::string c = case_file("validation/stokes_plate.yaml") + " -q --set output.snapshots.every_steps=10";
  run_straight_and_split(mpi(2), c, a, b);
  EXPECT_EQ(h5diff(snap(a, 20), snap(b, 20), "/blocks"), 0);
  std::string log;
  EXPECT_EQ(steps_of(b / "probes.csv").size(), steps_of(a / "probes.csv").size());
  // A 1-rank snapshot continued on 2 ranks, against a 1-rank run of 20 steps: the partitions differ
  // only by the lagged interface values of LU-SGS, i.e. within the sub-iteration tolerance
  // (residual_drop 1e-5, divergence 1e-6; measured 4e-7 in u, 3e-6 in v, 2e-5 in p).
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=20 --output " + ref.string(), log), 0) << log;
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=10 --output " + c1.string(), log), 0) << log;
  ASSERT_EQ(run(mpi(2) + " " + c + " --set time.steps=20 --output " + d.string() + " --restart " + snap(c1, 10), log), 0)
      << log;
  EXPECT_NE(slurp(d / "freeflight.log").find("written by"), std::string::npos);
  for (const char* v : {"u", "v", "w"}) EXPECT_EQ(h5diff(snap(ref, 20), snap(d, 20), std::string("/blocks/plate/") + v, "1e-5"), 0) << v;
  EXPECT_EQ(h5diff(snap(ref, 20), snap(d, 20), "/blocks/plate/p", "1e-4"), 0);
}

TEST(Snapshots, DamagedForeignAndEmptyFilesAreRefusedWithExit4) {
  const fs::path out = tmp("damaged");
  const std::string c = case_file("validation/taylor_green.yaml") + " -q --set output.snapshots.every_steps=2";
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=2 --output " + out.string(), log), 0) << log;
  const std::string good = slurp(snap(out, 2));
  ASSERT_GT(good.size(), 10000u);
  std::vector<std::pair<std::string, std::string>> bad;  // file, what the message must say
  auto write = [&](const std::string& name, const std::string& bytes) {
    const fs::path p = out / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  };
  for (double f : {0.02, 0.3, 0.6, 0.95}) {
    const std::size_t n = static_cast<std::size_t>(f * static_cast<double>(good.size()));
    bad.emplace_back(write("truncated_" + std::to_string(n) + ".h5", good.substr(0, n)), "");
  }
  bad.emplace_back(write("truncated_last_byte.h5", good.substr(0, good.size() - 1)), "");
  // A flipped byte: in the data (the x coordinate pi = 2 pi * 16/32 of the box, found by its bytes),
  // in the metadata (the resolved case text of the header, a dataset's name), in the superblock. (The
  // file also has a few zero-filled gaps left by parallel HDF5's chunk allocation; no data lives there,
  // so a flip in them changes nothing and is not looked for.)
  double pi = 3.141592653589793;
  const std::string pi_bytes(reinterpret_cast<const char*>(&pi), sizeof pi);
  const std::vector<std::pair<std::string, std::size_t>> flips{
      {"data", good.find(pi_bytes) + 3},
      {"header_text", good.find("initial_condition: taylor_green") + 5},
      {"dataset_name", good.find("vorticity_z") + 2},
      {"superblock", 9}};
  for (const auto& [what, at] : flips) {
    ASSERT_LT(at, good.size()) << what << " not found in the snapshot";
    std::string flipped = good;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    bad.emplace_back(write("flipped_" + what + ".h5", flipped), "");
  }
  bad.emplace_back(write("empty.h5", ""), "empty");
  bad.emplace_back(write("text.h5", "step,t\n1,2\n"), "not an HDF5 file");
  // An HDF5 file from elsewhere: freeflight's grid file (another format) and one made by h5import.
  ASSERT_EQ(run(bin() + " grid " + case_file("validation/taylor_green.yaml") + " -q --output " + (out / "grid").string(), log), 0)
      << log;
  bad.emplace_back((out / "grid" / "grid.h5").string(), "not a freeflight snapshot");
  write("numbers.txt", "1 2 3 4\n");
  write("numbers.conf", "PATH numbers\nINPUT-CLASS TEXTIN\nRANK 1\nDIMENSION-SIZES 4\n");
  if (run("h5import " + (out / "numbers.txt").string() + " -c " + (out / "numbers.conf").string() + " -o " +
          (out / "foreign.h5").string()) == 0) {
    bad.emplace_back((out / "foreign.h5").string(), "not a freeflight snapshot");
  }
  for (const auto& [file, says] : bad) {
    std::string msg;
    const int code = run(bin() + " " + c + " --set time.steps=4 --output " + (out / "continued").string() +
                             " --restart " + file,
                         msg);
    EXPECT_EQ(code, 4) << file << "\n" << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    if (!says.empty()) {
      EXPECT_NE(msg.find(says), std::string::npos) << msg;
    }
    EXPECT_EQ(msg.find("terminate"), std::string::npos) << msg;
  }
  // The good snapshot is untouched and still continues.
  EXPECT_EQ(slurp(snap(out, 2)), good);
  EXPECT_EQ(run(bin() + " " + c + " --set time.steps=4 --output " + (out / "continued").string() + " --restart " +
                    snap(out, 2)),
            0);
}

TEST(Snapshots, WhatARestartCannotChangeIsRefusedWithExit2) {
  const fs::path out = tmp("refused");
  const std::string c = case_file("validation/taylor_green.yaml") + " -q --set output.snapshots.every_steps=2";
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=2 --output " + out.string(), log), 0) << log;
  const std::string s = " --restart " + snap(out, 2) + " --output " + (out / "again").string();
  struct Case {
    std::string args, says;
  };
  for (const Case& k : {Case{"--set time.steps=4 --set 'grid.blocks[0].dims=[17,17,3]'", "grid.blocks[0].dims[0] (33 against 17)"},
                        Case{"--set time.steps=4 --set 'grid.blocks[0].dims=[17,17,3]' --restart-any-case", "grid differs"},
                        Case{"--set time.steps=4 --set time.dt=0.02", "time step"},
                        Case{"--set time.steps=2", "nothing to continue"}}) {
    std::string msg;
    EXPECT_EQ(run(bin() + " " + c + " " + k.args + s, msg), 2) << k.args << "\n" << msg;
    EXPECT_NE(msg.find(k.says), std::string::npos) << msg;
  }
  std::string msg;
  EXPECT_EQ(run(bin() + " " + case_file("verification/free_fall.yaml") + " -q --restart " + snap(out, 2) +
                    " --output " + (out / "free_fall").string(),
                msg),
            2)
      << msg;
  EXPECT_NE(msg.find("'flow' case"), std::string::npos) << msg;
  // Another fluid (or flier, or grid) is another problem: refused, unless asked for (then logged).
  const std::string re50 = " --set time.steps=4 --set fluid.reynolds=50";
  EXPECT_EQ(run(bin() + " " + c + re50 + s, msg), 2) << msg;
  EXPECT_NE(msg.find("had another fluid, flier or grid: fluid.reynolds (20 against 50)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--restart-any-case"), std::string::npos) << msg;
  EXPECT_EQ(run(bin() + " " + c + re50 + s + " --restart-any-case", msg), 0) << msg;
}

TEST(Snapshots, SigtermWritesASnapshotFromWhichTheRunEndsTheSame) {
  // 300 Stokes steps take a few seconds; the signal comes 1 s into the stepping.
  const fs::path full = tmp("sig_full"), cut = tmp("sig_cut");
  const std::string c = case_file("validation/stokes_plate.yaml") +
                        " -q --set time.steps=300 --set output.snapshots.every_steps=300 --set output.sample_every_steps=0";
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --output " + full.string(), log), 0) << log;
  // The signal once the run is stepping (its log says so), then 1 s later: on a loaded machine the start-up
  // alone can take longer than a second, before the handler is installed.
  const std::string log_file = (cut / "freeflight.log").string();
  const std::string cmd = "sh -c '" + bin() + " " + c + " --output " + cut.string() +
                          " & pid=$!; for i in $(seq 600); do grep -q \"run: unsteady\" " + log_file +
                          " 2>/dev/null && break; sleep 0.05; done; sleep 1; kill -TERM $pid; wait $pid'";
  const int code = run(cmd, log);
  EXPECT_EQ(code, 0) << log;
  ASSERT_NE(log.find("stopped by SIGTERM"), std::string::npos) << "the run ended before the signal?\n" << log;
  const auto at = log.find("--restart ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string snapshot = log.substr(at + 10, log.find_first_of(" \n", at + 10) - at - 10);
  ASSERT_TRUE(fs::exists(snapshot)) << snapshot;
  ASSERT_EQ(run(bin() + " " + c + " --output " + cut.string() + " --restart " + snapshot, log), 0) << log;
  EXPECT_EQ(h5diff(snap(full, 300), snap(cut, 300), "/blocks"), 0);
  EXPECT_EQ(slurp(full / "flow_history.csv"), slurp(cut / "flow_history.csv"));
  // No temporary file is left behind.
  for (const auto& e : fs::directory_iterator(cut / "snapshots")) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(Snapshots, TetheredSnapshotStartsFreeFlight) {
  // The paper's workflow without the fluid (this version runs fliers only with aerodynamics none or
  // constant): tethered to t/T = 5, then Case 1 restarted from the t/T = 5 snapshot. The restart
  // switches the phase to free, the body starts to fall under gravity, and the time series carries on
  // from step 2000 with the tethered rows in front.
  const fs::path teth = tmp("tethered"), free = tmp("case1");
  std::string log;
  ASSERT_EQ(run(bin() + " " + case_file("drosophila/tethered.yaml") + " -q --set dynamics.aerodynamics=none --output " +
                    teth.string(),
                log),
            0)
      << log;
  const std::string s5 = snap(teth, 2000);
  ASSERT_TRUE(fs::exists(s5)) << log;
  ASSERT_EQ(run(bin() + " " + case_file("drosophila/case1.yaml") +
                    " --set dynamics.aerodynamics=none --set time.steps=2400 --output " + free.string() + " --restart " + s5,
                log),
            0)
      << log;
  EXPECT_NE(log.find("phase tethered"), std::string::npos) << log;
  EXPECT_NE(log.find("phase=free mode=free from t/T=5"), std::string::npos) << log;
  const auto steps = steps_of(free / "timeseries.csv");
  ASSERT_EQ(steps.size(), 2401u);
  for (long n = 0; n <= 2400; ++n) EXPECT_EQ(steps[static_cast<std::size_t>(n)], n);
  // Falling from rest for one cycle: Z = -g t^2 / 2 with t = T = 1/218 s (no aerodynamic force).
  const auto rows = freeflight::test::read_csv_rows(free / "timeseries.csv");
  const std::vector<double> row = rows.back();
  const double T = row[1] / row[2], t = T;
  EXPECT_NEAR(row[5] - rows.front()[5], -0.5 * 9.80665 * t * t, 1e-12);  // from dynamics.initial.position
  // A restart of another case type is refused.
  std::string msg;
  EXPECT_EQ(run(bin() + " " + case_file("verification/free_fall.yaml") + " -q --output " + (free / "x").string() +
                    " --restart " + s5,
                msg),
            2)
      << msg;
}

TEST(Snapshots, QuasiSteadyFlierRunsThePapersWorkflowAndRestartsBitwise) {
  // dynamics.aerodynamics: quasi_steady, the paper's chain: tethered to t/T = 5, Case 1 from the
  // t/T = 5 snapshot to t/T = 7 straight, and again stopped at t/T = 6 and restarted from its
  // snapshot: the same bytes (the model's body acceleration reads the last wrench, kept in the snapshot).
  const fs::path teth = tmp("qs_tethered"), full = tmp("qs_full"), split = tmp("qs_split");
  const std::string qs = " -q --set dynamics.aerodynamics=quasi_steady";
  std::string log;
  ASSERT_EQ(run(bin() + " " + case_file("drosophila/tethered.yaml") + qs + " --output " + teth.string(), log), 0) << log;
  const std::string c1 = bin() + " " + case_file("drosophila/case1.yaml") + qs + " --set output.snapshots.every_steps=400";
  ASSERT_EQ(run(c1 + " --set time.steps=2800 --output " + full.string() + " --restart " + snap(teth, 2000), log), 0) << log;
  ASSERT_EQ(run(c1 + " --set time.steps=2400 --output " + split.string() + " --restart " + snap(teth, 2000), log), 0) << log;
  ASSERT_EQ(run(c1 + " --set time.steps=2800 --output " + split.string() + " --restart " + snap(split, 2400), log), 0)
      << log;
  EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(split / "timeseries.csv"));
  // Tethered rows carry the model's force with the body held; free rows move.
  const auto rows = freeflight::test::read_csv_rows(full / "timeseries.csv");
  ASSERT_EQ(rows.size(), 2801u);
  double fz = 0.0;
  for (std::size_t n = 1601; n <= 2000; ++n) fz += rows[n][21] / 400.0;  // cycle 5, column Fz
  // The shipped row is the CFD trim's (163.31 deg; the CFD carries 0.99 W there), on which the model, scaled back by
  // the amplitude squared, carries what it does on the paper's row 132.5 deg with the body fixed: 1.211 W
  // (docs/results.md, "The set-up"). Measured 1.768 W here, 0.961 of the squared law (rotation and added mass do
  // not scale with the amplitude squared).
  const double squared = (163.31 / 132.5) * (163.31 / 132.5);
  EXPECT_NEAR(fz / (0.96e-6 * 9.80665) / squared, 1.211, 0.08);
  EXPECT_EQ(rows[2000][5], rows[0][5]);  // Z held while tethered
  EXPECT_NE(rows[2800][5], rows[0][5]);
}

TEST(Snapshots, ADivergingRunExits3NamingStepBlockAndPointAndKeepsTheLastGoodSnapshot) {
  // Stokes' plate continued from step 4 with an absurd plate speed: the flux overflows at step 5.
  const fs::path out = tmp("diverged");
  const std::string c = case_file("validation/stokes_plate.yaml") + " -q --set output.snapshots.every_steps=2 --output " +
                        out.string();
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=4", log), 0) << log;
  const std::string good = slurp(snap(out, 4));
  std::string msg;
  EXPECT_EQ(run(bin() + " " + c + " --set time.steps=8 --restart " + snap(out, 4) +
                    " --set 'grid.blocks[0].boundaries.jmin.velocity=[1e200,0,0]'",
                msg),
            3)
      << msg;
  for (const char* says : {"step 5", "block 'plate'", "point (i, j, k) = (", "the last good snapshot is kept"}) {
    EXPECT_NE(msg.find(says), std::string::npos) << says << "\n" << msg;
  }
  EXPECT_EQ(slurp(snap(out, 4)), good);
  EXPECT_EQ(run(bin() + " " + c + " --set time.steps=8 --restart " + snap(out, 4)), 0);
}

TEST(Snapshots, ARestartOfAMovingBlockIsBitwiseIdentical) {
  // The block's pose is a function of time: the restart puts it where the interrupted run had it.
  const fs::path a = tmp("moving_full"), b = tmp("moving_split");
  const std::string c = case_file("validation/stokes_plate.yaml") +
                        " -q --set 'grid.blocks[0].boundaries.jmin={type: wall}'"
                        " --set 'grid.blocks[0].motion={velocity: [1,0,0], angular_frequency: 1}'"
                        " --set output.snapshots.every_steps=10";
  run_straight_and_split(bin(), c, a, b);
  EXPECT_EQ(h5diff(snap(a, 20), snap(b, 20), "/blocks"), 0);
  EXPECT_EQ(slurp(a / "probes.csv"), slurp(b / "probes.csv"));
}

TEST(Snapshots, OversetBlocksInMotionRestartBitwise) {
  // Taylor-Green on the box with the turning patch: the connectivity is rebuilt every step, receivers
  // change; 20 steps against 10 + restart + 10.
  const fs::path a = tmp("tgo_full"), b = tmp("tgo_split");
  const std::string c = case_file("validation/taylor_green_overset.yaml") +
                        " -q --set output.snapshots.every_steps=10 --set flow.max_subiterations=5"
                        " --set 'grid.blocks[1].motion.angular_velocity=[0,0,0.5]'";
  run_straight_and_split(bin(), c, a, b);
  EXPECT_EQ(h5diff(snap(a, 20), snap(b, 20), "/blocks"), 0);
  EXPECT_EQ(slurp(a / "flow_history.csv"), slurp(b / "flow_history.csv"));
}

TEST(Snapshots, TetheredFlierInTheFluidRestartsIntoFreeFlightWithItsFlow) {
  // The paper's workflow with the fluid, on a coarse grid and 8 steps per cycle (a software test, not
  // a physical one): tethered for one cycle with a snapshot at t/T = 1, then a free-flight case
  // restarted from it, against one run through both phases. The restart switches the phase, keeps the
  // flow (every block's p, u, v, w at both time levels, iblank) and continues bit for bit: flow,
  // rigid body, time series and forces.
  const std::string grid =
      " -q --set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'"
      " --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]'"
      " --set output.snapshots.every_steps=8";
  const std::string both = " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}, {name: free, mode: free, "
                           "until_cycle: 2}]' --set time.steps=11";
  const fs::path full = tmp("flier_full"), teth = tmp("flier_tethered"), free = tmp("flier_free");
  std::string log;
  const std::string c = bin() + " " + case_file("drosophila/tethered.yaml") + grid;
  ASSERT_EQ(run(c + both + " --output " + full.string(), log), 0) << log;
  ASSERT_EQ(run(c + " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}]' --output " + teth.string(), log), 0)
      << log;
  const std::string s8 = snap(teth, 8);
  ASSERT_TRUE(fs::exists(s8)) << log;
  // The tethered snapshot holds the flow of every block.
  for (const char* b : {"background", "body", "right_wing", "left_wing"}) {
    std::string out;
    EXPECT_EQ(run("h5ls " + s8 + "/blocks/" + b, out), 0) << out;
    EXPECT_NE(out.find("u_previous"), std::string::npos) << out;
    EXPECT_NE(out.find("iblank"), std::string::npos) << out;
  }
  log.clear();
  ASSERT_EQ(run(bin() + " " + case_file("drosophila/tethered.yaml") + grid.substr(3) + both + " --output " +
                    free.string() + " --restart " + s8,
                log),
            0)
      << log;
  EXPECT_NE(log.find("phase tethered"), std::string::npos) << log;
  EXPECT_NE(log.find("phase=free mode=free from t/T=1"), std::string::npos) << log;
  EXPECT_EQ(h5diff(snap(full, 11), snap(free, 11), "/blocks"), 0);
  EXPECT_EQ(h5diff(snap(full, 11), snap(free, 11), "/rigid_body"), 0);
  EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(free / "timeseries.csv"));
  EXPECT_EQ(slurp(full / "forces.csv"), slurp(free / "forces.csv"));
  EXPECT_EQ(slurp(full / "flow_history.csv"), slurp(free / "flow_history.csv"));
  // Free flight moved the body as its forces say: with the wrench held over each step (the default),
  // step n accelerates the CM by F_z(n-1) / M - g, F_z the sum over the solids of forces.csv, and RK4
  // integrates that constant acceleration exactly: Z and Vz from the recursion, from rest at step 8
  // (tethered rows stay at the initial position). Gravity alone, or a force of the wrong sign or unit, is far off.
  const auto rows = freeflight::test::read_csv_rows(free / "timeseries.csv");
  const auto forces = freeflight::test::read_csv_rows(free / "forces.csv");
  ASSERT_EQ(rows.size(), 12u);
  const double Z0 = rows[0][5];  // dynamics.initial.position
  EXPECT_EQ(rows[8][5], Z0);
  const double M = 0.96e-6, g = 9.80665, dt = 1.0 / (218.0 * 8);
  double Z = 0.0, Vz = 0.0, gravity_only = 0.0;
  for (std::size_t n = 9; n <= 11; ++n) {
    double Fz = 0.0;
    for (const auto& f : forces)
      if (f[0] == static_cast<double>(n - 1)) Fz += f[5];
    const double a = Fz / M - g;
    Z += Vz * dt + 0.5 * a * dt * dt;
    Vz += a * dt;
    gravity_only = -0.5 * g * std::pow((n - 8) * dt, 2);
    EXPECT_NEAR(rows[n][5] - Z0, Z, 1e-9 * std::abs(Z) + 1e-15) << "step " << n;
    EXPECT_NEAR(rows[n][8], Vz, 1e-9 * std::abs(Vz)) << "step " << n;
  }
  EXPECT_GT(std::abs(Z - gravity_only), 1e-3 * std::abs(gravity_only));  // the fluid's force shows
}

TEST(Snapshots, ARestartOntoOtherGridsInterpolatesTheFlow) {
  // --restart-interpolate: the Taylor-Green vortex run to t = 0.5 on 33 x 33 points, continued to t = 1 on
  // 65 x 65 from that snapshot. The probe's u against exp(-2 nu t) = 0.904837 at t = 1: measured -0.59% (the
  // trilinear interpolation of a 32-cell wave, about (kh)^2 / 8 = 0.5% between the coarse nodes, which the
  // fine run keeps; the coarse run itself -0.20%, the fine one -0.02%): within 1%. Without the flag the
  // other grid is refused, naming it.
  const fs::path out = tmp("regrid");
  const std::string c = case_file("validation/taylor_green.yaml") + " -q";
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --set time.steps=10 --set output.snapshots.every_steps=10 --output " +
                    (out / "coarse").string(), log),
            0)
      << log;
  const std::string fine = " --set 'grid.blocks[0].dims=[65,65,3]' --restart " + snap(out / "coarse", 10);
  EXPECT_EQ(run(bin() + " " + c + fine + " --restart-any-case --output " + (out / "refused").string(), log), 2) << log;
  EXPECT_NE(log.find("--restart-interpolate interpolates its flow"), std::string::npos) << log;
  const fs::path tg = out / "fine";
  ASSERT_EQ(run(bin() + " " + c + fine + " --restart-interpolate --output " + tg.string(), log), 0) << log;
  const std::string text = slurp(tg / "freeflight.log");
  EXPECT_NE(text.find("restart interpolated onto this case's grids from the snapshot's 1 block (12675 points; 0 from "
                      "cells with hole corners); the first step is BDF1"),
            std::string::npos)
      << text;
  const auto probes = freeflight::test::read_csv_rows(tg / "probes.csv");
  ASSERT_FALSE(probes.empty());
  EXPECT_EQ(probes.back()[0], 20.0);
  EXPECT_NEAR(probes.back()[8] / std::exp(-0.1), 1.0, 0.01);
  // Half the time step from the same snapshot (the same grid): the steps counted anew (step 10 at dt 0.05 is
  // step 20 at 0.025), the first BDF1; the probe as the straight coarse run's (measured 0.903004 against
  // 0.902999: the grid's error, not the time step's, dominates). Into the snapshot's own folder it is refused.
  const fs::path dt2 = out / "dt2";
  const std::string half = " --set time.dt=0.025 --restart " + snap(out / "coarse", 10) + " --restart-interpolate";
  ASSERT_EQ(run(bin() + " " + c + half + " --output " + dt2.string(), log), 0) << log;
  EXPECT_NE(slurp(dt2 / "freeflight.log").find("the snapshot's step 10 is this case's step 20"), std::string::npos);
  const auto dt2_probes = freeflight::test::read_csv_rows(dt2 / "probes.csv");
  ASSERT_FALSE(dt2_probes.empty());
  EXPECT_EQ(dt2_probes.back()[0], 40.0);
  EXPECT_NEAR(dt2_probes.back()[8] / std::exp(-0.1), 1.0, 0.01);
  EXPECT_EQ(steps_of(dt2 / "flow_history.csv").front(), 21);
  EXPECT_EQ(run(bin() + " " + c + half + " --output " + (out / "coarse").string(), log), 2) << log;
  EXPECT_NE(log.find("write it to another --output"), std::string::npos) << log;
  // The coarse fly's overset blocks, tethered, onto a finer background and wings at t/T = 0.5, at 1 and 2
  // ranks: every point of the new grids finds a cell of the old ones that is not a hole, the run continues,
  // and the two rank counts give the same forces (to the sub-iterations' round-off).
  const std::string fly = " " + case_file("drosophila/tethered.yaml") +
                          " -q --set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'"
                          " --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]'"
                          " --set 'grid.blocks[3].dims=[17,19,9]' --set output.snapshots.every_steps=4 --set time.steps=6";
  ASSERT_EQ(run(bin() + fly + " --output " + (out / "fly").string(), log), 0) << log;
  const std::string finer = " --set 'grid.blocks[0].dims=[33,39,27]' --set 'grid.blocks[2].dims=[21,23,11]' --set "
                            "'grid.blocks[3].dims=[21,23,11]' --restart " + snap(out / "fly", 4) + " --restart-interpolate";
  std::vector<std::vector<double>> forces[2];
  for (int ranks : {1, 2}) {
    SCOPED_TRACE(ranks);
    const fs::path o = out / ("fly_fine" + std::to_string(ranks));
    ASSERT_EQ(run(mpi(ranks) + fly + finer + " --output " + o.string(), log), 0) << log;
    const std::string t = slurp(o / "freeflight.log");
    EXPECT_NE(t.find("restart interpolated onto this case's grids from the snapshot's 4 blocks"), std::string::npos) << t;
    EXPECT_EQ(t.find("no usable cell"), std::string::npos) << t;
    EXPECT_EQ(steps_of(o / "timeseries.csv").back(), 6);
    forces[ranks - 1] = freeflight::test::read_csv_rows(o / "forces.csv");
  }
  ASSERT_EQ(forces[0].size(), forces[1].size());
  for (std::size_t r = 0; r < forces[0].size(); ++r)
    for (std::size_t c3 = 3; c3 < 6; ++c3)
      EXPECT_NEAR(forces[1][r][c3], forces[0][r][c3], 1e-9 * std::abs(forces[0][r][c3]) + 1e-15) << r << " " << c3;
}

TEST(Snapshots, TheBackgroundFollowsAFreeFlierAcrossSeveralCellsAndRestartsBitwise) {
  // Remeshing (grid.remesh, on by default; docs/overset.md): the coarse fly launched at 0.5 m/s along x
  // crosses several background cells (1.333 c_m in the uniform core) in 12 steps. Each time it has moved
  // a cell from its home the background moves by one cell along x, logged; the CM then lies within a
  // cell of its home again; the background's coordinates carry the offset; a restart from a snapshot
  // taken after a shift continues bit for bit; 2 ranks give the 1-rank result exactly; and while the fly
  // is in the uniform core the forces are close to those of the same run without remeshing (the flow near
  // the fly is moved by whole cells, exactly; the stretched far field is interpolated: below).
  const std::string c = case_file("drosophila/tethered.yaml") +
                        " --set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'"
                        " --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]'"
                        " --set 'grid.blocks[3].dims=[17,19,9]' --set output.snapshots.every_steps=4 --set time.steps=12"
                        " --set 'phases=[{name: free, mode: free, until_cycle: 2}]' --set 'dynamics.initial.velocity=[0.5,0,-0.2]'"
                        " --set 'dynamics.initial.position=[0,0,0]'";  // the CM's home cell starts at the origin
  const fs::path full = tmp("remesh_full"), split = tmp("remesh_split"), fixed = tmp("remesh_off");
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --output " + full.string(), log), 0) << log;
  const double h = 4.0 / 3.0;  // the coarse background's core cell along x, c_m
  int shifts = 0;
  double offset = 0.0;
  for (std::size_t at = log.find("remesh at step"); at != std::string::npos; at = log.find("remesh at step", at + 1)) {
    const std::string line = log.substr(at, log.find('\n', at) - at);
    EXPECT_NE(line.find("moved by [1, 0, 0] cells"), std::string::npos) << line;
    const double cm = std::stod(line.substr(line.find("CM at [") + 7));
    offset = std::stod(line.substr(line.find("offset is now [") + 15));
    EXPECT_NEAR(offset, (shifts + 1) * h, 1e-4) << line;
    EXPECT_GE(cm - offset, 0.0) << line;
    EXPECT_LT(cm - offset, h) << line;
    ++shifts;
  }
  EXPECT_GE(shifts, 2) << log;
  std::string dump;
  ASSERT_EQ(run("h5dump -m %.17g -d /blocks/background/x -s 0,0,0 -c 1,1,1 " + snap(full, 12), dump), 0) << dump;
  EXPECT_NEAR(std::stod(dump.substr(dump.find("(0,0,0):") + 8)), -30.0 + shifts * h, 1e-9) << dump;  // whole cells
  EXPECT_NEAR(offset, shifts * h, 1e-4);  // as logged (6 digits)

  ASSERT_EQ(run(bin() + " " + c + " --output " + split.string() + " --restart " + snap(full, 4), log), 0) << log;
  EXPECT_EQ(h5diff(snap(full, 12), snap(split, 12), "/blocks"), 0);
  EXPECT_EQ(h5diff(snap(full, 12), snap(split, 12), "/rigid_body"), 0);
  EXPECT_EQ(h5diff(snap(full, 12), snap(split, 12), "/remesh"), 0);
  EXPECT_EQ(slurp(full / "forces.csv"), slurp(split / "forces.csv"));
  EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(split / "timeseries.csv"));

  const fs::path one = tmp("remesh_tiles1"), two = tmp("remesh_tiles2");
  const std::string tiles = " --set flow.tile_points=3000 -q --set time.steps=8";
  ASSERT_EQ(run(bin() + " " + c + tiles + " --output " + one.string(), log), 0) << log;
  ASSERT_EQ(run(mpi(2) + " " + c + tiles + " --output " + two.string(), log), 0) << log;
  EXPECT_EQ(h5diff(snap(one, 8), snap(two, 8), "/blocks"), 0);
  EXPECT_EQ(h5diff(snap(one, 8), snap(two, 8), "/rigid_body"), 0);

  std::string off;
  ASSERT_EQ(run(bin() + " " + c + " --set grid.remesh=false --output " + fixed.string(), off), 0) << off;
  EXPECT_EQ(off.find("remesh at step"), std::string::npos) << off;
  const auto a = freeflight::test::read_csv_rows(full / "forces.csv"), b = freeflight::test::read_csv_rows(fixed / "forces.csv");
  ASSERT_EQ(a.size(), b.size());
  std::array<double, 4> largest{0, 0, 0, 0};
  for (const auto& r : b)
    for (int m = 3; m < 6; ++m) largest[static_cast<std::size_t>(r[2])] = std::max(largest[static_cast<std::size_t>(r[2])], std::abs(r[m]));
  double worst = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    // Not bit for bit: the stretched far field is interpolated at each shift and the fly then sits among other
    // far-field cells, which the pressure feels everywhere (measured 0.379% at most over steps 1-10, of each
    // block's largest force; limit 0.8%). From step 11 the fly without remeshing nears the end of the uniform
    // core (the body 1.6% apart there; with the CM at the body reference point, as before 25 Dec 2026, from step 12).
    if (a[n][0] > 10) continue;
    for (int m = 3; m < 6; ++m) {
      const double scale = largest[static_cast<std::size_t>(a[n][2])];
      worst = std::max(worst, std::abs(a[n][m] - b[n][m]) / scale);
      EXPECT_NEAR(a[n][m], b[n][m], 0.008 * scale) << "step " << a[n][0] << " block " << a[n][2];
    }
  }
  std::printf("remeshing against a fixed background, steps 1-10: forces apart by at most %.3f%% of each block's largest\n",
              100 * worst);
}

TEST(Snapshots, CtrlCStopsLikeSigterm) {
  // SIGINT once the run is stepping: a snapshot, the restart hint and exit 0, as for SIGTERM.
  const fs::path cut = tmp("sigint");
  const std::string c = case_file("validation/stokes_plate.yaml") +
                        " -q --set time.steps=300 --set output.snapshots.every_steps=300 --set output.sample_every_steps=0";
  const std::string log_file = (cut / "freeflight.log").string();
  const std::string cmd = "sh -c '" + bin() + " " + c + " --output " + cut.string() +
                          " & pid=$!; for i in $(seq 600); do grep -q \"run: unsteady\" " + log_file +
                          " 2>/dev/null && break; sleep 0.05; done; sleep 1; kill -INT $pid; wait $pid'";
  std::string log;
  EXPECT_EQ(run(cmd, log), 0) << log;
  ASSERT_NE(log.find("stopped by SIGINT"), std::string::npos) << "the run ended before the signal?\n" << log;
  const auto at = log.find("--restart ");
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_TRUE(fs::exists(log.substr(at + 10, log.find_first_of(" \n", at + 10) - at - 10))) << log;
}

TEST(Snapshots, AStopDuringStartUpOrADryRunIsHonoured) {
  // SIGTERM while the fly's dry run generates its grids (after the log says the case was resolved):
  // the run says so and ends with 128 + 15, nothing run; before, the dry run swallowed it (exit 0).
  const fs::path out = tmp("sig_startup");
  const std::string log_file = (out / "freeflight.log").string();
  const std::string cmd = "sh -c '" + bin() + " " + case_file("drosophila/tethered.yaml") + " --dry-run --output " +
                          out.string() + " & pid=$!; for i in $(seq 600); do grep -q \"resolved case written\" " +
                          log_file + " 2>/dev/null && break; sleep 0.01; done; kill -TERM $pid; wait $pid'";
  std::string log;
  EXPECT_EQ(run(cmd, log), 128 + 15) << log;
  EXPECT_NE(log.find("stopped by SIGTERM during start-up"), std::string::npos) << log;
}

TEST(Snapshots, HalfWrittenFilesOfAKilledRunAreRemovedAtTheNextStart) {
  // What a kill -9 leaves (issue 15): a snapshot's .tmp, an XDMF's .tmp.PID; other files stay.
  const fs::path out = tmp("stale_tmp");
  fs::create_directories(out / "snapshots");
  for (const fs::path& f : {out / "snapshots" / "snapshot_00000040.h5.tmp", out / "snapshots.xmf.tmp.4242",
                            out / "notes.tmp.txt"}) {
    std::ofstream(f) << "x";
  }
  std::string log;
  ASSERT_EQ(run(bin() + " " + case_file("validation/stokes_plate.yaml") + " --set time.steps=2 --output " + out.string(),
                log),
            0)
      << log;
  EXPECT_FALSE(fs::exists(out / "snapshots" / "snapshot_00000040.h5.tmp"));
  EXPECT_FALSE(fs::exists(out / "snapshots.xmf.tmp.4242"));
  EXPECT_TRUE(fs::exists(out / "notes.tmp.txt"));
  EXPECT_NE(log.find("snapshot_00000040.h5.tmp, left half-written by an interrupted run"), std::string::npos) << log;
}

// Crash consistency (issue 15): a run killed at 20 moments -- at each stage of a snapshot's commit
// (FREEFLIGHT_TEST_CRASH ends the process there as SIGKILL would: the temporary file written, renamed,
// its XDMF, the pruning, the index) at three snapshots, and by a real kill -9 at five moments of the
// run -- then restarted from the newest snapshot file it left (or from scratch when it left none),
// ends with the same outputs as one uninterrupted run: every CSV byte for byte, the same snapshot files
// and index, and the last snapshot's flow under h5diff.
TEST(Snapshots, KilledAtAnyMomentTheRunRestartsToTheSameOutputs) {
  const std::string c = bin() + " " + case_file("validation/taylor_green.yaml") +
                        " -q --set 'grid.blocks[0].dims=[24,24,3]' --set time.steps=40 --set output.snapshots.every_steps=5"
                        " --set output.snapshots.keep=3";
  const fs::path whole = tmp("kill_whole");
  std::string log;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run(c + " --output " + whole.string(), log), 0) << log;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto listing = [](const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / "snapshots")) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  auto newest = [](const fs::path& dir) {
    std::string best;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / "snapshots", ec)) {
      const std::string n = e.path().filename().string();
      if (n.size() == 20 && n.rfind("snapshot_", 0) == 0 && n.substr(17) == ".h5" && n > best) best = n;
    }
    return best.empty() ? std::string() : (dir / "snapshots" / best).string();
  };
  std::vector<std::pair<std::string, std::string>> kills;  // (label, command prefix)
  for (const char* stage : {"snapshot_written", "snapshot_renamed", "snapshot_xmf", "snapshot_pruned", "snapshot_indexed"})
    for (int step : {10, 20, 35})
      kills.emplace_back(std::string(stage) + ":" + std::to_string(step),
                         "FREEFLIGHT_TEST_CRASH=" + std::string(stage) + ":" + std::to_string(step) + " ");
  for (double f : {0.1, 0.25, 0.4, 0.55, 0.7})
    kills.emplace_back("kill -9 at " + std::to_string(f), "timeout -s KILL " + std::to_string(f * seconds) + " ");
  int restarted_from_snapshot = 0, interrupted = 0;
  for (std::size_t m = 0; m < kills.size(); ++m) {
    const auto& [label, prefix] = kills[m];
    const fs::path out = tmp("kill_" + std::to_string(m));
    const int code = run(prefix + c + " --output " + out.string(), log);
    // A fault-injected stage always ends the run; a timed kill -9 may come after a fast run's end.
    if (m < 15) {
      EXPECT_NE(code, 0) << label << ": the run was not interrupted\n" << log;
    }
    if (code != 0) {
      ++interrupted;
      const std::string from = newest(out);
      if (!from.empty()) ++restarted_from_snapshot;
      ASSERT_EQ(run(c + " --output " + out.string() + (from.empty() ? "" : " --restart " + from), log), 0)
          << label << "\n" << log;
    }
    int csvs = 0;
    for (const auto& e : fs::recursive_directory_iterator(whole)) {
      if (e.path().extension() != ".csv" || e.path().parent_path().filename() == "snapshots") continue;
      const fs::path twin = out / fs::relative(e.path(), whole);
      EXPECT_EQ(slurp(e.path()), slurp(twin)) << label << ": " << fs::relative(e.path(), whole);
      ++csvs;
    }
    EXPECT_GE(csvs, 2) << label;
    EXPECT_EQ(slurp(whole / "snapshots" / "index.csv"), slurp(out / "snapshots" / "index.csv")) << label;
    EXPECT_EQ(listing(whole), listing(out)) << label;
    EXPECT_EQ(h5diff(snap(whole, 40), snap(out, 40), "/blocks"), 0) << label;
  }
  EXPECT_GE(interrupted, 18);
  EXPECT_GE(restarted_from_snapshot, 15);
}

// A full disk (issue 15): on a 3 MiB tmpfs a run whose next snapshot cannot fit stops with exit 4 and a
// message naming the space and its last good snapshot, at 1 and at 2 ranks, with no hang and no crash
// (HDF5 does not survive a full disk inside a parallel write: its collective calls part ways, so the
// snapshot is refused before it starts). Skipped where a tmpfs cannot be mounted (not root, or a
// container that forbids it).
TEST(Snapshots, AFullDiskStopsTheRunWithExit4AtOneAndTwoRanks) {
  const fs::path mnt = tmp("full_disk");
  fs::create_directories(mnt);
  std::string log;
  if (run("mount -t tmpfs -o size=3m tmpfs " + mnt.string(), log) != 0) GTEST_SKIP() << "cannot mount a tmpfs: " << log;
  struct Unmount {
    fs::path m;
    ~Unmount() {
      std::string l;
      freeflight::test::run_command("umount " + m.string(), l);
    }
  } unmount{mnt};
  const std::string c = case_file("validation/taylor_green_overset.yaml") +
                        " -q --set output.snapshots.every_steps=1 --set output.snapshots.keep=100";
  for (int ranks : {1, 2}) {
    const fs::path out = mnt / ("run" + std::to_string(ranks));
    const int code = run("timeout 120 " + mpi(ranks) + " " + c + " --output " + out.string(), log);
    EXPECT_EQ(code, 4) << ranks << " ranks\n" << log;
    EXPECT_NE(log.find("no space for snapshot"), std::string::npos) << log;
    EXPECT_NE(log.find("intact"), std::string::npos) << log;
    EXPECT_EQ(log.find("Segmentation"), std::string::npos) << log;
    std::string newest;
    for (const auto& e : fs::directory_iterator(out / "snapshots")) {
      const std::string n = e.path().filename().string();
      EXPECT_EQ(n.find(".tmp"), std::string::npos) << n;
      if (n.size() == 20 && n.substr(17) == ".h5" && n > newest) newest = n;
    }
    ASSERT_FALSE(newest.empty());
    EXPECT_EQ(run("h5ls " + (out / "snapshots" / newest).string() + "/blocks", log), 0) << log;  // readable
    fs::remove_all(out);
  }
}

TEST(Snapshots, TheControllerSetsTheWingsOfTheFlierInTheFluidAndRestartsBitwise) {
  // control.mode: lqr with the CFD (issue 18 item 6's machinery; a software test on the coarse fly at 8
  // steps per cycle, not a physical one): tethered for a cycle, then free with the controller from cycle
  // 2. Its decisions reach the wings: the forces equal the uncontrolled run's until the first decided
  // cycle starts and differ after. Stopped at step 16 and restarted from that snapshot, and on two ranks,
  // the run writes the same bytes (the schedule and the integrators are in the snapshot).
  const std::string grid =
      " -q --set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'"
      " --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]'"
      " --set output.snapshots.every_steps=8 --set output.snapshots.keep=10"
      " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}, {name: free, mode: free, until_cycle: 4}]'";
  const std::string c = case_file("drosophila/case1.yaml") + grid + " --set control.from_cycle=2";
  const fs::path full = tmp("cfd_control"), split = tmp("cfd_control_split"), two = tmp("cfd_control_2"),
                 open_loop = tmp("cfd_open_loop");
  std::string log;
  ASSERT_EQ(run(bin() + " " + c + " --set control.mode=lqr --output " + full.string(), log), 0) << log;
  ASSERT_EQ(run(bin() + " " + c + " --output " + open_loop.string(), log), 0) << log;
  const auto decisions = steps_of(full / "control.csv");
  ASSERT_EQ(decisions, (std::vector<long>{8, 16, 24, 32}));
  const auto on = freeflight::test::read_csv_rows(full / "timeseries.csv");
  const auto off = freeflight::test::read_csv_rows(open_loop / "timeseries.csv");
  ASSERT_EQ(on.size(), 33u);
  ASSERT_EQ(off.size(), 33u);
  for (std::size_t n = 0; n <= 8; ++n) EXPECT_EQ(on[n][21], off[n][21]) << "step " << n;  // F_z
  double apart = 0.0;
  for (std::size_t n = 10; n <= 32; ++n) apart = std::max(apart, std::abs(on[n][21] - off[n][21]) / std::abs(off[n][21]));
  EXPECT_GT(apart, 1e-3);
  ASSERT_EQ(run(bin() + " " + c + " --set control.mode=lqr --set time.steps=16 --output " + split.string(), log), 0) << log;
  ASSERT_EQ(run(bin() + " " + c + " --set control.mode=lqr --output " + split.string() + " --restart " + snap(split, 16), log), 0)
      << log;
  ASSERT_EQ(run(mpi(2) + " " + c + " --set control.mode=lqr --output " + two.string(), log), 0) << log;
  for (const fs::path& other : {split, two}) {
    EXPECT_EQ(slurp(full / "control.csv"), slurp(other / "control.csv")) << other;
    EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(other / "timeseries.csv")) << other;
    EXPECT_EQ(slurp(full / "forces.csv"), slurp(other / "forces.csv")) << other;
  }
}

TEST(Snapshots, TheHoverControllerHoldsTheModelFor50CyclesAndRestartsBitwise) {
  // control.mode: lqr on the quasi-steady model (issue 18 items 4-5): tethered at the model's trim (the
  // shipped set-up: `freeflight trim tethered.yaml --set dynamics.aerodynamics=quasi_steady`) for 5
  // cycles, then 50 free cycles with the controller from cycle 6: the CM stays within 0.25 c_m of the
  // release point and the pitch within 2 degrees of trim (open loop the same flight drifts 5.2 c_m by
  // cycle 55, docs/control.md). Stopped at cycle 20 and restarted from its snapshot, the run writes the
  // same timeseries.csv and control.csv bytes (the integrators and the schedule are in the snapshot).
  const fs::path full = tmp("hover_full"), split = tmp("hover_split");
  const std::string c = bin() + " " + case_file("drosophila/case1.yaml") +
                        " -q --set dynamics.aerodynamics=quasi_steady --set control.mode=lqr"
                        " --set 'kinematics.schedule=[{cycles: [1, 55], amplitude: 118.8454, mean_positional: 8.0763, aspa: 48.0031}]'"
                        " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 5}, {name: free, mode: free, until_cycle: 55}]'"
                        " --set output.snapshots.every_cycles=5 --set output.snapshots.keep=20";
  std::string log;
  ASSERT_EQ(run(c + " --output " + full.string(), log), 0) << log;
  const auto rows = freeflight::test::read_csv_rows(full / "timeseries.csv");
  ASSERT_EQ(rows.size(), 22001u);
  double worst_x = 0, worst_pitch = 0;
  for (std::size_t n = 2000; n < rows.size(); ++n) {
    worst_x = std::max({worst_x, std::abs(rows[n][3] - rows[0][3]), std::abs(rows[n][5] - rows[0][5])});
    worst_pitch = std::max(worst_pitch, std::abs(rows[n][16] - 50.0));
  }
  EXPECT_LT(worst_x / 0.8e-3, 0.25);
  EXPECT_LT(worst_pitch, 2.0);
  const auto decisions = steps_of(full / "control.csv");  // the steps ending cycles 5 to 55
  ASSERT_EQ(decisions.size(), 51u);
  EXPECT_EQ(decisions.front(), 2000);
  EXPECT_EQ(decisions.back(), 22000);
  ASSERT_EQ(run(c + " --set time.steps=8000 --output " + split.string(), log), 0) << log;
  // From an older snapshot than the last: the later rows of control.csv are dropped and written again.
  ASSERT_EQ(run(c + " --output " + split.string() + " --restart " + snap(split, 6000), log), 0) << log;
  EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(split / "timeseries.csv"));
  EXPECT_EQ(slurp(full / "control.csv"), slurp(split / "control.csv"));
  // One cycle of extra delay (control.extra_delay_cycles) with the inputs weighted 10 times more: within the
  // same distance and 3 deg (measured 0.112 c_m, 2.54 deg; at the default weights the delayed loop diverges
  // about the shipped fly's CM, docs/control.md). Without the delay, at the default weights: 0.066 c_m, 0.85 deg.
  const fs::path late = tmp("hover_late");
  ASSERT_EQ(run(c + " --set control.extra_delay_cycles=1 --set control.input_weight=10 --output " + late.string(), log), 0)
      << log;
  const auto lrows = freeflight::test::read_csv_rows(late / "timeseries.csv");
  worst_x = worst_pitch = 0;
  for (std::size_t n = 2000; n < lrows.size(); ++n) {
    worst_x = std::max({worst_x, std::abs(lrows[n][3] - lrows[0][3]), std::abs(lrows[n][5] - lrows[0][5])});
    worst_pitch = std::max(worst_pitch, std::abs(lrows[n][16] - 50.0));
  }
  EXPECT_LT(worst_x / 0.8e-3, 0.25);
  EXPECT_LT(worst_pitch, 3.0);
}

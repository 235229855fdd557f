// Overset grids on several ranks (docs/parallel.md): the blocks are solved in tiles whose cut does not
// depend on the rank count, so a case gives the same bits at 1, 2, 3 and 4 ranks: every CSV byte for
// byte and the snapshots' /blocks equal under h5diff (no tolerance). Restarts cross rank counts, and
// the tethered -> free restart of the fly works on two ranks.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {

using freeflight::test::slurp;

int run(const std::string& cmd, std::string& out) { return freeflight::test::run_command(cmd, out); }

std::string on(int ranks) { return std::string(FREEFLIGHT_MPIEXEC) + " -n " + std::to_string(ranks) + " " + FREEFLIGHT_BINARY; }

std::string case_file(const std::string& name) { return std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/" + name; }

fs::path tmp(const std::string& name) {
  const fs::path p = fs::path(FREEFLIGHT_TEST_TMP) / "mpi_overset" / name;
  fs::remove_all(p);
  return p;
}

std::string snap(const fs::path& out, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%08ld.h5", step);
  return (out / "snapshots" / name).string();
}

int h5diff(const std::string& a, const std::string& b, const std::string& object) {
  std::string out;
  const int code = run("h5diff -r " + a + " " + b + " " + object, out);
  if (code != 0) std::printf("%s\n", out.substr(0, 2000).c_str());
  return code;
}

/// Every CSV under `a` (recursively) equals its twin under `b`, byte for byte.
void expect_same_csvs(const fs::path& a, const fs::path& b, const std::string& what) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (e.path().extension() != ".csv") continue;
    const fs::path twin = b / fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(twin)) << twin;
    EXPECT_EQ(slurp(e.path()), slurp(twin)) << what << ": " << fs::relative(e.path(), a);
    ++files;
  }
  EXPECT_GT(files, 0) << what;
}

// The patch of the overset Taylor-Green case, fixed and turning, its background cut into 4 tiles.
TEST(OversetRanks, TaylorGreenIsBitwiseTheSameAtOneTwoThreeAndFourRanks) {
  for (const std::string& variant : {std::string(""), std::string(" --set 'grid.blocks[1].motion={angular_velocity: [0, 0, 0.5]}'")}) {
    const std::string c = case_file("validation/taylor_green_overset.yaml") +
                          " -q --set time.steps=6 --set flow.max_subiterations=30 --set flow.tile_points=1000"
                          " --set output.snapshots.every_steps=6" + variant;
    std::vector<fs::path> outs;
    for (int ranks : {1, 2, 3, 4}) {
      outs.push_back(tmp("tg" + std::to_string(ranks) + (variant.empty() ? "" : "_turning")));
      std::string log;
      ASSERT_EQ(run(on(ranks) + " " + c + " --output " + outs.back().string(), log), 0) << log;
      if (ranks == 4) {
        EXPECT_NE(log.find("tiles"), std::string::npos) << log;
      }
    }
    for (std::size_t r = 1; r < outs.size(); ++r) {
      const std::string what = std::to_string(r + 1) + " ranks" + (variant.empty() ? "" : ", turning patch");
      expect_same_csvs(outs[0], outs[r], what);
      EXPECT_EQ(h5diff(snap(outs[0], 6), snap(outs[r], 6), "/blocks"), 0) << what;
    }
  }
}

// The coarse sphere with its O-grid cut along its wall into 3 tiles (the background into 11): the
// enclosed block's mass correction (receiver_flux) and the wall forces are summed over tiles that sit on
// different ranks, and give the same bits at 1, 2 and 3 ranks.
TEST(OversetRanks, ASphereCutAlongItsWallIsTheSameAtOneTwoAndThreeRanks) {
  const std::string c = case_file("validation/sphere_re100_coarse.yaml") +
                        " -q --set flow.tile_points=10000 --set flow.steady_max_iterations=60";
  std::vector<fs::path> outs;
  for (int ranks : {1, 2, 3}) {
    outs.push_back(tmp("sphere_tiles" + std::to_string(ranks)));
    std::string log;
    ASSERT_EQ(run(on(ranks) + " " + c + " --output " + outs.back().string(), log), 0) << log;
  }
  const std::string resolved = slurp(outs[0] / "case.resolved.yaml");
  EXPECT_NE(resolved.find("tile_points: 10000"), std::string::npos);
  EXPECT_NE(slurp(outs[0] / "freeflight.log").find("block 'sphere' in 3 tiles"), std::string::npos);
  for (std::size_t r = 1; r < outs.size(); ++r) {
    expect_same_csvs(outs[0], outs[r], std::to_string(r + 1) + " ranks");
    EXPECT_EQ(h5diff(snap(outs[0], 60), snap(outs[r], 60), "/blocks"), 0) << r + 1 << " ranks";
  }
}

TEST(OversetRanks, ARestartOnAnotherRankCountContinuesBitwise) {
  const std::string c = case_file("validation/taylor_green_overset.yaml") +
                        " -q --set time.steps=8 --set flow.max_subiterations=30 --set flow.tile_points=1000"
                        " --set output.snapshots.every_steps=4";
  const fs::path whole = tmp("restart_whole"), first = tmp("restart_first"), second = tmp("restart_second");
  std::string log;
  ASSERT_EQ(run(on(1) + " " + c + " --output " + whole.string(), log), 0) << log;
  ASSERT_EQ(run(on(3) + " " + c + " --set time.steps=4 --output " + first.string(), log), 0) << log;
  ASSERT_EQ(run(on(2) + " " + c + " --output " + second.string() + " --restart " + snap(first, 4), log), 0) << log;
  EXPECT_EQ(h5diff(snap(whole, 8), snap(second, 8), "/blocks"), 0);
  EXPECT_EQ(slurp(whole / "flow_history.csv"), slurp(second / "flow_history.csv"));
}

// The coarse fly (tethered, then free from its snapshot): 1 rank against 2 (tethered phase and restart)
// and 3 and 4 (one run through both phases), every block in tiles (the background in 16, 10 of them far
// from the wings and body, which take one sub-iteration in 2 as the shipped case says; the sub-iterations
// Anderson-mixed, flow.anderson_depth, whose sums go tile by tile).
TEST(OversetRanks, TheCoarseFlyIsTheSameAtAnyRankCountAndRestartsIntoFreeFlightOnTwo) {
  const std::string grid =
      " -q --set time.steps_per_cycle=8 --set flow.max_subiterations=5 --set 'grid.blocks[0].dims=[25,30,21]'"
      " --set 'grid.blocks[1].dims=[17,17,7]' --set 'grid.blocks[2].dims=[17,19,9]' --set 'grid.blocks[3].dims=[17,19,9]'"
      " --set output.snapshots.every_steps=8 --set flow.tile_points=1000";
  const std::string both = " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}, {name: free, mode: free, "
                           "until_cycle: 2}]' --set time.steps=11";
  const std::string c = case_file("drosophila/tethered.yaml") + grid + both;
  std::string log;
  const fs::path one = tmp("fly1");
  ASSERT_EQ(run(on(1) + " " + c + " --output " + one.string(), log), 0) << log;
  const std::string full = slurp(one / "freeflight.log");
  EXPECT_NE(full.find("far tiles: "), std::string::npos);
  EXPECT_EQ(full.find("far tiles: 0 of"), std::string::npos);
  for (int ranks : {3, 4}) {
    const fs::path out = tmp("fly" + std::to_string(ranks));
    ASSERT_EQ(run(on(ranks) + " " + c + " --output " + out.string(), log), 0) << log;
    expect_same_csvs(one, out, std::to_string(ranks) + " ranks");
    EXPECT_EQ(h5diff(snap(one, 11), snap(out, 11), "/blocks"), 0) << ranks;
    EXPECT_EQ(h5diff(snap(one, 11), snap(out, 11), "/rigid_body"), 0) << ranks;
  }
  const fs::path teth = tmp("fly2_tethered"), free = tmp("fly2_free");
  ASSERT_EQ(run(on(2) + " " + case_file("drosophila/tethered.yaml") + grid +
                    " --set 'phases=[{name: tethered, mode: tethered, until_cycle: 1}]' --output " + teth.string(),
                log),
            0)
      << log;
  ASSERT_EQ(run(on(2) + " " + c + " --output " + free.string() + " --restart " + snap(teth, 8), log), 0) << log;
  EXPECT_EQ(h5diff(snap(one, 11), snap(free, 11), "/blocks"), 0);
  EXPECT_EQ(h5diff(snap(one, 11), snap(free, 11), "/rigid_body"), 0);
  EXPECT_EQ(slurp(one / "timeseries.csv"), slurp(free / "timeseries.csv"));
  EXPECT_EQ(slurp(one / "forces.csv"), slurp(free / "forces.csv"));
}

}  // namespace

// The flow solver decomposed over 1, 2, 3 and 4 ranks (MPI Cartesian topology: 2x1, 3x1, 2x2 parts,
// two-layer halo exchange, LU-SGS with lagged interface values): the converged cavity is the same to
// <= 1e-6.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {
using freeflight::test::read_csv_rows;
int run(const std::string& cmd, std::string& out) { return freeflight::test::run_command(cmd, out); }
}  // namespace

TEST(Decomposition, CavityAgreesAtOneTwoThreeAndFourRanks) {
  const fs::path base = fs::path(FREEFLIGHT_TEST_TMP) / "mpi_cavity";
  const std::string common = std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR +
                             "/cases/validation/cavity.yaml -q --set 'grid.blocks[0].dims=[21,21,3]'"
                             " --set 'grid.blocks[0].cartesian.extent_max=[1,1,0.1]' --set flow.steady_tolerance=1e-11"
                             " --set flow.steady_max_iterations=40000";
  std::vector<std::vector<std::vector<double>>> u, v;
  for (int ranks : {1, 2, 3, 4}) {
    const fs::path out = base / std::to_string(ranks);
    fs::remove_all(out);
    std::string log;
    const std::string cmd = std::string(FREEFLIGHT_MPIEXEC) + " -n " + std::to_string(ranks) + " " + common +
                            " --output " + out.string();
    ASSERT_EQ(run(cmd, log), 0) << cmd << "\n" << log;
    u.push_back(read_csv_rows(out / "lines" / "u_vertical.csv"));
    v.push_back(read_csv_rows(out / "lines" / "v_horizontal.csv"));
  }
  for (int r = 1; r < 4; ++r) {
    double du = 0.0, dv = 0.0;
    ASSERT_EQ(u[0].size(), 129u);
    ASSERT_EQ(u[r].size(), u[0].size());
    ASSERT_EQ(v[r].size(), 129u);
    for (std::size_t m = 0; m < u[0].size(); ++m) {
      du = std::max(du, std::abs(u[r][m][5] - u[0][m][5]));
      dv = std::max(dv, std::abs(v[r][m][6] - v[0][m][6]));
    }
    std::printf("cavity 21x21, %d ranks vs 1: max |du| = %.2e, max |dv| = %.2e\n", r + 1, du, dv);
    // Measured 2.0e-13 to 3.8e-13 (the order of the reductions): round-off, not a lagged halo.
    EXPECT_LT(du, 1e-12);
    EXPECT_LT(dv, 1e-12);
  }
}

TEST(Decomposition, AMovingBlockKeepsAUniformStreamAtOneTwoAndThreeRanks) {
  // A stretched 17 x 15 x 9 block with far-field faces in translation plus rotation about all three
  // axes (it moves by 1.1 reference lengths in 50 steps): the grid terms satisfy the discrete GCL, and
  // the parts of a decomposed block take their halo ghosts' grid terms from the neighbours, so the
  // stream stays uniform to <= 1e-10 (measured 3e-16) against the same run on a fixed block. (Without
  // the halo exchange of the grid terms the 2-rank run is off by 0.15.)
  const std::string b = "grid.blocks[0]";
  std::string common = std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR +
                       "/cases/validation/cavity.yaml -q --set time.mode=unsteady --set time.dt=0.05 --set time.steps=50"
                       " --set output.snapshots.every_steps=50 --set '" + b + ".dims=[17,15,9]' --set '" + b +
                       ".cartesian.extent_max=[1,1,0.5]' --set '" + b + ".cartesian.wall_clustering=[1.5,1,0]'"
                       " --set 'flow.initial_velocity=[0.3,0.2,0.1]' --set flow.max_subiterations=5";
  for (const char* f : {"imin", "imax", "jmin", "jmax", "kmin", "kmax"}) {
    common += " --set '" + b + ".boundaries." + f + "={type: farfield}'";
  }
  const std::string motion = " --set '" + b +
                             ".motion={velocity: [0.1,-0.2,0.05], angular_velocity: [0.2,0.3,-0.4], center: [0.5,0.5,0.25]}'";
  const fs::path base = fs::path(FREEFLIGHT_TEST_TMP) / "mpi_moving";
  fs::remove_all(base);
  std::string log;
  ASSERT_EQ(run(common + " --output " + (base / "fixed").string(), log), 0) << log;
  const std::string fixed = (base / "fixed" / "snapshots" / "snapshot_00000050.h5").string();
  for (int ranks : {1, 2, 3}) {
    const fs::path out = base / ("moving" + std::to_string(ranks));
    const std::string cmd = std::string(FREEFLIGHT_MPIEXEC) + " -n " + std::to_string(ranks) + " " + common + motion +
                            " --output " + out.string();
    ASSERT_EQ(run(cmd, log), 0) << cmd << "\n" << log;
    const std::string moved = (out / "snapshots" / "snapshot_00000050.h5").string();
    for (const char* v : {"p", "u", "v", "w"}) {
      std::string diff;
      EXPECT_EQ(run("h5diff -d 1e-10 " + fixed + " " + moved + " /blocks/cavity/" + v, diff), 0)
          << ranks << " ranks, " << v << ":\n" << diff.substr(0, 1500);
    }
    // The block did move: its coordinates differ from the fixed run's.
    std::string diff;
    EXPECT_EQ(run("h5diff -d 0.5 " + fixed + " " + moved + " /blocks/cavity/x", diff), 1) << diff.substr(0, 500);
  }
}

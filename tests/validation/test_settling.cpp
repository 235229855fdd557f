// A free solid in the fluid against an experiment: the sphere of ten Cate et al. (2002, Phys. Fluids 14,
// 4012), experiment E4 (D = 15 mm, rho_s = 1120 kg/m^3 in oil of 960 kg/m^3 and 0.058 Pa s, a closed
// 100 x 100 x 160 mm box), settling from rest: the measured velocity levels off at 0.1230 m/s (the mean of
// the measurement over t = 0.75-1.06 s, tests/validation/data/ten_cate2002_e4_velocity.csv; the paper's
// u_inf = 0.128 m/s, Re 31.9, is the terminal velocity in an unbounded fluid, which the box's walls lower).
// cases/validation/settling_sphere.yaml on grids the suite can afford (the box 33 x 33 x 53, the sphere
// 33 x 17 x 17, dt = 8 ms, to t = 0.96 s, when the sphere is 1.5 D above the floor; about 1.5 minutes): the
// largest settling velocity within 5% of the measured one (the limit for this grid), no sideways drift
// or rotation (the case is symmetric), and a restart from a snapshot continuing the straight run bit for bit.
//
// Measured: 0.1182 m/s on this grid (-3.9%), 0.1196 m/s on the shipped one (-2.8%; docs/overset.md). A coupling
// that dropped the buoyancy (7x the net weight) or weighed the virtual mass (4x) would be far outside the limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCoarse =
    " --set grid.blocks[0].dims=[33,33,53] --set grid.blocks[1].dims=[33,17,17]"
    " --set grid.blocks[1].sphere.wall_spacing=0.02 --set time.dt=0.008 --set time.end=0.96";

std::string case_command(const fs::path& out, const std::string& extra) {
  return std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR + "/cases/validation/settling_sphere.yaml -q" +
         " --output " + out.string() + kCoarse + extra;
}

}  // namespace

TEST(Solid, ASphereSettlesAtTenCatesTerminalVelocity) {
  const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / "settling_sphere";
  fs::remove_all(out);
  std::string log;
  ASSERT_EQ(freeflight::test::run_command(case_command(out, " --set output.snapshots.every_steps=50"), log), 0) << log;
  // step,t,t_over_T,X,Y,Z,Vx,Vy,Vz,e0..e3,Wx,Wy,Wz,...
  const auto rows = freeflight::test::read_csv_rows(out / "timeseries.csv");
  ASSERT_EQ(rows.size(), 121u);
  double ut = 0.0, drift = 0.0, spin = 0.0;
  for (const auto& r : rows) {
    ut = std::max(ut, -r[8]);
    drift = std::max(drift, std::hypot(r[3], r[4]));
    spin = std::max({spin, std::abs(r[13]), std::abs(r[14]), std::abs(r[15])});
  }
  const double measured = 0.1230;  // m/s, ten Cate E4's level (above)
  std::printf("settling sphere (coarse): terminal velocity %.4f m/s (ten Cate E4 measured %.4f, %+.1f%%), sideways "
              "%.1e m, rotation %.1e rad/s, final z %.5f m\n",
              ut, measured, 100 * (ut / measured - 1), drift, spin, rows.back()[5]);
  EXPECT_NEAR(ut, measured, 0.05 * measured);
  // Not exactly zero: the O-grid's axis (along x) breaks the box's symmetry at the level of the discretisation
  // (measured: 1.5e-6 m and 1.4e-4 rad/s at t = 0.8 s; the settling rate u / D is 8 rad/s).
  EXPECT_LT(drift, 1e-5);   // m, against a fall of about 100 mm
  EXPECT_LT(spin, 1e-3);    // rad/s
  EXPECT_LT(rows.back()[5], 0.1275 - 0.09);  // it has fallen (0.12 m/s for 0.96 s would be 0.115 m)

  // Restart from step 100: the same rows as the straight run from there on.
  const fs::path again = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / "settling_sphere_restart";
  fs::remove_all(again);
  const fs::path snap = out / "snapshots" / "snapshot_00000100.h5";
  ASSERT_TRUE(fs::exists(snap));
  ASSERT_EQ(freeflight::test::run_command(case_command(again, " --restart " + snap.string()), log), 0) << log;
  const auto resumed = freeflight::test::read_csv_rows(again / "timeseries.csv");
  ASSERT_EQ(resumed.size(), rows.size());
  for (std::size_t n = 101; n < rows.size(); ++n) EXPECT_EQ(resumed[n], rows[n]) << "row " << n;
}

// The coupling of a light solid (issue 16 item 6): at a density ratio of 1.3 the explicit coupling without
// the virtual added mass is unstable (the settling velocity's step-to-step alternation grows, 1.030 a step
// measured over 60 steps), and the sub-iterated coupling (solid.coupling_iterations) holds it (0.959 a step,
// about 2 flow steps a step; docs/overset.md). 40 steps of 8 ms on the coarse grid, the alternation of the
// last 10 steps against steps 5-15.
TEST(Solid, SubIteratedCouplingHoldsALightSphereThatTheExplicitOneLoses) {
  auto alternation = [](const fs::path& out, const std::string& extra) {
    std::string log;
    const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR +
                            "/cases/validation/settling_sphere.yaml -q --output " + out.string() +
                            " --set grid.blocks[0].dims=[33,33,53] --set grid.blocks[1].dims=[33,17,17]"
                            " --set grid.blocks[1].sphere.wall_spacing=0.02 --set time.dt=0.008 --set time.steps=40"
                            " --set solid.reference_speed=0.1566 --set solid.density=1248 --set solid.virtual_added_mass=0" +
                            extra;
    fs::remove_all(out);
    EXPECT_EQ(freeflight::test::run_command(cmd, log), 0) << log;
    const auto rows = freeflight::test::read_csv_rows(out / "timeseries.csv");
    std::vector<double> d2;  // |v_{n+1} - 2 v_n + v_{n-1}| of the settling velocity
    for (std::size_t n = 1; n + 1 < rows.size(); ++n) d2.push_back(std::abs(rows[n + 1][8] - 2 * rows[n][8] + rows[n - 1][8]));
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    if (d2.size() < 30) return std::array<double, 3>{0.0, 0.0, 0.0};
    return std::array<double, 3>{median({d2.begin() + 5, d2.begin() + 15}), median({d2.end() - 10, d2.end()}),
                                 rows.back()[8]};
  };
  const fs::path base = fs::path(FREEFLIGHT_TEST_TMP) / "validation";
  const auto explicit_run = alternation(base / "light_sphere_explicit", "");
  const auto sub = alternation(base / "light_sphere_subiterated", " --set solid.coupling_iterations=10");
  std::printf("light sphere (1.3): alternation explicit %.2e -> %.2e, sub-iterated %.2e -> %.2e; V_z at 0.32 s %.4f / %.4f m/s\n",
              explicit_run[0], explicit_run[1], sub[0], sub[1], explicit_run[2], sub[2]);
  EXPECT_GT(explicit_run[1], explicit_run[0]);
  EXPECT_LT(sub[1], 0.5 * sub[0]);
  EXPECT_LT(sub[2], -0.1);  // it settles (0.17 m/s measured at 0.48 s)
}

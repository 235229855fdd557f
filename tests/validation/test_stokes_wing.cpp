// Stokes' first problem on the fruit-fly wing's own grid (cases/validation/stokes_wing.yaml): the shipped
// wing block (Table 1's 33 x 35 x 13, first spacing 0.005 c_m) in a spanwise stream started at t = 0. The
// exact viscous force is a 2-D diffusion problem per span station (the axial velocity of a cylinder obeys the
// heat equation in its section), solved for this section by scripts/stokes_wing_reference.py: F = 1.9230 and
// 1.2313 rho U^2 c_m^2 at t = 0.02 and 0.05 (strip theory; the root and tip caps left out). Measured on the
// shipped grid: +9.9% and +7.7% with flow.viscous_volume = face (+27% and +25% with the earlier point_mean,
// which the limit of 15% fails); a coarse wall-normal resolution, not a tolerance of the method: 25 points
// in k halve it (docs/results.md, "Stokes' first problem on the wing"). 25 steps to t = 0.05 for CI.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../support/process.hpp"

namespace fs = std::filesystem;

TEST(StokesWing, TheViscousForceOfTheWingGridAgainstTheExactStripSolution) {
  const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / "stokes_wing";
  fs::remove_all(out);
  std::string log;
  const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR +
                          "/cases/validation/stokes_wing.yaml -q --set time.end=0.05 --output " + out.string();
  ASSERT_EQ(freeflight::test::run_command(cmd, log), 0) << log;
  // step,t,block,Fx,Fy,Fz,Fpx,Fpy,Fpz,Mx,My,Mz,area
  const auto rows = freeflight::test::read_csv_rows(out / "forces.csv");
  const double times[2] = {0.02, 0.05}, exact[2] = {1.9230, 1.2313};
  for (int n = 0; n < 2; ++n) {
    bool found = false;
    for (const auto& r : rows) {
      if (std::abs(r[1] - times[n]) > 1e-9 || static_cast<int>(r[2]) != 1) continue;
      found = true;
      const double viscous = r[4] - r[7], pressure = r[7];
      std::printf("Stokes' first problem on the wing grid, t = %.2f: viscous F_y %.4f (exact %.4f, %+.1f%%), pressure "
                  "F_y %.4f, area %.4f\n",
                  times[n], viscous, exact[n], 100 * (viscous / exact[n] - 1), pressure, r[12]);
      EXPECT_NEAR(viscous, exact[n], 0.15 * exact[n]);
      EXPECT_GT(viscous, exact[n]);                    // the discretisation's error has one sign here
      EXPECT_LT(std::abs(pressure), 0.05 * viscous);  // the stream along the span: shear, hardly any pressure
      EXPECT_NEAR(r[12], 5.818, 0.01);                 // the wetted area: 2 S = 5.8036 and the edges
    }
    EXPECT_TRUE(found) << "no row at t = " << times[n];
  }
}

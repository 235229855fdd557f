// Stokes' second problem as a moving grid (the ALE terms and moving walls through the executable):
// the whole block oscillates with u = cos(omega t) in x, the plate is a plain wall moving with it, so
// the flow is driven by the grid motion alone. Amplitude and phase at y = delta/2, delta and 2 delta
// in the 6th period against Stokes' solution (Stokes 1851; Schlichting & Gersten, Boundary-Layer
// Theory, the oscillating wall) exp(-y/delta) and y/delta: measured -0.26/-0.38/-0.74% in amplitude and
// -0.33/+0.12/-0.40% in phase; limits 1.5% and 0.8%, about twice that.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "../support/process.hpp"

namespace fs = std::filesystem;

TEST(MovingGrid, StokesPlateDrivenByTheGridMotion) {
  const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / "stokes_moving";
  fs::remove_all(out);
  std::string log;
  const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + FREEFLIGHT_SOURCE_DIR +
                          "/cases/validation/stokes_plate.yaml -q --output " + out.string() +
                          " --set 'grid.blocks[0].boundaries.jmin={type: wall}'"
                          " --set 'grid.blocks[0].motion={velocity: [1,0,0], angular_frequency: 1}'";
  ASSERT_EQ(freeflight::test::run_command(cmd, log), 0) << log;
  const auto rows = freeflight::test::read_csv_rows(out / "probes.csv");  // step,t,probe,s,x,y,z,p,u,v,w
  const double nu = 0.01, delta = std::sqrt(2.0 * nu), period = 2.0 * std::numbers::pi;
  double t_end = 0.0;
  for (const auto& r : rows) t_end = std::max(t_end, r[1]);
  for (int probe = 0; probe < 3; ++probe) {
    double a = 0.0, c = 0.0, y = 0.0;
    int n = 0;
    for (const auto& r : rows) {
      if (static_cast<int>(r[2]) != probe || r[1] <= t_end - period + 1e-9) continue;
      a += r[8] * std::cos(r[1]);
      c += r[8] * std::sin(r[1]);
      y = r[5];
      ++n;
    }
    ASSERT_EQ(n, 200);
    const double amp = 2.0 / n * std::hypot(a, c), phase = std::atan2(c, a);
    const double amp_exact = std::exp(-y / delta), phase_exact = y / delta;
    std::printf("moving-grid Stokes plate, y = %.2f delta: amplitude %.5f (exact %.5f, %+.2f%%), phase %.5f (exact %.5f, "
                "%+.2f%%)\n",
                y / delta, amp, amp_exact, 100 * (amp / amp_exact - 1), phase, phase_exact, 100 * (phase / phase_exact - 1));
    EXPECT_NEAR(amp, amp_exact, 0.015 * amp_exact);
    EXPECT_NEAR(phase, phase_exact, 0.008 * phase_exact);
  }
}

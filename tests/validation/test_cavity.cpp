// Lid-driven cavity against Ghia, Ghia & Shin (1982, J. Comput. Phys. 48, Tables I and II): u on the
// vertical and v on the horizontal centre line, run as a user runs them (the shipped cases). Measured:
// Re = 100 on 65 x 65, RMS 0.0014 (u) and 0.0027 (v) of the lid speed; Re = 1000 on a wall-clustered
// 97 x 97 grid, 0.0030 and 0.0032. The limits are about twice that, so that a regression of the wall
// condition or the dissipation fails (the paper's wall pressure condition gave 0.0060/0.0047 at
// Re = 1000, docs/method.md "Wall pressure").
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "../support/process.hpp"

namespace fs = std::filesystem;

namespace {

using freeflight::test::read_csv_rows;

/// Linear interpolation of column `value` over column `x` of sampled rows.
double sample(const std::vector<std::vector<double>>& rows, int x, int value, double at) {
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double x0 = rows[i - 1][x], x1 = rows[i][x];
    if ((at - x0) * (at - x1) <= 0 && x1 != x0) {
      return rows[i - 1][value] + (at - x0) / (x1 - x0) * (rows[i][value] - rows[i - 1][value]);
    }
  }
  return std::nan("");
}

int run(const std::string& args, std::string& output) {
  return freeflight::test::run_command(std::string(FREEFLIGHT_BINARY) + " " + args, output);
}

}  // namespace

/// Runs a shipped cavity case and returns the RMS differences of u and v from Ghia's column `col`.
std::pair<double, double> cavity_rms(const std::string& case_file, const std::string& tag, int col) {
  const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / tag;
  fs::remove_all(out);
  std::string log;
  const int code = run(std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/validation/" + case_file + " --output " + out.string(), log);
  EXPECT_EQ(code, 0) << log;
  EXPECT_NE(log.find("steady: converged"), std::string::npos) << log;
  const fs::path data = fs::path(FREEFLIGHT_SOURCE_DIR) / "tests" / "validation" / "data";
  const auto ghia_u = read_csv_rows(data / "ghia1982_u_vertical_centreline.csv");    // y, u_re100, u_re1000
  const auto ghia_v = read_csv_rows(data / "ghia1982_v_horizontal_centreline.csv");  // x, v_re100, v_re1000
  const auto u_line = read_csv_rows(out / "lines" / "u_vertical.csv");               // s, x, y, z, p, u, v, w
  const auto v_line = read_csv_rows(out / "lines" / "v_horizontal.csv");
  EXPECT_EQ(ghia_u.size(), 17u);
  EXPECT_EQ(u_line.size(), 129u);
  double su = 0.0, sv = 0.0;
  for (const auto& g : ghia_u) {
    const double u = sample(u_line, 2, 5, g[0]);
    su += (u - g[col]) * (u - g[col]);
  }
  for (const auto& g : ghia_v) {
    const double v = sample(v_line, 1, 6, g[0]);
    sv += (v - g[col]) * (v - g[col]);
  }
  return {std::sqrt(su / ghia_u.size()), std::sqrt(sv / ghia_v.size())};
}

TEST(Cavity, Re100On65x65MatchesGhia) {
  const auto [rms_u, rms_v] = cavity_rms("cavity.yaml", "cavity_re100", 1);
  std::printf("cavity Re=100 65x65: RMS(u - Ghia) = %.4f, RMS(v - Ghia) = %.4f of the lid speed\n", rms_u, rms_v);
  EXPECT_LT(rms_u, 0.003);
  EXPECT_LT(rms_v, 0.0055);
}

TEST(Cavity, Re1000OnAStretched97x97MatchesGhia) {
  const auto [rms_u, rms_v] = cavity_rms("cavity_re1000.yaml", "cavity_re1000", 2);
  std::printf("cavity Re=1000 97x97 stretched: RMS(u - Ghia) = %.4f, RMS(v - Ghia) = %.4f of the lid speed\n", rms_u,
              rms_v);
  EXPECT_LT(rms_u, 0.006);
  EXPECT_LT(rms_v, 0.0065);
}

TEST(Cavity, SteadyProfilesBarelyDependOnBeta) {
  // beta only enters the scheme through the Roe dissipation, so the converged profiles differ by the
  // dissipation's beta dependence alone: < 0.1% of the lid speed between beta = 1 and 10. On 49 x 49
  // (about 4 min; the Ghia test's 65 x 65 would take 10) the measured difference is 0.049% (u) and
  // 0.041% (v); it falls with the grid (0.47%/0.98% on 17 x 17, 0.137%/0.140% on 33 x 33,
  // 0.023%/0.028% on 65 x 65; docs/method.md). Another grid, by hand:
  //   FREEFLIGHT_BETA_GRID=65 build/tests/validation_tests --gtest_filter='*Beta*'
  // (grids below 49 x 49 are held to 0.2%).
  const char* env = std::getenv("FREEFLIGHT_BETA_GRID");
  const int n = env ? std::atoi(env) : 49;
  const double tolerance = n >= 49 ? 0.001 : 0.002;
  std::vector<std::vector<std::vector<double>>> u, v;
  for (const char* beta : {"1", "10"}) {
    const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / (std::string("cavity_beta") + beta);
    fs::remove_all(out);
    std::string log;
    const std::string args = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/validation/cavity.yaml -q --output " +
                             out.string() + " --set flow.beta=" + beta + " --set 'grid.blocks[0].dims=[" +
                             std::to_string(n) + "," + std::to_string(n) + ",3]' --set 'grid.blocks[0].cartesian.extent_max=[1,1," +
                             std::to_string(2.0 / (n - 1)) + "]' --set flow.steady_tolerance=1e-7 --set flow.steady_max_iterations=400000";
    ASSERT_EQ(run(args, log), 0) << log;
    u.push_back(read_csv_rows(out / "lines" / "u_vertical.csv"));
    v.push_back(read_csv_rows(out / "lines" / "v_horizontal.csv"));
    ASSERT_EQ(u.back().size(), 129u) << "the line files must hold the case's 129 points";
    ASSERT_EQ(v.back().size(), 129u);
  }
  double du = 0.0, dv = 0.0;
  for (std::size_t m = 0; m < u[0].size(); ++m) {
    du = std::max(du, std::abs(u[0][m][5] - u[1][m][5]));
    dv = std::max(dv, std::abs(v[0][m][6] - v[1][m][6]));
  }
  std::printf("cavity Re=100 %dx%d, beta 1 vs 10: max |du| = %.2e, max |dv| = %.2e of the lid speed\n", n, n, du, dv);
  EXPECT_LT(du, tolerance);
  EXPECT_LT(dv, tolerance);
}

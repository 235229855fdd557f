// Lid-driven cavity at Re = 100 on 65 x 65 against Ghia, Ghia & Shin (1982), Tables I and II:
// u on the vertical and v on the horizontal centre line within an RMS of 1.5% of the lid speed,
// run as a user runs it (the shipped case through the executable).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace {

/// Columns of a CSV file, skipping '#' lines and the header (column `col`, 0-based).
std::vector<std::vector<double>> read_numbers(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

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
  const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) output += buf.data();
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(Cavity, Re100On65x65MatchesGhia) {
  const fs::path out = fs::path(FREEFLIGHT_TEST_TMP) / "validation" / "cavity_re100";
  fs::remove_all(out);
  std::string log;
  const int code = run(std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/validation/cavity.yaml --output " + out.string(), log);
  ASSERT_EQ(code, 0) << log;
  ASSERT_NE(log.find("steady: converged"), std::string::npos) << log;
  const fs::path data = fs::path(FREEFLIGHT_SOURCE_DIR) / "tests" / "validation" / "data";
  const auto ghia_u = read_numbers(data / "ghia1982_u_vertical_centreline.csv");    // y, u_re100, u_re1000
  const auto ghia_v = read_numbers(data / "ghia1982_v_horizontal_centreline.csv");  // x, v_re100, v_re1000
  const auto u_line = read_numbers(out / "lines" / "u_vertical.csv");               // s, x, y, z, p, u, v, w
  const auto v_line = read_numbers(out / "lines" / "v_horizontal.csv");
  ASSERT_EQ(ghia_u.size(), 17u);
  ASSERT_EQ(u_line.size(), 129u);
  double su = 0.0, sv = 0.0;
  for (const auto& g : ghia_u) {
    const double u = sample(u_line, 2, 5, g[0]);
    su += (u - g[1]) * (u - g[1]);
  }
  for (const auto& g : ghia_v) {
    const double v = sample(v_line, 1, 6, g[0]);
    sv += (v - g[1]) * (v - g[1]);
  }
  const double rms_u = std::sqrt(su / ghia_u.size()), rms_v = std::sqrt(sv / ghia_v.size());
  std::printf("cavity Re=100 65x65: RMS(u - Ghia) = %.4f, RMS(v - Ghia) = %.4f of the lid speed\n", rms_u, rms_v);
  EXPECT_LT(rms_u, 0.015);
  EXPECT_LT(rms_v, 0.015);
}

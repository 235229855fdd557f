// Helpers shared by the tests that run the executable: a shell command with its output, a whole file,
// the numeric rows of a CSV written by freeflight.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace freeflight::test {

/// Runs `cmd` through the shell with stderr joined to stdout, appends the output to `out`, returns the
/// exit code (-1 when the command could not start or did not exit normally).
inline int run_command(const std::string& cmd, std::string& out) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> b{};
  while (std::fgets(b.data(), b.size(), p)) out += b.data();
  const int s = pclose(p);
  return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
}

/// The bytes of a file ("" when missing).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The rows of a CSV file as numbers, skipping '#' lines and the header (an empty field reads as 0).
inline std::vector<std::vector<double>> read_csv_rows(const std::filesystem::path& p) {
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
    for (std::string f; std::getline(s, f, ',');) row.push_back(f.empty() ? 0.0 : std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace freeflight::test

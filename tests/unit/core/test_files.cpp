#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"

using namespace freeflight::core;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(FREEFLIGHT_TEST_TMP) / "unit_core" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
}  // namespace

TEST(Files, AtomicWriteReplacesAndLeavesNoTemporary) {
  const fs::path dir = scratch("atomic");
  const fs::path file = dir / "a.yaml";
  write_file_atomically(file.string(), "first\n");
  write_file_atomically(file.string(), "second\n");
  EXPECT_EQ(slurp(file), "second\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(Files, FailedWriteKeepsTheOldFile) {
  const fs::path dir = scratch("failed");
  const fs::path file = dir / "keep.yaml";
  write_file_atomically(file.string(), "old\n");
  // A folder in the way of the temporary name's rename target cannot be replaced by a file.
  const fs::path blocked = dir / "sub";
  fs::create_directories(blocked / "x");
  EXPECT_THROW(write_file_atomically(blocked.string(), "new\n"), IoError);
  EXPECT_EQ(slurp(file), "old\n");
}

TEST(Files, EnsureDirectoryRefusesAFile) {
  const fs::path dir = scratch("ensure");
  ensure_directory((dir / "a" / "b").string());
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  write_file_atomically((dir / "f").string(), "x");
  EXPECT_THROW(ensure_directory((dir / "f").string()), IoError);
}

#include "freeflight/core/files.hpp"

#include <string>

#include <cstdlib>

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "freeflight/core/error.hpp"

namespace freeflight::core {

void ensure_directory(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return;
  if (fs::exists(path, ec)) throw IoError(fmt::format("output folder '{}' exists and is not a folder", path));
  fs::create_directories(path, ec);
  if (ec) throw IoError(fmt::format("cannot create the output folder '{}': {}", path, ec.message()));
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw IoError(fmt::format("cannot write '{}': {}", tmp, std::strerror(errno)));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw IoError(fmt::format("cannot write '{}': {}", path, why));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw IoError(fmt::format("cannot move '{}' to '{}': {}", tmp, path, why));
  }
}

void crash_point(const char* stage, long long step) {
  static const char* wanted = std::getenv("FREEFLIGHT_TEST_CRASH");
  if (!wanted) return;
  if (std::string(wanted) == std::string(stage) + ":" + std::to_string(step)) std::_Exit(137);
}

}  // namespace freeflight::core

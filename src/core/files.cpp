#include "freeflight/core/files.hpp"

#include <string>

#include <cstdlib>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <set>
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

void lock_output_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  static std::set<std::string> held;  // the folders this process holds (their descriptors stay open)
  std::error_code ec;
  const std::string key = fs::weakly_canonical(dir, ec).string();
  if (held.count(key)) return;
  const std::string path = (fs::path(dir) / ".freeflight.lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(fmt::format("cannot open the lock file {}: {}", path, std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char text[256] = {};
    const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
    ::close(fd);
    if (err != EWOULDBLOCK) throw IoError(fmt::format("cannot lock {}: {}", path, std::strerror(err)));
    std::string holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string("another process");
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw InputError(fmt::format("the output folder {} is in use by another freeflight run ({}): wait for it to end, "
                                 "or choose another --output",
                                 dir, holder));
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  const std::string who = fmt::format("pid {} on host {} since {}\n", static_cast<long>(::getpid()), host, stamp);
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, who.data(), who.size(), 0) != static_cast<ssize_t>(who.size())) {
    const int err = errno;
    ::close(fd);
    throw IoError(fmt::format("cannot write the lock file {}: {}", path, std::strerror(err)));
  }
  held.insert(key);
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

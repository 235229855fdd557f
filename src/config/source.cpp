// Reading a case file: everything that can make a path not a case file is refused with a message.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/config/loader.hpp"
#include "freeflight/core/error.hpp"

namespace freeflight::config {
namespace {

constexpr std::uintmax_t kMaxCaseBytes = 16u << 20;

/// Offset of the first byte that is not valid UTF-8 text (or a NUL), or npos.
std::size_t first_non_text_byte(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == 0) return i;
    if (c < 0x80) {
      ++i;
      continue;
    }
    int extra = 0;
    if ((c & 0xE0) == 0xC0 && c >= 0xC2) {
      extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
    } else if ((c & 0xF8) == 0xF0 && c <= 0xF4) {
      extra = 3;
    } else {
      return i;
    }
    if (i + extra >= s.size()) return i;
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return i;
    }
    i += extra + 1;
  }
  return std::string::npos;
}

}  // namespace

CaseSource read_case_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw core::InputError(fmt::format("case file '{}' does not exist", path));
  if (fs::is_directory(st)) throw core::InputError(fmt::format("'{}' is a directory, not a case file", path));
  if (!fs::is_regular_file(st)) throw core::InputError(fmt::format("'{}' is not a regular file", path));
  const auto size = fs::file_size(path, ec);
  if (ec) throw core::InputError(fmt::format("cannot read the case file '{}': {}", path, ec.message()));
  if (size > kMaxCaseBytes) {
    throw core::InputError(fmt::format("'{}' is {} bytes: too large for a case file (limit {} MiB)", path, size,
                                       kMaxCaseBytes >> 20));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(fmt::format("cannot open the case file '{}' for reading (permissions?)", path));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw core::InputError(fmt::format("cannot read the case file '{}'", path));
  CaseSource source{path, buffer.str()};
  check_case_text(source);
  return source;
}

void check_case_text(const CaseSource& source) {
  if (source.text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw core::InputError(fmt::format("the case file '{}' is empty", source.name));
  }
  if (const auto bad = first_non_text_byte(source.text); bad != std::string::npos) {
    throw core::InputError(fmt::format("'{}' is not a text file (byte {} is 0x{:02x}): a case file is UTF-8 YAML",
                                       source.name, bad, static_cast<unsigned char>(source.text[bad])));
  }
}

}  // namespace freeflight::config

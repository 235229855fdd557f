#include "freeflight/io/timeseries.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"

namespace freeflight::io {

std::string csv_number(double v) {
  if (std::isnan(v)) return {};
  return fmt::format("{:.17g}", v);
}

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns, const std::string& units_comment)
    : m_path(path), m_columns(columns.size()) {
  m_file = std::fopen(path.c_str(), "w");
  if (!m_file) throw core::IoError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  const std::string head = fmt::format("# {}\n{}\n", units_comment, fmt::join(columns, ","));
  if (std::fputs(head.c_str(), m_file) < 0) throw core::IoError(fmt::format("cannot write '{}'", path));
}

namespace {

/// The data rows of a CSV file written by CsvWriter with these columns whose first field is at most
/// `last_step`; nothing when the file is missing or its header differs. A row cut short by a kill (fewer
/// fields, or a last line without its newline) is dropped, whatever its step.
std::optional<std::string> rows_up_to(const std::string& path, const std::string& header, long long last_step,
                                      std::size_t columns) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string line, kept;
  bool seen_header = false;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // the last line had no newline: cut short
    if (seen_header && static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 != columns) continue;
    if (line.empty() || line[0] == '#') continue;
    if (!seen_header) {
      if (line != header) return std::nullopt;
      seen_header = true;
      continue;
    }
    const auto comma = line.find(',');
    char* end = nullptr;
    const std::string first = line.substr(0, comma);
    const double step = std::strtod(first.c_str(), &end);
    if (end == first.c_str() || step > static_cast<double>(last_step)) continue;
    kept += line + '\n';
  }
  if (!seen_header) return std::nullopt;
  return kept;
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns, const std::string& units_comment,
                     long long last_step, const std::string& earlier)
    : m_path(path), m_columns(columns.size()) {
  const std::string header = fmt::format("{}", fmt::join(columns, ","));
  auto kept = rows_up_to(path, header, last_step, m_columns);
  if (!kept && !earlier.empty()) kept = rows_up_to(earlier, header, last_step, m_columns);
  core::write_file_atomically(path, fmt::format("# {}\n{}\n{}", units_comment, header, kept.value_or("")));
  m_file = std::fopen(path.c_str(), "a");
  if (!m_file) throw core::IoError(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
}

CsvWriter::~CsvWriter() {
  if (m_file) std::fclose(m_file);
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != m_columns) {
    throw core::Error(core::ExitCode::kInternal,
                      fmt::format("{}: a row of {} values for {} columns", m_path, values.size(), m_columns));
  }
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    line += csv_number(values[i]);
  }
  line += '\n';
  if (std::fputs(line.c_str(), m_file) < 0) {
    throw core::IoError(fmt::format("cannot write '{}': {}", m_path, std::strerror(errno)));
  }
}

void CsvWriter::flush() {
  if (std::fflush(m_file) != 0) throw core::IoError(fmt::format("cannot write '{}': {}", m_path, std::strerror(errno)));
}

void CsvWriter::sync() {
  flush();
  if (::fsync(::fileno(m_file)) != 0) throw core::IoError(fmt::format("cannot write '{}': {}", m_path, std::strerror(errno)));
}

}  // namespace freeflight::io

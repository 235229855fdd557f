#include "freeflight/io/timeseries.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "freeflight/core/error.hpp"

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

}  // namespace freeflight::io

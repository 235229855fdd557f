// Comma-separated time series: a '#' line with the units, a header of column names, one row per
// record, numbers with 17 significant digits so that a double reads back exactly.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace freeflight::io {

/// Writes one CSV file; rank 0 only (the caller decides).
class CsvWriter {
 public:
  /// Creates (truncates) `path`, writes "# " + `units_comment` and the header of `columns`.
  /// Throws core::IoError when the file cannot be written.
  CsvWriter(const std::string& path, std::vector<std::string> columns, const std::string& units_comment);
  /// A restarted run's file: keeps the rows of `path` whose first column (the step) is at most
  /// `last_step` and appends after them, so the series has no duplicate or missing step. When `path`
  /// does not exist or has other columns, the kept rows come from `earlier` (the file of the run that
  /// wrote the snapshot, "" for none) the same way; otherwise the file starts empty.
  CsvWriter(const std::string& path, std::vector<std::string> columns, const std::string& units_comment,
            long long last_step, const std::string& earlier);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Writes one row; a NaN is written as an empty field (a value that does not apply).
  /// Throws core::IoError on a short write or when the row has the wrong length.
  void row(const std::vector<double>& values);
  /// Pushes buffered rows to the file system.
  void flush();
  /// flush() and fsync: on the disk, not only in the page cache (before a snapshot is renamed into place).
  void sync();
  const std::string& path() const { return m_path; }

 private:
  std::string m_path;
  std::size_t m_columns;
  std::FILE* m_file = nullptr;
};

/// Text of `v` with 17 significant digits ("" for NaN).
std::string csv_number(double v);

}  // namespace freeflight::io

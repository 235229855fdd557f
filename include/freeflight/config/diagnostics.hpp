// Collected case-file errors, each with where it came from (file:line:column or the --set that made it).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace freeflight::config {

/// One problem found in the case.
struct Diagnostic {
  std::string location;  ///< "case.yaml:12:5", "--set time.dt=-1" or "case.yaml"
  std::string message;   ///< names the key path, the value and the rule
};

/// Every error of one load, reported together (design.md: validate once, report all).
class Diagnostics {
 public:
  explicit Diagnostics(std::string source_name = "case") : m_source(std::move(source_name)) {}

  /// Records an error about key `path`, located where that key (or its nearest parent) was read.
  void error(const std::string& path, const std::string& message);
  /// Records an error at an explicit location.
  void error_at(const std::string& location, const std::string& message);
  /// Remembers where key `path` was read (used by error()).
  void locate(const std::string& path, const std::string& location) { m_locations[path] = location; }
  /// Where key `path` (or its nearest parent) was read; the source name when unknown.
  std::string location_of(const std::string& path) const;

  bool empty() const { return m_items.empty(); }
  const std::vector<Diagnostic>& items() const { return m_items; }
  /// All errors as lines "LOCATION: MESSAGE" under a one-line summary.
  std::string report() const;
  /// Throws core::InputError with report() when any error was recorded.
  void throw_if_any() const;

 private:
  std::string m_source;
  std::map<std::string, std::string> m_locations;
  std::vector<Diagnostic> m_items;
};

}  // namespace freeflight::config

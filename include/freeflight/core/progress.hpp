// Run-time reporting helpers: key=value step lines, progress with ETA, phase timings.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace freeflight::core {

/// Builds one greppable `key=value key=value` line (design.md logging convention).
class KeyValueLine {
 public:
  /// Appends key=value with an integer value.
  KeyValueLine& add(std::string_view key, std::int64_t value);
  /// Appends key=value with a real value in %.6g (or the given fmt spec, e.g. "{:.4f}").
  KeyValueLine& add(std::string_view key, double value, std::string_view spec = "{:.6g}");
  /// Appends key=value with a text value (no quoting: keep values free of spaces).
  KeyValueLine& add(std::string_view key, std::string_view value);
  /// The line built so far.
  const std::string& str() const { return m_text; }

 private:
  void separator();
  std::string m_text;
};

/// Decides when to print a progress line and what it says: percent done, elapsed time and ETA
/// from the mean rate so far. Time is passed in (seconds since start) so that it can be tested.
class Progress {
 public:
  /// `total` units of work (steps); a line at most every `min_interval_s` seconds, and at the end.
  explicit Progress(std::int64_t total, double min_interval_s = 10.0);
  /// The progress line when one is due after `done` units at `elapsed_s`, else nothing.
  std::optional<std::string> update(std::int64_t done, double elapsed_s);
  /// Estimated seconds left after `done` units at `elapsed_s` (infinite before any unit is done).
  double eta_seconds(std::int64_t done, double elapsed_s) const;

 private:
  std::int64_t m_total;
  double m_min_interval;
  double m_last_print = -1.0e300;
};

/// Wall-clock seconds spent in named phases of a run, reported at the end.
class PhaseTimers {
 public:
  /// Adds `seconds` to phase `name` (one call).
  void add(const std::string& name, double seconds);
  /// One `timing phase=NAME total_s=... calls=... share=...%` line per phase, in first-use order,
  /// shares relative to `wall_s` (the whole run).
  std::vector<std::string> report(double wall_s) const;

  /// Times one scope into a phase.
  class Scope {
   public:
    Scope(PhaseTimers& timers, std::string name);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimers& m_timers;
    std::string m_name;
    std::chrono::steady_clock::time_point m_start;
  };

 private:
  struct Entry {
    double seconds = 0.0;
    std::int64_t calls = 0;
  };
  std::vector<std::string> m_order;
  std::map<std::string, Entry> m_entries;
};

/// Seconds since the first call in this process (monotonic clock).
double wall_seconds();

/// The process's peak resident memory so far (bytes; VmHWM of /proc/self/status), or 0 where the
/// system does not say.
double peak_resident_bytes();

/// The memory the system can give a new allocation without swapping (bytes; MemAvailable of
/// /proc/meminfo), or 0 where the system does not say.
double available_memory_bytes();

}  // namespace freeflight::core

#include "freeflight/core/progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "freeflight/core/text.hpp"

namespace freeflight::core {

void KeyValueLine::separator() {
  if (!m_text.empty()) m_text += ' ';
}

KeyValueLine& KeyValueLine::add(std::string_view key, std::int64_t value) {
  separator();
  m_text += fmt::format("{}={}", key, value);
  return *this;
}

KeyValueLine& KeyValueLine::add(std::string_view key, double value, std::string_view spec) {
  separator();
  m_text += key;
  m_text += '=';
  m_text += fmt::format(fmt::runtime(spec), value);
  return *this;
}

KeyValueLine& KeyValueLine::add(std::string_view key, std::string_view value) {
  separator();
  m_text += fmt::format("{}={}", key, value);
  return *this;
}

Progress::Progress(std::int64_t total, double min_interval_s)
    : m_total(total > 0 ? total : 1), m_min_interval(min_interval_s) {}

double Progress::eta_seconds(std::int64_t done, double elapsed_s) const {
  if (done <= 0) return std::numeric_limits<double>::infinity();
  return elapsed_s / static_cast<double>(done) * static_cast<double>(m_total - done);
}

std::optional<std::string> Progress::update(std::int64_t done, double elapsed_s) {
  const bool finished = done >= m_total;
  if (!finished && elapsed_s - m_last_print < m_min_interval) return std::nullopt;
  m_last_print = elapsed_s;
  const double percent = 100.0 * static_cast<double>(done) / static_cast<double>(m_total);
  return fmt::format("progress={:.1f}% done={}/{} elapsed={} eta={}", percent, done, m_total,
                     format_duration(elapsed_s), format_duration(eta_seconds(done, elapsed_s)));
}

void PhaseTimers::add(const std::string& name, double seconds) {
  auto [it, inserted] = m_entries.try_emplace(name);
  if (inserted) m_order.push_back(name);
  it->second.seconds += seconds;
  it->second.calls += 1;
}

std::vector<std::string> PhaseTimers::report(double wall_s) const {
  std::vector<std::string> lines;
  for (const auto& name : m_order) {
    const Entry& e = m_entries.at(name);
    const double share = wall_s > 0 ? 100.0 * e.seconds / wall_s : 0.0;
    lines.push_back(fmt::format("timing phase={} total_s={:.3f} calls={} share={:.1f}%", name, e.seconds, e.calls,
                                share));
  }
  return lines;
}

PhaseTimers::Scope::Scope(PhaseTimers& timers, std::string name)
    : m_timers(timers), m_name(std::move(name)), m_start(std::chrono::steady_clock::now()) {}

PhaseTimers::Scope::~Scope() {
  const std::chrono::duration<double> d = std::chrono::steady_clock::now() - m_start;
  m_timers.add(m_name, d.count());
}

double wall_seconds() {
  static const auto start = std::chrono::steady_clock::now();
  const std::chrono::duration<double> d = std::chrono::steady_clock::now() - start;
  return d.count();
}

double peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) != 0) continue;
    try {
      return 1024.0 * std::stod(line.substr(6));  // kB
    } catch (const std::exception&) {
      return 0.0;
    }
  }
  return 0.0;
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    try {
      return 1024.0 * std::stod(line.substr(13));  // kB
    } catch (const std::exception&) {
      return 0.0;
    }
  }
  return 0.0;
}

}  // namespace freeflight::core

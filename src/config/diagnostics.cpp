#include "freeflight/config/diagnostics.hpp"

#include <fmt/format.h>

#include "freeflight/core/error.hpp"

namespace freeflight::config {

std::string Diagnostics::location_of(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    if (auto it = m_locations.find(p); it != m_locations.end()) return it->second;
    const auto cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p.resize(cut);
  }
  return m_source;
}

void Diagnostics::error(const std::string& path, const std::string& message) {
  m_items.push_back({location_of(path), message});
}

void Diagnostics::error_at(const std::string& location, const std::string& message) {
  m_items.push_back({location, message});
}

std::string Diagnostics::report() const {
  std::string text = fmt::format("{} error{} in the case {}:", m_items.size(), m_items.size() == 1 ? "" : "s", m_source);
  for (const auto& d : m_items) text += fmt::format("\n  {}: {}", d.location, d.message);
  return text;
}

void Diagnostics::throw_if_any() const {
  if (!m_items.empty()) throw core::InputError(report());
}

}  // namespace freeflight::config

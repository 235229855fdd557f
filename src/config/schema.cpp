#include "freeflight/config/schema.hpp"

#include <fmt/format.h>

#include "freeflight/core/text.hpp"

namespace freeflight::config {

namespace {
std::string num(double v) { return core::format_double(v); }
}  // namespace

std::string Rule::describe() const {
  std::vector<std::string> parts;
  if (lo && hi) {
    parts.push_back(fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", num(*lo), num(*hi), hi_open ? ")" : "]"));
  } else if (lo) {
    parts.push_back(fmt::format("{} {}", lo_open ? ">" : ">=", num(*lo)));
  } else if (hi) {
    parts.push_back(fmt::format("{} {}", hi_open ? "<" : "<=", num(*hi)));
  }
  if (!choices.empty()) parts.push_back("one of: " + fmt::format("{}", fmt::join(choices, ", ")));
  if (identifier) parts.push_back("letters, digits, _ - . only");
  if (min_size > 0 || max_size != std::numeric_limits<std::size_t>::max()) {
    if (min_size == max_size) {
      parts.push_back(fmt::format("exactly {} entries", min_size));
    } else if (max_size == std::numeric_limits<std::size_t>::max()) {
      if (!identifier) parts.push_back(fmt::format("at least {} entries", min_size));
    } else {
      parts.push_back(fmt::format("{} to {} entries", min_size, max_size));
    }
  }
  return fmt::format("{}", fmt::join(parts, "; "));
}

std::string Rule::check_number(double v) const {
  const bool below = lo && (lo_open ? !(v > *lo) : !(v >= *lo));
  const bool above = hi && (hi_open ? !(v < *hi) : !(v <= *hi));
  if (!below && !above) return {};
  Rule bounds;
  bounds.lo = lo;
  bounds.hi = hi;
  bounds.lo_open = lo_open;
  bounds.hi_open = hi_open;
  return "must be " + bounds.describe();
}

}  // namespace freeflight::config

// The vocabulary in which case-file sections describe their keys: one `fields(visitor)` per struct
// serves the strict reader, the resolved-case writer and the generated key reference alike.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace freeflight::config {

/// What a key's value must satisfy: numeric bounds (applied to every number in the value),
/// allowed words, list lengths, and whether the key must be given.
struct Rule {
  std::optional<double> lo, hi;  ///< bounds on numbers
  bool lo_open = false, hi_open = false;
  std::vector<std::string> choices;  ///< allowed words for a text value (empty: any)
  std::size_t min_size = 0, max_size = std::numeric_limits<std::size_t>::max();  ///< list lengths
  bool required = false;    ///< the key has no default and must be given
  bool identifier = false;  ///< text of letters, digits, '_', '-', '.' only (names used in file names)

  static Rule any() { return {}; }
  static Rule positive() { Rule r; r.lo = 0.0; r.lo_open = true; return r; }
  static Rule nonnegative() { Rule r; r.lo = 0.0; return r; }
  static Rule at_least(double v) { Rule r; r.lo = v; return r; }
  static Rule range(double a, double b) { Rule r; r.lo = a; r.hi = b; return r; }
  static Rule open(double a, double b) { Rule r = range(a, b); r.lo_open = r.hi_open = true; return r; }
  static Rule half_open(double a, double b) { Rule r; r.lo = a; r.hi = b; r.hi_open = true; return r; }
  static Rule one_of(std::vector<std::string> words) { Rule r; r.choices = std::move(words); return r; }
  static Rule name() { Rule r; r.identifier = true; r.min_size = 1; return r; }

  /// The same rule with an upper bound (inclusive).
  Rule at_most(double v) const { Rule r = *this; r.hi = v; r.hi_open = false; return r; }
  /// The same rule, and the key must be given.
  Rule must() const { Rule r = *this; r.required = true; return r; }
  /// The same rule, for a list of `min`..`max` entries.
  Rule sizes(std::size_t min, std::size_t max) const {
    Rule r = *this; r.min_size = min; r.max_size = max; return r;
  }

  /// Human-readable statement of the rule, e.g. "> 0", "in [0, 1)", "one of: a, b".
  std::string describe() const;
  /// Empty when `v` satisfies the numeric bounds, else the violated bound ("must be > 0").
  std::string check_number(double v) const;
};

}  // namespace freeflight::config

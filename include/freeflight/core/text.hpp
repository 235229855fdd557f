// Small text helpers shared by the config reader and the command line.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace freeflight::core {

/// Levenshtein distance between two strings (insertions, deletions, substitutions cost 1).
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by edit distance, or "" when none is close enough to be a likely
/// typo (distance larger than max(2, |word|/3)).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// Formats seconds as H:MM:SS (or M:SS under an hour) for progress lines.
std::string format_duration(double seconds);

/// Shortest decimal text that reads back to exactly the same double (round-trip).
std::string format_double(double value);

}  // namespace freeflight::core

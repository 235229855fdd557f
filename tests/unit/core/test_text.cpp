#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "freeflight/core/text.hpp"

using namespace freeflight::core;

TEST(EditDistance, KnownValues) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("steps_per_cycle", "stpes_per_cycle"), 2u);
  EXPECT_EQ(edit_distance("viscosity", "viscosity"), 0u);
}

TEST(ClosestMatch, SuggestsTyposOnly) {
  const std::vector<std::string> keys{"steps_per_cycle", "steps", "dt", "end", "start", "mode"};
  EXPECT_EQ(closest_match("stpes_per_cycle", keys), "steps_per_cycle");
  EXPECT_EQ(closest_match("stesp", keys), "steps");
  EXPECT_EQ(closest_match("completely_unrelated", keys), "");
}

TEST(FormatDuration, HoursMinutesSeconds) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(75), "1:15");
  EXPECT_EQ(format_duration(3600 + 62), "1:01:02");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "?");
}

TEST(FormatDouble, RoundTripsExactly) {
  for (double v : {0.1, 1.0 / 3.0, 2.40978, 1.5e-5, -7.08e-14, 1e300, 123456789.0}) {
    const std::string s = format_double(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  // Exponent forms carry a decimal point, so YAML 1.1 readers (PyYAML) see a number.
  EXPECT_EQ(format_double(1e-5), "1.0e-05");
}

#include <gtest/gtest.h>

#include <vector>

#include <cmath>

#include "freeflight/core/progress.hpp"

using namespace freeflight::core;

TEST(KeyValueLine, BuildsGreppableLine) {
  KeyValueLine line;
  line.add("step", std::int64_t{120}).add("t/T", 5.45, "{:.2f}").add("res", 3.1e-5).add("phase", "free");
  EXPECT_EQ(line.str(), "step=120 t/T=5.45 res=3.1e-05 phase=free");
}

TEST(Progress, EtaFromMeanRate) {
  Progress p(100, 10.0);
  // 25 of 100 steps in 50 s: 2 s per step, 75 steps left.
  EXPECT_DOUBLE_EQ(p.eta_seconds(25, 50.0), 150.0);
  EXPECT_TRUE(std::isinf(p.eta_seconds(0, 1.0)));
}

TEST(Progress, PrintsAtIntervalsAndAtTheEnd) {
  Progress p(100, 10.0);
  auto first = p.update(1, 0.5);
  ASSERT_TRUE(first.has_value());
  EXPECT_NE(first->find("progress=1.0%"), std::string::npos) << *first;
  EXPECT_FALSE(p.update(2, 5.0).has_value());  // too soon
  auto later = p.update(50, 20.0);
  ASSERT_TRUE(later.has_value());
  EXPECT_NE(later->find("progress=50.0% done=50/100 elapsed=0:20 eta=0:20"), std::string::npos) << *later;
  EXPECT_TRUE(p.update(100, 20.5).has_value());  // the last step always prints
}

TEST(PhaseTimers, ReportsSharesInFirstUseOrder) {
  PhaseTimers t;
  t.add("flow", 3.0);
  t.add("dynamics", 1.0);
  t.add("flow", 1.0);
  const auto lines = t.report(8.0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "timing phase=flow total_s=4.000 calls=2 share=50.0%");
  EXPECT_EQ(lines[1], "timing phase=dynamics total_s=1.000 calls=1 share=12.5%");
}

TEST(PeakResident, GrowsWithTouchedMemory) {
  const double before = freeflight::core::peak_resident_bytes();
  ASSERT_GT(before, 0.0);  // Linux says
  std::vector<char> block(64u << 20, 1);  // 64 MiB, touched
  const double after = freeflight::core::peak_resident_bytes();
  EXPECT_GT(after, before + 0.9 * static_cast<double>(block.size())) << static_cast<int>(block[12345]);
}

// Remeshing's line shift (app/remesh): where the grid line's cells are as long as the shift, each point
// takes its neighbour's value exactly (an index shift, both directions); on a stretched line a linear
// field is carried exactly; beyond the old line the end value is kept (the new layer's far-field fill).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "freeflight/app/remesh.hpp"

using freeflight::app::line_shift;

namespace {

/// A uniform core of `core` cells of length h between stretched ends (ratio r, `ends` cells each side).
std::vector<double> stretched_line(int ends, int core, double h, double r) {
  std::vector<double> x{0.0};
  double d = h * std::pow(r, ends);
  for (int m = 0; m < ends; ++m) x.push_back(x.back() + (d /= r));
  for (int m = 0; m < core; ++m) x.push_back(x.back() + h);
  for (int m = 0; m < ends; ++m) x.push_back(x.back() + (d *= r));
  return x;
}

double apply(const freeflight::app::LineShift& s, const std::vector<double>& f, std::size_t m) {
  const auto i = static_cast<std::size_t>(s.from[m]);
  return s.weight[m] == 0.0 ? f[i] : (1.0 - s.weight[m]) * f[i] + s.weight[m] * f[i + 1];
}

}  // namespace

TEST(Remesh, AShiftByOneCoreCellIsAnExactIndexShiftThere) {
  const double h = 0.29;
  const std::vector<double> x = stretched_line(6, 20, h, 1.2);
  for (const int dir : {1, -1}) {
    const auto s = line_shift(x, dir * h);
    // The points whose new place lies in the core read their neighbour, with weight exactly 0.
    for (std::size_t m = 7; m + 7 < x.size(); ++m) {
      EXPECT_EQ(s.from[m], static_cast<int>(m) + dir) << "point " << m << " shift " << dir;
      EXPECT_EQ(s.weight[m], 0.0) << "point " << m;
    }
  }
}

TEST(Remesh, AStretchedLineCarriesALinearFieldAndKeepsItsEndValues) {
  const double h = 0.5;
  const std::vector<double> x = stretched_line(5, 8, h, 1.3);
  std::vector<double> f;
  for (double xi : x) f.push_back(3.0 * xi - 1.0);
  for (const double shift : {h, -h, 2 * h, 0.3 * h}) {
    const auto s = line_shift(x, shift);
    for (std::size_t m = 0; m < x.size(); ++m) {
      const double target = x[m] + shift;
      const double expect = target >= x.back() ? f.back() : (target <= x.front() ? f.front() : 3.0 * target - 1.0);
      EXPECT_NEAR(apply(s, f, m), expect, 1e-12) << "point " << m << " shift " << shift;
    }
  }
}

TEST(Remesh, ANonlinearFieldIsReadFromTheCellThatHoldsTheNewPlace) {
  // A shift that picked the wrong cell or weight would carry a linear field wrongly only where it breaks
  // linearity; a curved field shows it everywhere. Each new place inside the line must be read from the cell
  // that holds it, with the weight of its place in that cell, and the value within linear interpolation's
  // error h^2 max|f''| / 8 of the field there.
  const double h = 0.5;
  const std::vector<double> x = stretched_line(5, 8, h, 1.3);
  auto field = [](double v) { return std::sin(1.3 * v) + v * v / 7.0; };
  const double curvature = 1.3 * 1.3 + 2.0 / 7.0;  // a bound on |f''|
  std::vector<double> f;
  for (double xi : x) f.push_back(field(xi));
  for (const double shift : {0.3 * h, -0.7 * h, 1.6 * h, -2.2 * h}) {
    const auto s = line_shift(x, shift);
    int inside = 0;
    for (std::size_t m = 0; m < x.size(); ++m) {
      const double target = x[m] + shift;
      if (target <= x.front() || target >= x.back()) continue;
      ++inside;
      std::size_t i = 0;
      while (x[i + 1] < target) ++i;
      const double cell = x[i + 1] - x[i];
      if (s.weight[m] == 0.0 && target == x[static_cast<std::size_t>(s.from[m])]) continue;  // on a node
      EXPECT_EQ(s.from[m], static_cast<int>(i)) << "point " << m << " shift " << shift;
      EXPECT_NEAR(s.weight[m], (target - x[i]) / cell, 1e-12) << "point " << m << " shift " << shift;
      EXPECT_NEAR(apply(s, f, m), field(target), cell * cell * curvature / 8.0) << "point " << m << " shift " << shift;
    }
    EXPECT_GT(inside, 10) << shift;
  }
}

// Grid blocks and generators: discrete metric identities, volumes, stretching, shapes, Plot3D.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <Eigen/Geometry>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>

#include "freeflight/core/error.hpp"
#include "freeflight/grid/generators.hpp"
#include "freeflight/grid/locate.hpp"
#include "freeflight/grid/plot3d.hpp"
#include "freeflight/grid/quality.hpp"
#include "freeflight/kinematics/geometry.hpp"

using namespace freeflight;
using namespace freeflight::grid;
namespace fs = std::filesystem;

namespace {
constexpr double kPi = std::numbers::pi;

/// A smooth mapping: a sheared, twisted box with random smooth perturbations, of (x, y, z) in the unit
/// box's coordinates.
std::function<Vec3(double, double, double)> perturbed_mapping(unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<double, 9> a;
  for (double& v : a) v = 0.05 * u(g);
  return [a](double x, double y, double z) {
    return Vec3(x + 0.2 * y + a[0] * std::sin(3 * y + 1) * std::cos(2 * z) + a[1] * x * x,
                y + a[2] * std::sin(2 * x) * std::sin(z + 0.3) + a[3] * std::cos(4 * z) + 0.1 * z,
                z + a[4] * std::sin(x * y * 5) + a[5] * std::cos(3 * x + 2 * y) + 0.15 * x);
  };
}

/// The block of that mapping on n x (n+3) x (n-2) points (ghosts from the same mapping).
Block perturbed_block(int n, unsigned seed) {
  const auto map = perturbed_mapping(seed);
  Block b("perturbed", {n, n + 3, n - 2}, 2);
  for (int k = -2; k < b.dims().nk + 2; ++k)
    for (int j = -2; j < b.dims().nj + 2; ++j)
      for (int i = -2; i < b.dims().ni + 2; ++i) b.set_point(i, j, k, map(double(i) / (n - 1), double(j) / (n + 2), double(k) / (n - 3)));
  b.compute_metrics();
  return b;
}

double sum_volumes(const Block& b) {
  // Cell volumes as the sum of 1/J over the points, with half weights on faces (trapezoidal), except
  // across the periodic seam, stored twice, where the two halves make one.
  double v = 0.0;
  for (int k = 0; k < b.dims().nk; ++k)
    for (int j = 0; j < b.dims().nj; ++j)
      for (int i = 0; i < b.dims().ni - 1; ++i) {  // i is the periodic direction: skip the duplicate
        double w = 1.0;
        if (k == 0 || k == b.dims().nk - 1) w *= 0.5;
        v += w * b.volume(i, j, k);
      }
  return v;
}
}  // namespace

TEST(Metrics, IdentitiesHoldToRoundOffOnAPerturbedBlock) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Block b = perturbed_block(17, seed);
    EXPECT_LT(metric_identity_error(b), 1e-12) << seed;
    // And the metrics are those of the mapping: 1/J is the determinant of d(x, y, z)/d(i, j, k), here
    // from the mapping's own derivatives (central differences of step 1e-5 in the unit box, accurate to
    // 1e-9), to the scheme's second order on this grid (measured 2.2e-4 to 4.5e-4 relative; limit 1e-3).
    const auto map = perturbed_mapping(seed);
    const int n = 17;
    const double hx = 1.0 / (n - 1), hy = 1.0 / (n + 2), hz = 1.0 / (n - 3), e = 1e-5;
    double worst = 0.0;
    for (int k = 2; k < b.dims().nk - 2; k += 3)
      for (int j = 2; j < b.dims().nj - 2; j += 3)
        for (int i = 2; i < b.dims().ni - 2; i += 3) {
          const double x = i * hx, y = j * hy, z = k * hz;
          Mat3 D;
          D.col(0) = (map(x + e, y, z) - map(x - e, y, z)) / (2 * e) * hx;
          D.col(1) = (map(x, y + e, z) - map(x, y - e, z)) / (2 * e) * hy;
          D.col(2) = (map(x, y, z + e) - map(x, y, z - e)) / (2 * e) * hz;
          worst = std::max(worst, std::abs(b.volume(i, j, k) / D.determinant() - 1.0));
        }
    std::printf("perturbed block %u: 1/J vs the mapping's determinant, worst relative difference %.2e\n", seed, worst);
    EXPECT_LT(worst, 1e-3) << seed;
  }
}

TEST(Metrics, AreExactForAnAffineBlock) {
  Block b("affine", {6, 7, 8}, 2);
  Mat3 A;
  A << 1.0, 0.3, 0.1, -0.2, 0.9, 0.4, 0.05, -0.1, 1.2;
  for (int k = -2; k < 10; ++k)
    for (int j = -2; j < 9; ++j)
      for (int i = -2; i < 8; ++i) b.set_point(i, j, k, A * Vec3(i, j, k) + Vec3(3, 4, 5));
  b.compute_metrics();
  const Mat3 cof = A.determinant() * A.inverse();  // rows: grad(xi)/J
  EXPECT_NEAR(b.volume(2, 3, 4), A.determinant(), 1e-13);
  for (int d = 0; d < 3; ++d) EXPECT_LT((b.area_vector(d, 2, 3, 4) - cof.row(d).transpose()).norm(), 1e-13);
}

TEST(Metrics, SphereAndWingBlocksSatisfyTheIdentities) {
  const Block sphere = [] {
    Block s = make_sphere("sphere", {33, 25, 17}, 2, 0.5, 5.0, 0.02);
    s.compute_metrics();
    return s;
  }();
  EXPECT_LT(metric_identity_error(sphere), 1e-12);
  Block wing = make_tube_grid("wing", {33, 35, 13}, 2, fly_wing_shape(3.0, 0.02), 0.005, 1.0);
  wing.compute_metrics();
  EXPECT_LT(metric_identity_error(wing), 1e-12);
  Block body = make_tube_grid("body", {33, 33, 9}, 2, fly_body_shape(3.0, false), 0.01, 1.0);
  body.compute_metrics();
  EXPECT_LT(metric_identity_error(body), 1e-12);
}

TEST(Sphere, VolumesConvergeAtSecondOrderToTheShell) {
  const double R = 0.5, Ro = 2.0;
  const double exact = 4.0 / 3.0 * kPi * (Ro * Ro * Ro - R * R * R);
  double previous = 0.0;
  std::vector<double> errors;
  for (int n : {9, 17, 33}) {
    Block s = make_sphere("s", {2 * n - 1, n, n}, 2, R, Ro, (Ro - R) / (n - 1));  // uniform in r
    s.compute_metrics();
    const double v = sum_volumes(s);
    errors.push_back(std::abs(v - exact) / exact);
    previous = v;
  }
  (void)previous;
  EXPECT_LT(errors.back(), 0.01);
  EXPECT_GT(errors[0] / errors[1], 3.2);  // ~4 for second order
  EXPECT_GT(errors[1] / errors[2], 3.5);
  EXPECT_LT(errors[1] / errors[2], 4.6);
}

TEST(Sphere, WakeClusteringKeepsTheSpheresAndConcentratesTheAnglesBehind) {
  // wake_clustering [c, d]: every node still on its sphere, the metric identities hold, the azimuth's
  // spacing at +x on the equator is (1 - c)/(1 + c) of that at +y and the polar angle's (1 - d)/(1 + d) of
  // that at the poles, to the mapping's discretisation; nodes half a turn apart stay so (the axis rows).
  const double c = 0.5, d = 0.4;
  Block s = make_sphere("s", {41, 25, 9}, 2, 0.5, 2.0, 0.05, {c, d});
  s.compute_metrics();
  EXPECT_LT(metric_identity_error(s), 1e-12);
  Block u = make_sphere("u", {41, 25, 9}, 2, 0.5, 2.0, 0.05);
  u.compute_metrics();
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 41; ++i)
      EXPECT_NEAR(s.point(i, j, 4).norm(), u.point(0, 0, 4).norm(), 1e-12);
  const int eq = 12;  // the equator's row (25 rows, nodes half a cell off the poles)
  auto between = [&](int i) {  // the angle between neighbouring nodes i, i + 1 on the equator
    return std::acos(std::clamp(s.point(i, eq, 0).normalized().dot(s.point(i + 1, eq, 0).normalized()), -1.0, 1.0));
  };
  const double behind = between(0), side = between(10);  // 41 nodes: i = 10 is a quarter turn
  EXPECT_NEAR(behind / side, (1 - c) / (1 + c), 0.02);
  for (int i = 0; i < 20; ++i)
    EXPECT_NEAR(s.point(i, eq, 0).normalized().dot(s.point(i + 20, eq, 0).normalized()), -1.0, 1e-12) << i;
  EXPECT_NEAR(s.point(0, eq, 0).normalized().x(), 1.0, 1e-12);  // th = 0 is +x
  auto polar = [&](int j) { return std::acos(s.point(0, j, 0).normalized().z()); };
  const double middle = polar(eq + 1) - polar(eq - 1), ends = polar(2) - polar(0);
  EXPECT_NEAR(middle / ends, (1 - d) / (1 + d), 0.03);
  EXPECT_NEAR(sum_volumes(s), sum_volumes(u), 0.01 * sum_volumes(u));
}

TEST(Cartesian, UniformCoreAndSmoothStretching) {
  // The paper's background x axis: 61 points over 60 c_m, core [-4, 4].
  const auto x = stretched_axis(61, -30.0, 30.0, -4.0, 4.0, 1.2, "x");
  ASSERT_EQ(x.size(), 61u);
  EXPECT_DOUBLE_EQ(x.front(), -30.0);
  EXPECT_DOUBLE_EQ(x.back(), 30.0);
  double h = -1.0, worst = 1.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double dx = x[i] - x[i - 1];
    ASSERT_GT(dx, 0.0);
    if (x[i - 1] >= -4.0 - 1e-12 && x[i] <= 4.0 + 1e-12) {
      if (h < 0) h = dx;
      EXPECT_NEAR(dx, h, 1e-12);  // uniform core
    }
    if (i > 1) {
      const double prev = x[i - 1] - x[i - 2];
      worst = std::max(worst, std::max(dx / prev, prev / dx));
    }
  }
  EXPECT_LE(worst, 1.2 + 1e-9);
  EXPECT_THROW(stretched_axis(11, -30.0, 30.0, -4.0, 4.0, 1.2, "x"), core::InputError);
}

// Wall-normal clustering: the first spacing and the total are met with a constant ratio (the sum of the geometric
// series); one cell cannot meet both and a ratio beyond 1e6 a cell is no grid: both refused, never a hang.
TEST(Clustering, TheFirstSpacingAndTheTotalAreMetWithAConstantRatio) {
  const auto d = grid::clustered_distances(9, 0.01, 1.0);
  ASSERT_EQ(d.size(), 9u);
  EXPECT_DOUBLE_EQ(d.front(), 0.0);
  EXPECT_NEAR(d.back(), 1.0, 1e-14);
  EXPECT_NEAR(d[1], 0.01, 1e-9);
  const double r = (d[2] - d[1]) / d[1];
  double sum = 0.0;
  for (int m = 0; m < 8; ++m) sum += 0.01 * std::pow(r, m);
  EXPECT_NEAR(sum, 1.0, 1e-9);
  for (int k = 2; k < 8; ++k) EXPECT_NEAR((d[k + 1] - d[k]) / (d[k] - d[k - 1]), r, 1e-9);
  EXPECT_THROW(grid::clustered_distances(2, 0.01, 1.0), core::InputError);
  EXPECT_THROW(grid::clustered_distances(3, 1e-300, 1.0), core::InputError);
  const auto uniform = grid::clustered_distances(2, 2.0, 1.0);  // a first spacing past the total: uniform
  EXPECT_DOUBLE_EQ(uniform.back(), 1.0);
}

TEST(Cartesian, ACentredCoreKeepsTheAxisSymmetric) {
  // A box 24 wide with the core [-1.1, 1.1] (the sphere's box with its walls 12 D away): with 51 points
  // the finest core that fits (15 cells, 17 and 18 beside it) puts no point on the axis and shifts the
  // grid by half a cell; the generator takes the finest core with equal sides instead: 14 cells (the
  // shipped sphere box's 0.157) with 18 on each side, and a point at 0.
  const auto x = stretched_axis(51, -12.0, 12.0, -1.1, 1.1, 1.15, "y");
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], -x[x.size() - 1 - i], 1e-12) << i;
  EXPECT_NEAR(x[25], 0.0, 1e-15);
  EXPECT_NEAR(x[26] - x[25], 2.2 / 14, 1e-12);
  for (std::size_t i = 2; i < x.size(); ++i) EXPECT_LE((x[i] - x[i - 1]) / (x[i - 1] - x[i - 2]), 1.15 + 1e-9) << i;
}

TEST(Shapes, WingPlanformAreaAndBodyLength) {
  // The generated wing surface (k = 0) projected on its plane: area of the upper half.
  const double L = 1.0;
  Block w = make_tube_grid("wing", {65, 71, 5}, 2, fly_wing_shape(L, 0.02), 0.005, 0.5);
  double area = 0.0;
  for (int j = 0; j < w.dims().nj - 1; ++j)
    for (int i = 0; i < w.dims().ni - 1; ++i) {
      const Vec3 a = w.point(i, j, 0), b = w.point(i + 1, j, 0), c = w.point(i + 1, j + 1, 0), d = w.point(i, j + 1, 0);
      const double cross = 0.5 * ((c - a).cross(d - b)).z();
      area += std::abs(cross);
    }
  area *= 0.5;  // upper and lower surfaces both project onto the planform
  EXPECT_NEAR(area, 0.3245, 0.01 * 0.3245);
  EXPECT_NEAR(kinematics::MaedaPlanform().area(), 0.3245, 0.001);
  // Body: 1.13-1.15 wing lengths along its axis (reference/drosophila.yaml, Aono et al. 2008: 2.78 mm).
  EXPECT_NEAR(fly_body_length(), 1.14, 0.02 * 1.14);
}

TEST(Quality, FoldedBlockIsRefusedNamingTheIndex) {
  Block b = perturbed_block(9, 4);
  // Fold one point far through its neighbours.
  b.set_point(4, 4, 4, b.point(4, 4, 4) + Vec3(0.0, 0.0, -2.0));
  b.compute_metrics();
  const Quality q = assess(b, false, 0.0);
  EXPECT_LE(q.min_volume, 0.0);
  try {
    require_positive_volumes(b, q);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid block 'perturbed': non-positive Jacobian"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("(i, j, k) = ("), std::string::npos);
  }
}

TEST(Quality, GeneratedFlierBlocksAreValid) {
  Block wing = make_tube_grid("wing", {33, 35, 13}, 2, fly_wing_shape(3.088, 0.02), 0.005, 1.0);
  wing.compute_metrics();
  Block body = make_tube_grid("body", {33, 33, 9}, 2, fly_body_shape(3.088, false), 0.01, 1.0);
  body.compute_metrics();
  Block ell = make_tube_grid("ellipsoid", {33, 33, 9}, 2, fly_body_shape(3.088, true), 0.01, 1.0);
  ell.compute_metrics();
  for (const Block* b : {&wing, &body, &ell}) {
    const Quality q = assess(*b, true, 129.0);
    EXPECT_GT(q.min_volume, 0.0) << describe(*b, q);
    ASSERT_TRUE(q.wall_spacing.has_value());
  }
}

TEST(Plot3d, RoundTripIsExactAndBadFilesAreRefused) {
  const fs::path dir = fs::path(FREEFLIGHT_TEST_TMP) / "grid_plot3d";
  fs::create_directories(dir);
  std::vector<Block> blocks{perturbed_block(7, 5), make_sphere("s", {9, 7, 5}, 2, 0.5, 2.0, 0.1)};
  for (bool binary : {true, false}) {
    const std::string path = (dir / (binary ? "g.bin" : "g.xyz")).string();
    write_plot3d(path, blocks, binary);
    const auto back = read_plot3d(path, binary, 2);
    ASSERT_EQ(back.size(), 2u);
    for (std::size_t b = 0; b < 2; ++b) {
      ASSERT_EQ(back[b].dims(), blocks[b].dims());
      for (int k = 0; k < blocks[b].dims().nk; ++k)
        for (int j = 0; j < blocks[b].dims().nj; ++j)
          for (int i = 0; i < blocks[b].dims().ni; ++i) ASSERT_EQ(back[b].point(i, j, k), blocks[b].point(i, j, k));
    }
    EXPECT_TRUE(back[1].periodic()[0]);  // the sphere's seam is found
    EXPECT_FALSE(back[0].periodic()[0]);
  }
  // Truncated binary, inconsistent header, garbage ascii.
  const std::string full = [&] {
    std::ifstream in(dir / "g.bin", std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  }();
  auto expect_refused = [&](const std::string& bytes, bool binary, const char* message) {
    const fs::path p = dir / "bad";
    std::ofstream(p, std::ios::binary) << bytes;
    try {
      read_plot3d(p.string(), binary, 2);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  for (std::size_t cut : {std::size_t{2}, std::size_t{10}, full.size() / 2, full.size() - 1}) {
    expect_refused(full.substr(0, cut), true, "truncated");
  }
  expect_refused(full + "xxxxxxxx", true, "longer than its header says");
  expect_refused("2\n3 3 3\n", false, "truncated");
  expect_refused("1\n2 2 2\n0 1 0 1 0 1 0 1 0 0 1 1 0 0 1 1 0 0 0 0 1 1 1 nope\n", false, "is not a finite number");
  expect_refused("1\n2 2 1\n", false, "each must be >= 2");
  expect_refused(std::string("\xff\xff\xff\x7f", 4), true, "not plausible");
  EXPECT_THROW(read_plot3d((dir / "missing").string(), true, 2), core::InputError);
}

TEST(Block, KeptForTheSearchesABlockHoldsCoordinatesAndVolumesThatMove) {
  // keep_points_and_volumes: what the overset searches need of a block whose tiles hold their own grids. The
  // coordinates and volumes are the same bits as with the area vectors, before and after a move; no area
  // vectors, grid velocities or accelerations are kept.
  Block b = make_sphere("s", {9, 7, 5}, 2, 0.5, 2.0, 0.1);
  b.compute_metrics();
  Block full = b;
  b.keep_points_and_volumes();
  for (const auto* s : {&b.metrics().s_xi, &b.metrics().s_eta, &b.metrics().s_zeta})
    for (const auto& c : *s) EXPECT_TRUE(c.empty());
  EXPECT_EQ(b.metrics().volume, full.metrics().volume);
  RigidMotion m;
  m.R = Eigen::AngleAxisd(0.4, Vec3(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
  m.p = Vec3(0.3, -0.1, 0.2);
  b.move(m);
  full.move(m);
  EXPECT_EQ(b.x(), full.x());
  EXPECT_EQ(b.y(), full.y());
  EXPECT_EQ(b.z(), full.z());
  EXPECT_EQ(b.metrics().volume, full.metrics().volume);
  for (const auto& c : b.metrics().s_xi) EXPECT_TRUE(c.empty());
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(b.velocity()[c].empty() && b.acceleration()[c].empty());
  EXPECT_FALSE(full.velocity()[0].empty());
}

TEST(Block, RigidGridVelocityAndContiguousLayout) {
  Block b = make_sphere("s", {9, 7, 5}, 2, 0.5, 2.0, 0.1);
  b.compute_metrics();
  const Block ref = b;
  // A block that never moved stores no grid velocities or accelerations (they are zero; the solvers read
  // an empty array as zero): the fixed background's 48 bytes a point on every rank.
  EXPECT_FALSE(b.moving());
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(b.velocity()[c].empty() && b.acceleration()[c].empty());
  // A placement turned by 0.7 rad about z and shifted: points at R x0 + p, velocity v + w x (x - p),
  // area vectors R S0, volumes unchanged; moves are relative to the first position, not the last.
  const Vec3 v(0.1, -0.2, 0.3), w(0.0, 0.0, 2.0), shift(1.0, 0.5, -0.25);
  RigidMotion m;
  m.R = Eigen::AngleAxisd(0.7, Vec3::UnitZ()).toRotationMatrix();
  m.p = shift, m.v = v, m.w = w, m.a = Vec3(0.0, 1.0, 0.0);
  b.move(m);
  b.move(m);
  EXPECT_TRUE(b.moving());
  for (int k = 0; k < 5; ++k) {
    const Vec3 p = b.point(3, 2, k);
    const std::size_t n = b.index(3, 2, k);
    EXPECT_LT((p - (m.R * ref.point(3, 2, k) + shift)).norm(), 1e-14);
    const Vec3 u(b.velocity()[0][n], b.velocity()[1][n], b.velocity()[2][n]);
    EXPECT_LT((u - (v + w.cross(p - shift))).norm(), 1e-14);
    const Vec3 acc(b.acceleration()[0][n], b.acceleration()[1][n], b.acceleration()[2][n]);
    EXPECT_LT((acc - (m.a + w.cross(w.cross(p - shift)))).norm(), 1e-13);
    for (int d = 0; d < 3; ++d) EXPECT_LT((b.area_vector(d, 3, 2, k) - m.R * ref.area_vector(d, 3, 2, k)).norm(), 1e-14);
    EXPECT_EQ(b.volume(3, 2, k), ref.volume(3, 2, k));
  }
  // One contiguous array per quantity, i fastest.
  EXPECT_EQ(b.index(1, 0, 0) - b.index(0, 0, 0), 1u);
  EXPECT_EQ(b.index(0, 1, 0) - b.index(0, 0, 0), static_cast<std::size_t>(b.ext_i()));
  EXPECT_EQ(b.x().size(), static_cast<std::size_t>((9 + 4) * (7 + 4) * (5 + 4)));
}

TEST(Locate, TrilinearWeightsReproduceLinearFields) {
  const Block b = perturbed_block(9, 6);
  // A linear field interpolates exactly (method.md E.5, 6) at points inside the block.
  auto f = [](const Vec3& p) { return 1.0 + 2.0 * p.x() - 0.5 * p.y() + 3.0 * p.z(); };
  for (const Vec3& target : {Vec3(0.41, 0.37, 0.52), Vec3(0.2, 0.6, 0.3), Vec3(0.75, 0.25, 0.45)}) {
    const auto cp = locate(b, target);
    ASSERT_TRUE(cp.has_value());
    const auto w = cp->weights();
    double value = 0.0, sum = 0.0;
    Vec3 x = Vec3::Zero();
    for (int m = 0; m < 8; ++m) {
      const Vec3 c = b.point(cp->cell[0] + (m & 1), cp->cell[1] + ((m >> 1) & 1), cp->cell[2] + ((m >> 2) & 1));
      x += w[m] * c;
      value += w[m] * f(c);
      sum += w[m];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_LT((x - target).norm(), 1e-12);  // the weights reproduce the position ...
    EXPECT_NEAR(value, f(target), 1e-12);   // ... and so any linear field
  }
  EXPECT_FALSE(locate(b, Vec3(5.0, 5.0, 5.0)).has_value());
}

namespace {

/// Whether two doubles are the same bits (so +0 and -0 differ, as they would in a file).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Counts the points (ghosts included) where point(), volume() or area_vector() of a and b differ in any bit.
int differing_points(const Block& a, const Block& b) {
  int bad = 0;
  const int g = a.ghosts();
  for (int k = -g; k < a.dims().nk + g; ++k)
    for (int j = -g; j < a.dims().nj + g; ++j)
      for (int i = -g; i < a.dims().ni + g; ++i) {
        bool same = same_bits(a.volume(i, j, k), b.volume(i, j, k));
        for (int c = 0; c < 3; ++c) {
          same = same && same_bits(a.point(i, j, k)[c], b.point(i, j, k)[c]);
          for (int d = 0; d < 3; ++d) same = same && same_bits(a.area_vector(d, i, j, k)[c], b.area_vector(d, i, j, k)[c]);
        }
        bad += same ? 0 : 1;
      }
  return bad;
}

}  // namespace

TEST(Block, HeldAsGridLinesItGivesTheBitsOfItsArrays) {
  // A Cartesian block held as its lines (what every rank keeps of a background) computes its points, area
  // vectors and volumes where asked with compute_metrics()'s operations: the same bits (zeros' signs too) at
  // every point and ghost, unmoved and translated, and so do the tiles cut out of it.
  std::array<std::vector<double>, 3> axes;
  for (int d = 0; d < 3; ++d) {
    double x = -1.3 - d, h = 0.11 + 0.02 * d;
    for (int m = 0; m < 9 + 2 * d; ++m) axes[d].push_back(x), x += h, h *= 1.17 - 0.03 * d;  // stretched
  }
  Block full = make_cartesian("bg", axes, 2);
  full.compute_metrics();
  Block lines = Block::from_lines("bg", axes, 2);
  ASSERT_TRUE(lines.lines_only());
  EXPECT_TRUE(lines.x().empty() && lines.metrics().volume.empty());
  EXPECT_EQ(lines.dims(), full.dims());
  EXPECT_EQ(differing_points(full, lines), 0);
  const Block a = cut(full, {1, 0, 2}, {6, 5, 9}), b = cut(lines, {1, 0, 2}, {6, 5, 9});
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.metrics().volume, b.metrics().volume);
  EXPECT_EQ(differing_points(a, b), 0);
  RigidMotion m;
  m.p = Vec3(0.3, -1.7, 2.1);  // a remeshing shift
  full.move(m), lines.move(m);
  EXPECT_EQ(differing_points(full, lines), 0);
  EXPECT_GT(lines.volume(3, 3, 3), 0.0);
  // A mutation that breaks the replica is seen: a volume off by one ulp.
  EXPECT_FALSE(same_bits(lines.volume(3, 3, 3), std::nextafter(full.volume(3, 3, 3), 1.0)));
  m.R = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_THROW(lines.move(m), std::logic_error);
}

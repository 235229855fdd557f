// The block solver: free-stream and quiescent preservation on a curvilinear block (the metric
// identities at work), and a diverging run reported with its step, block and point.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "freeflight/core/error.hpp"
#include "freeflight/flow/solver.hpp"
#include "freeflight/grid/generators.hpp"

using namespace freeflight;
using flow::State;
using flow::Vec3;

namespace {
/// A smooth curvilinear block (sheared and wavy), ghosts from the same mapping.
grid::Block curvilinear(int n) {
  grid::Block b("curved", {n, n + 2, n - 1}, 2);
  for (int k = -2; k < b.dims().nk + 2; ++k)
    for (int j = -2; j < b.dims().nj + 2; ++j)
      for (int i = -2; i < b.dims().ni + 2; ++i) {
        const double x = double(i) / (n - 1), y = double(j) / (n + 1), z = double(k) / (n - 2);
        b.set_point(i, j, k, {x + 0.15 * std::sin(2.0 * y + 0.5) + 0.1 * z, y + 0.1 * std::sin(3.0 * x) * std::cos(z),
                              z + 0.08 * std::cos(2.5 * x + y)});
      }
  b.compute_metrics();
  return b;
}

double max_deviation(const flow::BlockSolver& s, const State& q0) {
  double worst = 0.0;
  const auto n = s.block().dims();
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) worst = std::max(worst, (s.q(i, j, k) - q0).cwiseAbs().maxCoeff());
  return worst;
}

/// A started flow from rest: `steps` steps of 0.1, each converged to 1e-10 (checked); the state at the
/// real points and the sub-iterations taken.
std::vector<State> converged_steps(const grid::Block& b, const std::array<flow::FaceBc, 6>& faces, flow::FlowParams p,
                                   int steps, int& subiterations) {
  p.nu = 0.05;
  p.residual_drop = 1e-10;
  p.divergence_tolerance = 1e-10;
  flow::BlockSolver s(b, faces, p);
  s.initialize(State(0.0, 0.0, 0.0, 0.0), 0.0);
  subiterations = 0;
  for (int n = 1; n <= steps; ++n) {
    const flow::IterationStats st = s.step(0.1, 0.1 * n);
    EXPECT_TRUE(st.converged) << "step " << n;
    subiterations += st.iterations;
  }
  std::vector<State> q;
  const grid::Dims d = b.dims();
  for (int k = 0; k < d.nk; ++k)
    for (int j = 0; j < d.nj; ++j)
      for (int i = 0; i < d.ni; ++i) q.push_back(s.q(i, j, k));
  return q;
}

double largest_difference(const std::vector<State>& a, const std::vector<State>& c) {
  double diff = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) diff = std::max(diff, (a[m] - c[m]).cwiseAbs().maxCoeff());
  return diff;
}
}  // namespace

TEST(Solver, FreeStreamAndRestArePreservedOnACurvilinearBlock) {
  const grid::Block b = curvilinear(13);
  for (const State& q0 : {State(0.0, 1.0, 0.3, -0.2), State(0.25, 0.0, 0.0, 0.0)}) {
    std::array<flow::FaceBc, 6> faces;
    for (auto& f : faces) {
      f.type = flow::BcType::kFarfield;  // zero-gradient velocity, p held
      f.pressure = q0[0];
    }
    flow::FlowParams p;
    p.nu = 0.01;
    p.max_subiterations = 5;
    flow::BlockSolver s(b, faces, p);
    s.initialize(q0, 0.0);
    for (int n = 1; n <= 50; ++n) s.step(0.05, 0.05 * n);
    EXPECT_LT(max_deviation(s, q0), 1e-10) << q0.transpose();
  }
}

TEST(Solver, UnsupportedFacesAndDivergenceAreReportedPlainly) {
  const grid::Block b = curvilinear(9);
  std::array<flow::FaceBc, 6> faces;
  faces[0].type = flow::BcType::kPeriodic;  // without a periodic partner
  EXPECT_THROW(flow::BlockSolver(b, faces, flow::FlowParams{}), core::InputError);
  // An absurd state: the finite-value check names the point.
  faces[0].type = flow::BcType::kFarfield;
  flow::BlockSolver s(b, faces, flow::FlowParams{});
  s.initialize(State(std::nan(""), 0, 0, 0), 0.0);
  try {
    s.check_finite("step 7");
    FAIL() << "no error";
  } catch (const core::DivergedError& e) {
    EXPECT_NE(std::string(e.what()).find("the flow diverged at step 7: block 'curved', point (i, j, k)"), std::string::npos)
        << e.what();
  }
}

TEST(Solver, FreeStreamAndRestArePreservedOnARigidlyMovingCurvilinearBlock) {
  // Translation plus rotation about a tilted axis: the grid terms satisfy the discrete GCL exactly.
  const grid::Block b = curvilinear(13);
  const Vec3 v(0.3, -0.1, 0.2), w(0.4, 0.9, -0.5);
  auto motion = [&](double t) {
    flow::RigidMotion m;
    const double angle = w.norm() * t;
    m.R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix();
    m.p = v * t;
    m.v = v;
    m.w = w;
    return m;
  };
  for (const State& q0 : {State(0.0, 1.0, 0.3, -0.2), State(0.0, 0.0, 0.0, 0.0)}) {
    std::array<flow::FaceBc, 6> faces;
    for (auto& f : faces) f.type = flow::BcType::kFarfield;
    flow::FlowParams p;
    p.nu = 0.01;
    p.max_subiterations = 5;
    flow::BlockSolver s(b, faces, p);
    s.set_motion(motion(0.0));
    s.initialize(q0, 0.0);
    for (int n = 1; n <= 50; ++n) {
      s.set_motion(motion(0.05 * n));
      s.step(0.05, 0.05 * n);
    }
    EXPECT_LT(max_deviation(s, q0), 1e-10) << q0.transpose();
  }
  // With the plain grid terms k_t = -x_t . S the same run drifts to 1.5e-3 (measured): the identity
  // sum_d delta_d (r x S_d) = 0 then holds only to truncation error (1e-6 on this block).
}

TEST(Solver, FringePointsAreSetFromOutsideAndHolesAreNeverRead) {
  // The overset contract: a hole (NaN here, so any read would show) wrapped in two layers of fringe
  // receivers that the coupling sets between sub-iterations; the field points around stay a uniform
  // stream, the fringes hold what was set, the holes are untouched and ignored by the checks.
  const grid::Block b = curvilinear(13);
  const State q0(0.1, 1.0, 0.3, -0.2);
  std::array<flow::FaceBc, 6> faces;
  for (auto& f : faces) {
    f.type = flow::BcType::kFarfield;
    f.pressure = q0[0];
  }
  flow::FlowParams p;
  p.max_subiterations = 5;
  int calls = 0;
  auto in_box = [](int i, int j, int k, int lo, int hi) {
    return i >= lo && i <= hi && j >= lo && j <= hi && k >= lo && k <= hi;
  };
  flow::Coupling coupling;
  coupling.fringe = [&](flow::BlockSolver& s) {
    ++calls;
    const auto n = s.block().dims();
    for (int k = 0; k < n.nk; ++k)
      for (int j = 0; j < n.nj; ++j)
        for (int i = 0; i < n.ni; ++i)
          if (s.iblank()[s.block().index(i, j, k)] == flow::kFringe) s.set_point(i, j, k, q0);
  };
  flow::BlockSolver s(b, faces, p, coupling);
  const auto n = b.dims();
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        auto& ib = s.iblank()[b.index(i, j, k)];
        if (in_box(i, j, k, 5, 7)) ib = flow::kHole;
        else if (in_box(i, j, k, 3, 9)) ib = flow::kFringe;
      }
  s.initialize(State(0.0, 0.5, 0.0, 0.0), 0.0);  // fringes set by the coupling, the rest relaxes to q0
  for (int k = 5; k <= 7; ++k)
    for (int j = 5; j <= 7; ++j)
      for (int i = 5; i <= 7; ++i) s.set_point(i, j, k, State::Constant(std::nan("")));
  for (int step = 1; step <= 5; ++step) s.step(0.05, 0.05 * step);
  EXPECT_NO_THROW(s.check_finite("step 5"));
  EXPECT_GT(calls, 5);
  EXPECT_TRUE(std::isfinite(s.kinetic_energy()));
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const State q = s.q(i, j, k);
        if (in_box(i, j, k, 5, 7)) {
          EXPECT_TRUE(std::isnan(q[1])) << i << " " << j << " " << k;
        } else if (in_box(i, j, k, 3, 9)) {
          EXPECT_EQ((q - q0).cwiseAbs().maxCoeff(), 0.0);
        } else {
          EXPECT_TRUE(q.allFinite()) << i << " " << j << " " << k;
        }
      }
}

TEST(Solver, FreeStreamCrossesTheAxisOfASphereOGrid) {
  // A spherical shell O-grid (i around, periodic; j pole to pole with axis faces; k radial), the
  // stream entering and leaving through both radial faces: the flow across the polar axes goes
  // through the axis ghosts (the points half a turn round) and must stay uniform.
  grid::Block b = grid::make_sphere("shell", {25, 17, 9}, 2, 0.5, 1.5, 0.05);
  b.compute_metrics();
  std::array<flow::FaceBc, 6> faces;
  faces[0].type = faces[1].type = flow::BcType::kPeriodic;
  faces[2].type = faces[3].type = flow::BcType::kAxis;
  const State q0(0.0, 0.6, -0.3, 0.8);  // oblique to the axis
  for (int f = 4; f < 6; ++f) faces[f].type = flow::BcType::kInlet, faces[f].velocity = Vec3(q0[1], q0[2], q0[3]);
  flow::FlowParams p;
  p.nu = 0.01;
  p.max_subiterations = 10;
  flow::BlockSolver s(b, faces, p);
  s.initialize(q0, 0.0);
  for (int n = 1; n <= 20; ++n) s.step(0.05, 0.05 * n);
  EXPECT_LT(max_deviation(s, q0), 1e-10);
  // The same with the shell translating and turning (the grid terms cross the axis too).
  flow::BlockSolver m(b, faces, p);
  m.initialize(q0, 0.0);
  const Vec3 v(0.2, -0.1, 0.3), w(0.0, 0.4, 0.3);
  for (int n = 1; n <= 20; ++n) {
    const double t = 0.05 * n;
    flow::RigidMotion r;
    r.R = Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
    r.p = v * t;
    r.v = v;
    r.w = w;
    m.set_motion(r);
    m.step(0.05, t);
  }
  EXPECT_LT(max_deviation(m, q0), 1e-10);
  // An axis face needs a periodic i with an odd count: refused otherwise.
  std::array<flow::FaceBc, 6> bad = faces;
  bad[0].type = bad[1].type = flow::BcType::kFarfield;
  EXPECT_THROW(flow::BlockSolver(b, bad, p), core::InputError);
}

// flow.lusgs_relaxation scales the spectral radii of the sweeps only: the steps converge to the same
// state, in fewer sub-iterations below 1 (a started channel flow on the curvilinear block).
TEST(Solver, LusgsRelaxationChangesTheRateNotTheAnswer) {
  const grid::Block b = curvilinear(13);
  std::array<flow::FaceBc, 6> faces;
  faces[0].type = flow::BcType::kInlet;
  faces[0].velocity = Vec3(1.0, 0.0, 0.0);
  faces[1].type = flow::BcType::kOutlet;
  faces[2].type = faces[3].type = flow::BcType::kWall;
  faces[4].type = faces[5].type = flow::BcType::kSlip;
  auto run = [&](double omega, int& subiterations) {
    flow::FlowParams p;
    p.max_subiterations = 2000;
    p.lusgs_relaxation = omega;
    return converged_steps(b, faces, p, 4, subiterations);
  };
  int classical = 0, relaxed = 0;
  const double diff = largest_difference(run(1.0, classical), run(0.75, relaxed));
  std::printf("LU-SGS relaxation 1 / 0.75: %d / %d sub-iterations over 4 steps, largest difference %.2e\n", classical,
              relaxed, diff);
  EXPECT_LT(diff, 1e-7);
  EXPECT_LT(relaxed, classical);
}

// flow.wall_normal_lines solves the sweeps' lines normal to the first wall face whole (4x4 block
// tridiagonal): a preconditioner, so the steps converge to the same state, and in fewer sub-iterations
// where the cells next to the walls are thin. A started channel flow between walls at kmin and kmax
// whose first cells are 0.004 of its height (aspect ratio 20 there), and the curvilinear block with its
// walls at j (the lines along j).
TEST(Solver, WallNormalLinesChangeTheRateNotTheAnswer) {
  grid::Block channel("channel", {13, 7, 25}, 2);
  for (int k = -2; k < 27; ++k)
    for (int j = -2; j < 9; ++j)
      for (int i = -2; i < 15; ++i) {
        const double s = double(k) / 24.0, z = 0.5 * (1.0 + std::tanh(3.0 * (2.0 * s - 1.0)) / std::tanh(3.0));
        channel.set_point(i, j, k, {double(i) / 12.0, double(j) / 12.0, z});
      }
  channel.compute_metrics();
  std::array<flow::FaceBc, 6> along_k;
  along_k[0].type = flow::BcType::kInlet;
  along_k[0].velocity = Vec3(1.0, 0.0, 0.0);
  along_k[1].type = flow::BcType::kOutlet;
  along_k[2].type = along_k[3].type = flow::BcType::kSlip;
  along_k[4].type = along_k[5].type = flow::BcType::kWall;
  std::array<flow::FaceBc, 6> along_j = along_k;
  along_j[2].type = along_j[3].type = flow::BcType::kWall;
  along_j[4].type = along_j[5].type = flow::BcType::kSlip;
  auto run = [](const grid::Block& b, const std::array<flow::FaceBc, 6>& faces, bool lines, int& subiterations) {
    flow::FlowParams p;
    p.max_subiterations = 4000;
    p.wall_normal_lines = lines;
    return converged_steps(b, faces, p, 3, subiterations);
  };
  int points = 0, lines = 0;
  const auto a = run(channel, along_k, false, points), c = run(channel, along_k, true, lines);
  const double diff = largest_difference(a, c);
  std::printf("stretched channel, point / line sweeps: %d / %d sub-iterations over 3 steps, largest difference %.2e\n",
              points, lines, diff);
  EXPECT_LT(diff, 1e-7);
  EXPECT_LT(lines, points);
  const grid::Block b = curvilinear(13);
  int points_j = 0, lines_j = 0;
  const double diff_j = largest_difference(run(b, along_j, false, points_j), run(b, along_j, true, lines_j));
  std::printf("curvilinear block, walls at j, point / line sweeps: %d / %d sub-iterations, largest difference %.2e\n",
              points_j, lines_j, diff_j);
  EXPECT_LT(diff_j, 1e-7);
}

// The residual is a sum of face fluxes, each added to one point and subtracted from its neighbour: over
// a block periodic in every direction the residuals of all solved points sum to zero (to round-off) for
// every MUSCL limiter, while the limiters change the residual itself where the field has extrema. And a
// free stream stays a free stream on the curvilinear block with every limiter (the metric identities).
TEST(Solver, FaceFluxesTelescopeAndKeepAFreeStreamWithEveryLimiter) {
  const int n = 12;  // 11 distinct planes per direction, the seam stored twice
  grid::Block box("box", {n, n + 1, n - 1}, 2);
  for (int k = -2; k < box.dims().nk + 2; ++k)
    for (int j = -2; j < box.dims().nj + 2; ++j)
      for (int i = -2; i < box.dims().ni + 2; ++i)
        box.set_point(i, j, k, {double(i) / (n - 1), 1.3 * double(j) / n, 0.8 * double(k) / (n - 2)});
  box.compute_metrics();
  std::array<flow::FaceBc, 6> periodic;
  for (auto& f : periodic) f.type = flow::BcType::kPeriodic;
  constexpr double kTwoPi = 6.283185307179586;
  auto field = [&](const Vec3& x) {
    const double a = kTwoPi * x.x(), b = kTwoPi * x.y() / 1.3, c = kTwoPi * x.z() / 0.8;
    return State(0.3 * std::sin(a + b), 1.0 + 0.5 * std::cos(b) * std::sin(c), 0.4 * std::sin(c + a), -0.2 * std::cos(a));
  };
  std::vector<double> first_residual;
  for (flow::Limiter limiter : {flow::Limiter::kNone, flow::Limiter::kMinmod, flow::Limiter::kVanAlbada}) {
    flow::FlowParams p;
    p.nu = 0.02;
    p.limiter = limiter;
    flow::BlockSolver s(box, periodic, p);
    s.set_state(field, 0.0);
    s.begin_steady();
    flow::ResidualScale scale;
    s.subiteration(1, scale);
    double sum[4] = {0, 0, 0, 0}, gross = 0.0;
    std::vector<double> r;
    for (std::size_t m = 0; m < box.size(); ++m) {
      if (!s.solved(m)) continue;
      for (int c = 0; c < 4; ++c) sum[c] += s.residual()[c][m], gross += std::abs(s.residual()[c][m]);
      r.push_back(s.residual()[1][m]);
    }
    ASSERT_GT(gross, 1e-3);
    for (int c = 0; c < 4; ++c) EXPECT_LT(std::abs(sum[c]), 1e-13 * gross) << "limiter " << int(limiter) << " eq " << c;
    if (first_residual.empty()) {
      first_residual = r;
    } else {
      double change = 0.0;
      for (std::size_t m = 0; m < r.size(); ++m) change = std::max(change, std::abs(r[m] - first_residual[m]));
      EXPECT_GT(change, 1e-6) << "limiter " << int(limiter) << " left the residual as it was";
    }
    // A free stream on the curvilinear block.
    const grid::Block b = curvilinear(11);
    const State q0(0.1, 0.8, -0.3, 0.25);
    std::array<flow::FaceBc, 6> faces;
    for (auto& f : faces) f.type = flow::BcType::kFarfield, f.pressure = q0[0];
    flow::BlockSolver fs(b, faces, p);
    fs.initialize(q0, 0.0);
    for (int step = 1; step <= 5; ++step) fs.step(0.05, 0.05 * step);
    EXPECT_LT(max_deviation(fs, q0), 1e-11) << "limiter " << int(limiter);
  }
}

#include "freeflight/grid/generators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "freeflight/core/error.hpp"
#include "freeflight/kinematics/geometry.hpp"

namespace freeflight::grid {
namespace {

constexpr double kPi = std::numbers::pi;

/// Ratio r >= 1 with h (r + r^2 + ... + r^N) = L; 0 when even r = 1 overshoots; inf when none <= rmax.
double side_ratio(double h, int N, double L, double rmax) {
  if (N == 0) return L <= 1e-12 * std::max(1.0, h) ? 1.0 : std::numeric_limits<double>::infinity();
  if (L <= 0) return std::numeric_limits<double>::infinity();
  auto length = [&](double r) {
    double sum = 0.0, p = 1.0;
    for (int m = 0; m < N; ++m) sum += (p *= r);
    return h * sum;
  };
  if (length(1.0) > L * (1 + 1e-12)) return 0.0;
  if (length(rmax) < L) return std::numeric_limits<double>::infinity();
  double lo = 1.0, hi = rmax;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (length(mid) < L ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

namespace {

/// The axis of stretched_axis with Nc uniform core cells of [ua, ub], the side cells split so that the
/// larger side ratio is smallest (`equal_sides`: only as many on both sides); empty when none fits.
std::vector<double> axis_with_core(int n, double a, double b, double ua, double ub, int Nc, double max_ratio,
                                   bool equal_sides) {
  const int cells = n - 1;
  const double Lc = ub - ua, Ll = ua - a, Lr = b - ub, h = Lc / Nc;
  int best_l = -1;
  double best_r = std::numeric_limits<double>::infinity(), rl_best = 1, rr_best = 1;
  for (int Nl = 0; Nl <= cells - Nc; ++Nl) {
    const int Nr = cells - Nc - Nl;
    if (equal_sides && Nl != Nr) continue;
    const double rl = side_ratio(h, Nl, Ll, max_ratio), rr = side_ratio(h, Nr, Lr, max_ratio);
    if (rl < 1.0 || rr < 1.0 || !std::isfinite(rl) || !std::isfinite(rr)) continue;
    if (std::max(rl, rr) < best_r) best_r = std::max(rl, rr), best_l = Nl, rl_best = rl, rr_best = rr;
  }
  if (best_l < 0) return {};
  const int Nl = best_l, Nr = cells - Nc - Nl;
  std::vector<double> x(n);
  x[Nl] = ua;
  for (int m = 1; m <= Nc; ++m) x[Nl + m] = ua + Lc * m / Nc;
  double dx = h;
  for (int m = 1; m <= Nl; ++m) x[Nl - m] = x[Nl - m + 1] - (dx *= rl_best);
  dx = h;
  for (int m = 1; m <= Nr; ++m) x[Nl + Nc + m] = x[Nl + Nc + m - 1] + (dx *= rr_best);
  x.front() = a;  // remove the bisection's last rounding
  x.back() = b;
  return x;
}

}  // namespace

std::vector<double> stretched_axis(int n, double a, double b, std::optional<double> ua, std::optional<double> ub,
                                   double max_ratio, const std::string& what) {
  const int cells = n - 1;
  if (!ua || !ub) {
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = a + (b - a) * i / cells;
    return x;
  }
  // The finest core spacing that fits wins. A core centred in the axis first tries grids with as many
  // cells on both sides (a point on the centre when the core's count is even): a flow symmetric about
  // the centre, e.g. a wake on its axis, then meets the same grid on both sides (docs/grid.md).
  const double Ll = *ua - a, Lr = b - *ub;
  const bool centred = std::abs(Ll - Lr) <= 1e-12 * std::max({1.0, Ll, Lr});
  for (const bool equal_sides : {true, false}) {
    if (equal_sides && !centred) continue;
    for (int Nc = cells; Nc >= 1; --Nc)
      if (auto x = axis_with_core(n, a, b, *ua, *ub, Nc, max_ratio, equal_sides); !x.empty()) return x;
  }
  throw core::InputError(fmt::format(
      "{}: {} points cannot cover [{}, {}] with a uniform core [{}, {}] and stretching ratio <= {}: give more "
      "points, a smaller core or a larger max_stretch_ratio",
      what, n, a, b, *ua, *ub, max_ratio));
}

std::vector<double> clustered_distances(int n, double first, double total) {
  std::vector<double> d(n, 0.0);
  const int cells = n - 1;
  if (first * cells >= total) {
    for (int k = 0; k < n; ++k) d[k] = total * k / cells;
    return d;
  }
  if (cells < 2) {  // one cell cannot start with `first` and end at `total`: no ratio exists
    throw core::InputError(fmt::format("a wall-normal distribution needs at least 3 points to start at a spacing of {} "
                                       "and span {}; {} given",
                                       first, total, n));
  }
  auto length = [&](double r) {
    double sum = 0.0, p = first;
    for (int m = 0; m < cells; ++m) sum += p, p *= r;
    return sum;
  };
  double lo = 1.0, hi = 2.0;
  while (length(hi) < total) {
    hi *= 2.0;
    if (hi > 1e6) {
      throw core::InputError(fmt::format("a wall-normal distribution of {} points cannot span {} from a first spacing "
                                         "of {}: the spacings would grow by more than 1e6 a cell",
                                         n, total, first));
    }
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (length(mid) < total ? lo : hi) = mid;
  }
  const double r = 0.5 * (lo + hi);
  double step = first;
  for (int k = 1; k < n; ++k) d[k] = d[k - 1] + step, step *= r;
  const double scale = total / d.back();  // remove the bisection's rounding
  for (double& v : d) v *= scale;
  return d;
}

Block make_cartesian(const std::string& name, const std::array<std::vector<double>, 3>& axes, int ghosts) {
  Block b(name, {static_cast<int>(axes[0].size()), static_cast<int>(axes[1].size()), static_cast<int>(axes[2].size())},
          ghosts);
  auto coord = [&](const std::vector<double>& a, int i) {
    const int n = static_cast<int>(a.size());
    if (i < 0) return a[0] + i * (a[1] - a[0]);
    if (i >= n) return a[n - 1] + (i - n + 1) * (a[n - 1] - a[n - 2]);
    return a[i];
  };
  for (int k = -ghosts; k < b.dims().nk + ghosts; ++k)
    for (int j = -ghosts; j < b.dims().nj + ghosts; ++j)
      for (int i = -ghosts; i < b.dims().ni + ghosts; ++i)
        b.set_point(i, j, k, {coord(axes[0], i), coord(axes[1], j), coord(axes[2], k)});
  return b;
}

Block make_tube_grid(const std::string& name, Dims dims, int ghosts, const TubeShape& shape, double wall_spacing,
                     double outer_distance, TubeClustering cluster) {
  const std::vector<double> d = clustered_distances(dims.nk, wall_spacing, outer_distance);
  auto dist = [&](int k) {
    if (k < 0) return k * d[1];
    if (k >= dims.nk) return d.back() + (k - dims.nk + 1) * (d.back() - d[dims.nk - 2]);
    return d[k];
  };
  auto build = [&](double orientation) {
    Block b(name, dims, ghosts);
    b.periodic()[0] = true;
    for (int j = -ghosts; j < dims.nj + ghosts; ++j) {
      // Nodes half a cell off the closed ends; a ghost row beyond an end is the real row as far
      // inside it, half a turn round: the grid line continues through the axis.
      const int jr = j < 0 ? -j - 1 : (j >= dims.nj ? 2 * dims.nj - 1 - j : j);
      const double turn = jr == j ? 0.0 : kPi;
      const double v = (jr + 0.5) / dims.nj;
      const double eta = kPi * v + 0.5 * cluster.middle * std::sin(2.0 * kPi * v);
      const double s = std::clamp(0.5 * (1.0 - std::cos(eta)), 0.0, 1.0);
      const TubeSection q = shape(s);
      for (int i = -ghosts; i < dims.ni + ghosts; ++i) {
        const double u = double(i) / (dims.ni - 1);
        // Half a turn apart stays half a turn apart (th(u + 1/2) = th(u) + pi): the rows beyond an axis
        // are real rows.
        const double th = orientation * (2.0 * kPi * u - 0.5 * cluster.around * std::sin(4.0 * kPi * u)) + turn;
        for (int k = -ghosts; k < dims.nk + ghosts; ++k) {
          const double dk = dist(k);
          const Vec3 p = q.c + (q.rn + dk * std::sin(eta)) * std::cos(th) * q.n +
                         (q.rb + dk * std::sin(eta)) * std::sin(th) * q.b - dk * std::cos(eta) * q.t;
          b.set_point(i, j, k, p);
        }
      }
    }
    return b;
  };
  Block b = build(1.0);
  // Right-handed (i, j, k): the triple product of the grid lines at a mid point must be positive.
  const int i = dims.ni / 3, j = dims.nj / 2, k = dims.nk / 2;
  const Vec3 xi = b.point(i + 1, j, k) - b.point(i - 1, j, k), eta = b.point(i, j + 1, k) - b.point(i, j - 1, k),
             zeta = b.point(i, j, k + 1) - b.point(i, j, k - 1);
  if (xi.dot(eta.cross(zeta)) < 0) b = build(-1.0);
  return b;
}

Block make_sphere(const std::string& name, Dims dims, int ghosts, double radius, double outer_radius,
                  double wall_spacing, TubeClustering cluster) {
  // A sphere is the tube of centreline z from +R to -R with circular sections R sin(eta); its offset
  // surfaces (R + d) are exact spheres.
  auto shape = [radius](double s) {
    const double cz = 1.0 - 2.0 * s;  // = cos(eta)
    const double r = radius * std::sqrt(std::max(0.0, 1.0 - cz * cz));
    return TubeSection{Vec3(0, 0, radius * cz), Vec3(0, 0, -1), Vec3(1, 0, 0), Vec3(0, 1, 0), r, r};
  };
  return make_tube_grid(name, dims, ghosts, shape, wall_spacing, outer_radius - radius, cluster);
}

namespace {

/// Samples of a centreline with radii, interpolated linearly in arc length.
struct Sampled {
  std::vector<Vec3> c;
  std::vector<double> rn, rb;
  TubeSection at(double s) const {
    const double x = s * (c.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(x), c.size() - 2);
    const double f = x - i;
    TubeSection q;
    q.c = (1 - f) * c[i] + f * c[i + 1];
    q.t = (c[i + 1] - c[i]).normalized();
    q.rn = (1 - f) * rn[i] + f * rn[i + 1];
    q.rb = (1 - f) * rb[i] + f * rb[i + 1];
    return q;
  }
};

// Maeda's body, method.md D.3, in L_w. The trunk: circular sections along an arc.
constexpr double kArcR = 0.9464435, kArcX0 = -0.2447699, kArcZ0 = -0.9301255;
constexpr double kHeadX = 0.17, kHeadZ = -0.10, kHeadA = 0.0925, kHeadB = 0.135;

double trunk_radius(double s) { return kinematics::maeda_trunk_radius(s); }

/// Point of the arc at trunk parameter s (0 head end, 1 tail end), x forward, z up.
Vec3 arc_point(double s) {
  const double a = (112.0 + s * (53.0 - 112.0)) * kPi / 180.0;
  return {kArcX0 - kArcR * std::cos(a), 0.0, kArcZ0 + kArcR * std::sin(a)};
}

/// Half-width of the head ellipsoid at a centreline point (its section there, approximately).
double head_radius(const Vec3& p) {
  const double q = 1.0 - std::pow((p.x() - kHeadX) / kHeadA, 2) - std::pow((p.z() - kHeadZ) / kHeadB, 2);
  return q > 0 ? kHeadB * std::sqrt(q) : 0.0;
}

/// The body's centreline from the head tip to the tail cap, with radii: the arc continued straight
/// (along its head-end tangent) through the head ellipsoid, and a round cap on the flat tail end.
Sampled maeda_body() {
  constexpr int n = 4000;
  Sampled out;
  const Vec3 head_end = arc_point(0.0);
  const Vec3 out_dir = (arc_point(0.0) - arc_point(1e-6)).normalized();  // forward along the tangent
  // Where the straight continuation leaves the head ellipsoid (bisection on head_radius > 0).
  double lo = 0.0, hi = 0.5;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (head_radius(head_end + mid * out_dir) > 0 ? lo : hi) = mid;
  }
  const double head_len = lo;
  const double arc_len = kArcR * (112.0 - 53.0) * kPi / 180.0;
  const double tail_r = trunk_radius(1.0);
  const Vec3 tail_end = arc_point(1.0);
  const Vec3 tail_dir = (arc_point(1.0) - arc_point(1.0 - 1e-6)).normalized();
  const double total = head_len + arc_len + tail_r;
  for (int m = 0; m <= n; ++m) {
    const double sigma = total * m / n;  // arc length from the head tip
    Vec3 c;
    double r;
    if (sigma < head_len) {
      c = head_end + (head_len - sigma) * out_dir;
      r = head_radius(c);
    } else if (sigma <= head_len + arc_len) {
      const double s = (sigma - head_len) / arc_len;
      c = arc_point(s);
      r = std::max(trunk_radius(s), head_radius(c));
    } else {
      const double e = sigma - head_len - arc_len;  // into the tail cap
      c = tail_end + e * tail_dir;
      r = std::sqrt(std::max(0.0, tail_r * tail_r - e * e));
    }
    out.c.push_back(c);
    out.rn.push_back(r);
    out.rb.push_back(r);
  }
  // Fill the necks (head-thorax, thorax-abdomen): r >= min(largest r before, largest r after). The
  // O-grid's offset surfaces fold where the radius falls steeply towards the middle of the body, and a
  // 33-point grid cannot resolve a neck anyway. Then smooth over 0.02 L_w.
  const std::size_t N = out.rn.size();
  std::vector<double> before(N), after(N);
  for (std::size_t i = 0; i < N; ++i) before[i] = std::max(out.rn[i], i ? before[i - 1] : 0.0);
  for (std::size_t i = N; i-- > 0;) after[i] = std::max(out.rn[i], i + 1 < N ? after[i + 1] : 0.0);
  std::vector<double> filled(N);
  for (std::size_t i = 0; i < N; ++i) filled[i] = std::max(out.rn[i], std::min(before[i], after[i]));
  const int half = static_cast<int>(0.01 / (total / n));
  for (std::size_t i = 0; i < N; ++i) {
    double sum = 0.0;
    int count = 0;
    for (int m = -half; m <= half; ++m) {
      const long long q = static_cast<long long>(i) + m;
      if (q < 0 || q >= static_cast<long long>(N)) continue;
      sum += filled[static_cast<std::size_t>(q)];
      ++count;
    }
    // Keep the closed ends: the rounded tip and cap stay as they are.
    out.rn[i] = out.rb[i] = (i < static_cast<std::size_t>(half) || i + half >= N) ? filled[i] : sum / count;
  }
  out.rn.front() = out.rb.front() = 0.0;
  out.rn.back() = out.rb.back() = 0.0;
  return out;
}

}  // namespace

double fly_body_length() {
  const Sampled b = maeda_body();
  double L = 0.0;
  for (std::size_t i = 1; i < b.c.size(); ++i) L += (b.c[i] - b.c[i - 1]).norm();
  return L;
}

TubeShape fly_body_shape(double unit, bool ellipsoid) {
  Sampled b = maeda_body();
  if (ellipsoid) {
    // Same centreline length and largest radius, straight along the arc's chord direction, centred
    // on the Maeda centreline's midpoint.
    const double L = fly_body_length(), R = *std::max_element(b.rn.begin(), b.rn.end());
    const Vec3 mid = b.c[b.c.size() / 2], dir = (b.c.front() - b.c.back()).normalized();
    for (std::size_t i = 0; i < b.c.size(); ++i) {
      const double u = 1.0 - 2.0 * static_cast<double>(i) / (b.c.size() - 1);  // 1 at the head, -1 at the tail
      b.c[i] = mid + 0.5 * L * u * dir;
      b.rn[i] = b.rb[i] = R * std::sqrt(std::max(0.0, 1.0 - u * u));
    }
  }
  for (auto& c : b.c) c *= unit;
  for (auto& r : b.rn) r *= unit;
  for (auto& r : b.rb) r *= unit;
  return [b](double s) {
    TubeSection q = b.at(s);
    // Sections in the plane normal to the centreline: n in the symmetry plane x'z', b = y'.
    q.b = Vec3::UnitY();
    q.n = q.b.cross(q.t).normalized();
    return q;
  };
}

TubeShape fly_wing_shape(double unit, double thickness) {
  // Chord of the planform at each span station: the outline's crossings of y_w = const.
  const kinematics::MaedaPlanform p;
  const kinematics::PlanformSections sections(p);
  constexpr int stations = 2000;
  const double y_lo = sections.y_min(), y_hi = sections.y_max();
  Sampled s;
  for (int m = 0; m <= stations; ++m) {
    // Stations clustered towards root and tip like the grid's own nodes.
    const double u = 0.5 * (1.0 - std::cos(kPi * m / stations));
    const double y = y_lo + (y_hi - y_lo) * u;
    const auto e = sections.at(y);
    // The extreme stations touch the outline at a point.
    const double x_min = e.hit ? e.x_min : p.xc(), x_max = e.hit ? e.x_max : p.xc();
    const double chord = x_max - x_min;
    const double half_t = 0.5 * std::min(thickness, chord);
    s.c.emplace_back(0.5 * (x_min + x_max) * unit, y * unit, 0.0);
    s.rn.push_back(0.5 * chord * unit);
    s.rb.push_back(half_t * unit);
  }
  s.rn.front() = s.rb.front() = s.rn.back() = s.rb.back() = 0.0;
  // The stations are not uniform in s: map the tube parameter through the same cosine law.
  return [s](double t) {
    const double u = std::acos(std::clamp(1.0 - 2.0 * t, -1.0, 1.0)) / kPi;  // inverse of the station law
    TubeSection q = s.at(u);
    q.t = Vec3::UnitY();  // along the span
    q.n = Vec3::UnitX();  // chord, leading edge +x
    q.b = Vec3::UnitZ();  // wing normal
    return q;
  };
}

}  // namespace freeflight::grid

#include "freeflight/grid/locate.hpp"

#include <algorithm>
#include <cmath>

namespace freeflight::grid {

std::array<double, 8> CellPoint::weights() const {
  const double u = uvw.x(), v = uvw.y(), w = uvw.z();
  return {(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), (1 - u) * v * (1 - w), u * v * (1 - w),
          (1 - u) * (1 - v) * w,       u * (1 - v) * w,       (1 - u) * v * w,       u * v * w};
}

std::optional<Vec3> local_coordinates(const std::array<Vec3, 8>& c, const Vec3& x) {
  Vec3 u(0.5, 0.5, 0.5);
  for (int it = 0; it < 50; ++it) {
    const auto w = CellPoint{{0, 0, 0}, u}.weights();
    Vec3 X = Vec3::Zero();
    Mat3 J = Mat3::Zero();
    for (int m = 0; m < 8; ++m) {
      X += w[m] * c[m];
      const double a = (m & 1) ? u.x() : 1 - u.x(), bb = ((m >> 1) & 1) ? u.y() : 1 - u.y(),
                   cc = ((m >> 2) & 1) ? u.z() : 1 - u.z();
      const double sa = (m & 1) ? 1 : -1, sb = ((m >> 1) & 1) ? 1 : -1, sc = ((m >> 2) & 1) ? 1 : -1;
      J.col(0) += sa * bb * cc * c[m];
      J.col(1) += a * sb * cc * c[m];
      J.col(2) += a * bb * sc * c[m];
    }
    if (std::abs(J.determinant()) < 1e-300) return std::nullopt;
    const Vec3 step = J.partialPivLu().solve(X - x);
    u -= step;
    if (!u.allFinite() || u.cwiseAbs().maxCoeff() > 1e6) return std::nullopt;
    if (step.norm() < 1e-14) return u;
  }
  // Not settled to 1e-14 in 50 steps: accept a small final residual (curved cells near round-off).
  const auto w = CellPoint{{0, 0, 0}, u}.weights();
  Vec3 X = Vec3::Zero();
  for (int m = 0; m < 8; ++m) X += w[m] * c[m];
  Vec3 lo = c[0], hi = c[0];
  for (const auto& p : c) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if ((X - x).norm() > 1e-10 * (hi - lo).norm()) return std::nullopt;
  return u;
}

std::optional<CellPoint> locate(const Block& b, const Vec3& x, const std::array<int, 3>& extra) {
  const Dims n = b.dims();
  constexpr double kTol = 1e-9;
  for (int k = 0; k + 1 < n.nk + extra[2]; ++k)
    for (int j = 0; j + 1 < n.nj + extra[1]; ++j)
      for (int i = 0; i + 1 < n.ni + extra[0]; ++i) {
        std::array<Vec3, 8> c;
        Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
        for (int m = 0; m < 8; ++m) {
          c[m] = b.point(i + (m & 1), j + ((m >> 1) & 1), k + ((m >> 2) & 1));
          lo = lo.cwiseMin(c[m]);
          hi = hi.cwiseMax(c[m]);
        }
        const Vec3 pad = 1e-9 * (hi - lo).cwiseMax(Vec3::Constant(1e-300));
        if ((x.array() < (lo - pad).array()).any() || (x.array() > (hi + pad).array()).any()) continue;
        const auto local = local_coordinates(c, x);
        if (!local) continue;
        const Vec3 u = *local;
        if ((u.array() >= -kTol).all() && (u.array() <= 1 + kTol).all()) {
          return CellPoint{{i, j, k}, u.cwiseMax(Vec3::Zero()).cwiseMin(Vec3::Ones())};
        }
      }
  return std::nullopt;
}

}  // namespace freeflight::grid

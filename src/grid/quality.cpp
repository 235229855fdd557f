#include "freeflight/grid/quality.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "freeflight/core/error.hpp"

namespace freeflight::grid {

Quality assess(const Block& b, bool kmin_wall, double reynolds) {
  Quality q;
  q.min_volume = std::numeric_limits<double>::infinity();
  const Dims n = b.dims();
  auto edge = [&](int d, int i, int j, int k) -> Vec3 {
    // One-sided at the block's faces so that only real points are used.
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    const int ext[3] = {n.ni, n.nj, n.nk};
    const int c = d == 0 ? i : (d == 1 ? j : k);
    if (c + 1 < ext[d]) {
      hi[d] += 1;
    } else {
      lo[d] -= 1;
    }
    return b.point(hi[0], hi[1], hi[2]) - b.point(lo[0], lo[1], lo[2]);
  };
  for (int k = 0; k < n.nk; ++k)
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) {
        const double v = b.volume(i, j, k);
        if (v < q.min_volume) q.min_volume = v, q.min_at = {i, j, k};
        const Vec3 e[3] = {edge(0, i, j, k), edge(1, i, j, k), edge(2, i, j, k)};
        const double l[3] = {e[0].norm(), e[1].norm(), e[2].norm()};
        const double lmin = std::min({l[0], l[1], l[2]}), lmax = std::max({l[0], l[1], l[2]});
        if (lmin > 0) q.max_aspect = std::max(q.max_aspect, lmax / lmin);
        for (int a = 0; a < 3; ++a)
          for (int c = a + 1; c < 3; ++c) {
            if (l[a] == 0 || l[c] == 0) continue;
            const double cosine = std::clamp(e[a].dot(e[c]) / (l[a] * l[c]), -1.0, 1.0);
            q.max_skew_deg = std::max(q.max_skew_deg, std::abs(90.0 - std::acos(cosine) * 180.0 / std::numbers::pi));
          }
      }
  if (kmin_wall && n.nk > 1) {
    double worst = 0.0;
    for (int j = 0; j < n.nj; ++j)
      for (int i = 0; i < n.ni; ++i) worst = std::max(worst, (b.point(i, j, 1) - b.point(i, j, 0)).norm());
    q.wall_spacing = worst;
    if (reynolds > 0) q.y_plus = worst * reynolds * std::sqrt(0.5 * 1.328 / std::sqrt(reynolds));
  }
  return q;
}

std::string describe(const Block& b, const Quality& q) {
  std::string s = fmt::format("block '{}' {}x{}x{}: min 1/J = {:.4g} at ({}, {}, {}), max aspect ratio {:.4g}, "
                              "max skewness {:.2f} deg",
                              b.name(), b.dims().ni, b.dims().nj, b.dims().nk, q.min_volume, q.min_at[0] + 1,
                              q.min_at[1] + 1, q.min_at[2] + 1, q.max_aspect, q.max_skew_deg);
  if (q.wall_spacing) s += fmt::format(", wall spacing {:.4g} L_ref", *q.wall_spacing);
  if (q.y_plus) s += fmt::format(" (y+ ~ {:.3g}, laminar flat-plate estimate)", *q.y_plus);
  return s;
}

void require_positive_volumes(const Block& b, const Quality& q) {
  if (!(q.min_volume > 0)) {
    throw core::InputError(fmt::format(
        "grid block '{}': non-positive Jacobian (cell volume 1/J = {:.4g}) at point (i, j, k) = ({}, {}, {}) "
        "(1-based): the block is folded or left-handed there",
        b.name(), q.min_volume, q.min_at[0] + 1, q.min_at[1] + 1, q.min_at[2] + 1));
  }
}

}  // namespace freeflight::grid

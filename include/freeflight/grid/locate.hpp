// Finding the cell of a block that contains a point, and its trilinear weights (method.md A.8):
// used by line and point probes now, by overset donor search later.
#pragma once

#include <array>
#include <optional>

#include "freeflight/grid/block.hpp"

namespace freeflight::grid {

/// A donor cell (its lowest corner, real indices) and the local coordinates (u, v, w) in [0, 1]^3.
struct CellPoint {
  std::array<int, 3> cell{0, 0, 0};
  Vec3 uvw = Vec3::Zero();
  /// Weights of the 8 corners, in the order (i, j, k), (i+1, j, k), (i, j+1, k), (i+1, j+1, k), then k+1.
  std::array<double, 8> weights() const;
};

/// The local coordinates (u, v, w) of `x` in the trilinear hexahedron `corners` (ordered as
/// CellPoint::weights), by Newton's method from the centre (method.md A.8); nothing when the Jacobian
/// is singular or Newton does not settle. The result may lie outside [0, 1]^3: the caller decides.
std::optional<Vec3> local_coordinates(const std::array<Vec3, 8>& corners, const Vec3& x);

/// The cell of the real points of `b` that contains `x` (tolerance 1e-9 in local coordinates),
/// searching every cell whose bounding box holds x and inverting the trilinear map by Newton's method.
/// `extra` widens the search by that many cells past the last real point along i, j, k (into the
/// ghost layers, for a block that is part of a decomposed one).
std::optional<CellPoint> locate(const Block& b, const Vec3& x, const std::array<int, 3>& extra = {0, 0, 0});

}  // namespace freeflight::grid

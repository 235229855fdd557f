// Grid quality at start-up: Jacobian sign, aspect ratio, skewness, wall spacing in wall units.
#pragma once

#include <optional>
#include <string>

#include "freeflight/grid/block.hpp"

namespace freeflight::grid {

/// Quality figures of one block over its real points.
struct Quality {
  double min_volume = 0.0;            ///< smallest 1/J
  std::array<int, 3> min_at{0, 0, 0};  ///< where
  double max_aspect = 0.0;            ///< largest ratio of the longest to the shortest grid-line spacing at a point
  double max_skew_deg = 0.0;          ///< largest departure from 90 deg between two grid lines at a point
  std::optional<double> wall_spacing;  ///< largest first spacing off the k = 1 wall (L_ref), when it is a wall
  std::optional<double> y_plus;        ///< the same in wall units (estimate below)
};

/// Measures a block (metrics computed). `kmin_wall`: the k = 1 face is a wall; `reynolds` > 0 gives the
/// wall-unit estimate y+ = dn Re sqrt(Cf/2) with the laminar flat-plate Cf = 1.328 / sqrt(Re).
Quality assess(const Block& b, bool kmin_wall, double reynolds);

/// One line of the quality report.
std::string describe(const Block& b, const Quality& q);

/// Throws core::InputError naming the block and the index when a volume is not positive.
void require_positive_volumes(const Block& b, const Quality& q);

}  // namespace freeflight::grid

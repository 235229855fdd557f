// From the case's grid section to placed blocks with metrics and a quality report.
#pragma once

#include <string>
#include <vector>

#include "freeflight/config/case_config.hpp"
#include "freeflight/config/derived.hpp"
#include "freeflight/grid/block.hpp"
#include "freeflight/grid/quality.hpp"

namespace freeflight::app {

/// The blocks of the case at the start time: generated (or read from Plot3D, paths relative to
/// `case_dir`), body and wing blocks placed by the flier's initial pose, metrics computed. Lengths in
/// reference lengths. Throws core::InputError for a grid that cannot be made.
std::vector<grid::Block> build_grids(const config::CaseConfig& c, const config::Derived& d, const std::string& case_dir);

/// Quality of each block (walls from the boundary conditions); throws core::InputError, naming the
/// block and index, for a non-positive Jacobian.
std::vector<grid::Quality> check_grids(const config::CaseConfig& c, const config::Derived& d,
                                       const std::vector<grid::Block>& blocks);

/// Reflects a block in its y = 0 plane and reverses i, so that it stays right-handed (left wing).
void mirror_y(grid::Block& b);

/// Applies x -> R x + p to every point (ghosts included).
void transform(grid::Block& b, const core::Mat3& R, const core::Vec3& p);

}  // namespace freeflight::app

// Multi-block, whole Plot3D grid files (no iblank), ASCII or binary (C stream, little-endian:
// int32 block count, int32 ni nj nk per block, then float64 x, y, z of each block, i fastest).
// ParaView reads the binary flavour with "Binary file" on and "Byte count" off, "Multi grid" on.
#pragma once

#include <string>
#include <vector>

#include "freeflight/grid/block.hpp"

namespace freeflight::grid {

/// Writes the real points of `blocks`; throws core::IoError when the file cannot be written.
void write_plot3d(const std::string& path, const std::vector<Block>& blocks, bool binary);

/// Reads every block, with `ghosts` ghost layers filled (seams detected as periodic); throws
/// core::InputError for a missing, truncated or inconsistent file, naming the problem.
std::vector<Block> read_plot3d(const std::string& path, bool binary, int ghosts);

}  // namespace freeflight::grid

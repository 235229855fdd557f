// The assembled grid for ParaView: one HDF5 file with every block's coordinates and metrics, and an
// XDMF file that describes it (open the .xmf in ParaView).
#pragma once

#include <string>
#include <vector>

#include "freeflight/grid/block.hpp"

namespace freeflight::io {

/// Writes `dir`/`stem`.h5 (groups /BLOCK with x, y, z, volume = 1/J and the metric vectors, arrays
/// [nk][nj][ni], real points only) and `dir`/`stem`.xmf; each through a temporary name and a rename.
/// Throws core::IoError when a file cannot be written.
void write_grid_files(const std::string& dir, const std::string& stem, const std::vector<grid::Block>& blocks);

}  // namespace freeflight::io

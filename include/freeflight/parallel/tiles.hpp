// Tiles: the boxes an overset grid system is solved in. Each block is cut into tiles by a rule that
// does not depend on the number of ranks (a block's real points over `tile_points`), the tiles are
// placed on the ranks for balance, and tiles fill each other's ghost layers wherever they live. So the
// same case gives the same answer, bit for bit, on any number of ranks: only where a tile is solved
// changes, never what it computes (docs/parallel.md).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace freeflight::parallel {

/// One tile: real points begin..end-1 of block `block`, solved by `rank`; the tiles across its faces
/// (imin, imax, jmin, jmax, kmin, kmax; -1: the block's own face).
struct Tile {
  int block = 0;
  std::array<int, 3> begin{0, 0, 0}, end{0, 0, 0};
  std::array<int, 6> neighbour{-1, -1, -1, -1, -1, -1};
  int rank = 0;
  double work = 0.0;  ///< what placement balances (points times sweeps per sub-iteration)
  std::array<int, 3> cell{0, 0, 0};  ///< its place in its block's lattice of tiles
  bool checkerboard = false;         ///< placed on 2 ranks by the parity of `cell` (TileRequest)
  std::array<int, 3> size() const { return {end[0] - begin[0], end[1] - begin[1], end[2] - begin[2]}; }
  std::size_t points() const {
    const auto n = size();
    return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  }
  bool holds(const std::array<int, 3>& p) const {
    for (int a = 0; a < 3; ++a)
      if (p[a] < begin[a] || p[a] >= end[a]) return false;
    return true;
  }
};

/// What the tiling needs to know of a block.
struct TileRequest {
  std::array<int, 3> points{1, 1, 1};
  std::array<bool, 3> splittable{false, false, false};  ///< directions it may be cut along
  double work_per_point = 1.0;
  /// On 2 ranks its tiles go to the ranks like the squares of a checkerboard, so that any cluster of
  /// neighbouring tiles (the background's tiles round the other blocks, which alone take every
  /// sub-iteration under flow.far_tiles_every) is shared evenly; the other blocks' tiles are placed by work.
  bool checkerboard = false;
};

/// Cuts every block into ceil(points / tile_points) tiles or fewer (along its splittable directions, the
/// cut that leaves the least halo surface, every tile at least `min_points` wide), in block order, tiles
/// of a block with i fastest. No rank placement yet (rank 0).
std::vector<Tile> cut_into_tiles(const std::vector<TileRequest>& blocks, long long tile_points, int min_points);

/// Places tiles on `ranks` ranks: largest work first onto the least loaded rank (ties: lowest rank); on 2
/// ranks the checkerboard tiles by the parity of their lattice cell, the others by work among themselves.
void place_tiles(std::vector<Tile>& tiles, int ranks);

/// Fills the ghost layers of tiles next to other tiles of the same block, on this rank or another.
/// Arrays are laid out like a grid::Block of the tile's points with `ghosts` layers (i fastest).
class TileHalo {
 public:
  TileHalo(std::vector<Tile> tiles, int ghosts);
  /// arrays[t]: the arrays of tile t if this rank holds it (every local tile the same number of
  /// arrays), else empty. Direction by direction, so edges and corners are filled; collective.
  void exchange(const std::vector<std::vector<std::vector<double>*>>& arrays) const;
  const std::vector<Tile>& tiles() const { return m_tiles; }

 private:
  std::vector<Tile> m_tiles;
  int m_g;
  mutable std::vector<std::vector<double>> m_buffers;  ///< send and receive buffers, kept between exchanges
};

/// Point-to-point exchange of buffers: send[r] goes to rank r, recv[r] (sized by the caller, zero for
/// none) is filled from rank r; this rank's own buffer is copied. Collective over the ranks that send.
void exchange_buffers(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& recv);

/// The message of the lowest rank whose `mine` is not empty, on every rank ("" when none): lets every
/// rank stop with the same error when only one saw it. Collective.
std::string first_message(const std::string& mine);

}  // namespace freeflight::parallel

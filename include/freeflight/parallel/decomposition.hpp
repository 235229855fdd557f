// Cartesian decomposition of a structured block over the ranks, halo exchange of ghost layers, and
// reductions: the only code besides environment.cpp that calls MPI.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace freeflight::parallel {

/// This rank's part of a block of `global` points.
struct Decomposition {
  std::array<int, 3> dims{1, 1, 1};         ///< ranks along i, j, k
  std::array<int, 3> coords{0, 0, 0};       ///< this rank's position in the rank grid
  std::array<int, 3> begin{0, 0, 0};        ///< first owned global point along i, j, k
  std::array<int, 3> end{0, 0, 0};          ///< one past the last
  std::array<int, 6> neighbour{-1, -1, -1, -1, -1, -1};  ///< rank across imin, imax, ..., kmax (-1: none)
};

/// Splits `global` points over all ranks (MPI_Dims_create, only along `splittable` directions), each
/// part at least `min_points` wide. Throws core::InputError when the rank count cannot be fitted.
Decomposition decompose(const std::array<int, 3>& global, const std::array<bool, 3>& splittable, int min_points);

/// Exchanges `ghosts` layers of arrays laid out like a grid::Block of `local` real points (extended by
/// `ghosts` on every side, i fastest), direction by direction so that edges and corners are filled.
class Halo {
 public:
  Halo(const Decomposition& d, const std::array<int, 3>& local, int ghosts);
  /// Fills the ghost layers next to neighbouring ranks from them (non-blocking sends and receives).
  void exchange(const std::vector<std::vector<double>*>& arrays) const;

 private:
  Decomposition m_d;
  std::array<int, 3> m_n;
  int m_g;
};

/// What one part of a decomposed block needs from the others, as plain functions (the flow solver's
/// Coupling takes them as they are): ghost-layer exchange of block arrays, in-place sums and maxima.
struct PartExchange {
  std::function<void(const std::vector<std::vector<double>*>&)> exchange;
  std::function<void(double*, int)> sum, max;
};

/// The exchange of this rank's part (the halo is kept alive by the functions).
PartExchange part_exchange(std::shared_ptr<const Halo> halo);

/// Sums and maxima over all ranks, in place.
void sum_all(double* values, int count);
void max_all(double* values, int count);

}  // namespace freeflight::parallel

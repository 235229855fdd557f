#include "freeflight/parallel/tiles.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "freeflight/parallel/environment.hpp"

namespace freeflight::parallel {
namespace {

/// The cut of a block into counts[0] x counts[1] x counts[2] tiles with `target` tiles or fewer that
/// leaves the least halo surface.
std::array<int, 3> tile_counts(const TileRequest& b, long long target, int min_points) {
  std::array<int, 3> best{1, 1, 1};
  for (long long n = std::max(1LL, target); n > 1; --n) {
    double best_surface = std::numeric_limits<double>::infinity();
    for (int a = 1; a <= n; ++a)
      for (int c = 1; a * c <= n; ++c) {
        if (n % (static_cast<long long>(a) * c) != 0) continue;
        const std::array<int, 3> k{a, c, static_cast<int>(n / (static_cast<long long>(a) * c))};
        bool ok = true;
        double surface = 0.0;
        for (int d = 0; d < 3; ++d) {
          if (k[d] > 1 && (!b.splittable[d] || b.points[d] / k[d] < min_points)) ok = false;
          surface += double(k[d] - 1) * b.points[(d + 1) % 3] * b.points[(d + 2) % 3];
        }
        if (ok && surface < best_surface) best_surface = surface, best = k;
      }
    if (best_surface < std::numeric_limits<double>::infinity()) return best;
  }
  return best;
}

}  // namespace

std::vector<Tile> cut_into_tiles(const std::vector<TileRequest>& blocks, long long tile_points, int min_points) {
  std::vector<Tile> tiles;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const TileRequest& r = blocks[b];
    const long long points = static_cast<long long>(r.points[0]) * r.points[1] * r.points[2];
    const long long target = tile_points > 0 ? (points + tile_points - 1) / tile_points : 1;
    const std::array<int, 3> k = tile_counts(r, target, min_points);
    const int first = static_cast<int>(tiles.size());
    for (int ck = 0; ck < k[2]; ++ck)
      for (int cj = 0; cj < k[1]; ++cj)
        for (int ci = 0; ci < k[0]; ++ci) {
          Tile t;
          t.block = static_cast<int>(b);
          const std::array<int, 3> c{ci, cj, ck};
          for (int d = 0; d < 3; ++d) {
            const int base = r.points[d] / k[d], extra = r.points[d] % k[d];
            t.begin[d] = c[d] * base + std::min(c[d], extra);
            t.end[d] = t.begin[d] + base + (c[d] < extra ? 1 : 0);
            auto index = [&](std::array<int, 3> e) { return first + e[0] + k[0] * (e[1] + k[1] * e[2]); };
            if (c[d] > 0) {
              auto e = c;
              --e[d];
              t.neighbour[2 * d] = index(e);
            }
            if (c[d] + 1 < k[d]) {
              auto e = c;
              ++e[d];
              t.neighbour[2 * d + 1] = index(e);
            }
          }
          t.work = double(t.points()) * r.work_per_point;
          t.cell = c;
          t.checkerboard = r.checkerboard;
          tiles.push_back(t);
        }
  }
  return tiles;
}

void place_tiles(std::vector<Tile>& tiles, int ranks) {
  const bool board = ranks == 2;
  std::vector<std::size_t> order;
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    if (board && tiles[t].checkerboard) {
      tiles[t].rank = (tiles[t].cell[0] + tiles[t].cell[1] + tiles[t].cell[2]) % 2;
    } else {
      order.push_back(t);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return tiles[a].work > tiles[b].work; });
  std::vector<double> load(static_cast<std::size_t>(std::max(ranks, 1)), 0.0);
  for (std::size_t t : order) {
    const auto r = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    tiles[t].rank = static_cast<int>(r);
    load[r] += tiles[t].work;
  }
}

TileHalo::TileHalo(std::vector<Tile> tiles, int ghosts) : m_tiles(std::move(tiles)), m_g(ghosts) {}

namespace {

/// The g layers from `first` along d of a tile of n points with g ghost layers (every point across d,
/// ghosts too) as runs of contiguous doubles: `count` runs of `length`, run r starting at offset(r).
/// Two tiles that are neighbours along d have the same runs across d, so they pair one to one.
struct Slab {
  std::size_t count = 0, length = 0;
  std::array<std::size_t, 3> ext{};
  int d = 0, first = 0, g = 0;
  Slab(const std::array<int, 3>& n, int ghosts, int dir, int layer) : d(dir), first(layer), g(ghosts) {
    for (int a = 0; a < 3; ++a) ext[a] = static_cast<std::size_t>(n[a] + 2 * g);
    const auto ug = static_cast<std::size_t>(g);
    if (d == 0) count = ext[1] * ext[2], length = ug;
    if (d == 1) count = ext[2], length = ug * ext[0];
    if (d == 2) count = 1, length = ug * ext[0] * ext[1];
  }
  std::size_t offset(std::size_t r) const {
    const auto f = static_cast<std::size_t>(first + g);
    if (d == 0) return r * ext[0] + f;                 // row (j, k) = r, i from `first`
    if (d == 1) return (r * ext[1] + f) * ext[0];       // plane k = r, rows j from `first`
    return f * ext[0] * ext[1];                         // planes k from `first`
  }
  std::size_t size() const { return count * length; }
};

void pack(const Slab& s, const std::vector<double>& a, double* out) {
  for (std::size_t r = 0; r < s.count; ++r) std::copy_n(a.data() + s.offset(r), s.length, out + r * s.length);
}

void unpack(const Slab& s, const double* in, std::vector<double>& a) {
  for (std::size_t r = 0; r < s.count; ++r) std::copy_n(in + r * s.length, s.length, a.data() + s.offset(r));
}

}  // namespace

void TileHalo::exchange(const std::vector<std::vector<std::vector<double>*>>& arrays) const {
  const int g = m_g, me = world_rank();
  std::size_t slot = 0;  // the buffers are kept from call to call: the same sizes every time
  auto buffer = [&](std::size_t size) -> std::vector<double>& {
    if (slot == m_buffers.size()) m_buffers.emplace_back();
    std::vector<double>& b = m_buffers[slot++];
    b.resize(size);
    return b;
  };
  for (int d = 0; d < 3; ++d) {
    std::vector<std::pair<double*, int>> recvs;  // buffer and tile of each receive (buffers' data stay put)
    std::vector<int> recv_face;
    std::vector<MPI_Request> req;
    for (std::size_t t = 0; t < m_tiles.size(); ++t) {
      const Tile& tile = m_tiles[t];
      if (tile.rank != me) continue;
      const auto nt = static_cast<std::size_t>(arrays[t].size());
      for (int side = 0; side < 2; ++side) {
        const int u = tile.neighbour[2 * d + side];
        if (u < 0) continue;
        const Tile& other = m_tiles[static_cast<std::size_t>(u)];
        const Slab from(tile.size(), g, d, side == 0 ? 0 : tile.size()[d] - g);
        if (other.rank == me) {  // straight into its ghost layers on that face
          const Slab into(other.size(), g, d, side == 0 ? other.size()[d] : -g);
          for (std::size_t v = 0; v < nt; ++v) {
            const double* src = arrays[t][v]->data();
            double* dst = arrays[static_cast<std::size_t>(u)][v]->data();
            for (std::size_t r = 0; r < from.count; ++r) std::copy_n(src + from.offset(r), from.length, dst + into.offset(r));
          }
          continue;
        }
        std::vector<double>& out = buffer(nt * from.size());
        for (std::size_t v = 0; v < nt; ++v) pack(from, *arrays[t][v], out.data() + v * from.size());
        req.emplace_back();
        MPI_Isend(out.data(), static_cast<int>(out.size()), MPI_DOUBLE, other.rank, 1000 + 6 * u + 2 * d + (1 - side),
                  MPI_COMM_WORLD, &req.back());
        // And what comes back across the same face.
        const Slab ghosts(tile.size(), g, d, side == 0 ? -g : tile.size()[d]);
        std::vector<double>& in = buffer(nt * ghosts.size());
        recvs.emplace_back(in.data(), static_cast<int>(t));
        recv_face.push_back(2 * d + side);
        req.emplace_back();
        MPI_Irecv(in.data(), static_cast<int>(in.size()), MPI_DOUBLE, other.rank, 1000 + 6 * static_cast<int>(t) + 2 * d + side,
                  MPI_COMM_WORLD, &req.back());
      }
    }
    if (!req.empty()) MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    for (std::size_t m = 0; m < recvs.size(); ++m) {
      const auto t = static_cast<std::size_t>(recvs[m].second);
      const Tile& tile = m_tiles[t];
      const Slab ghosts(tile.size(), g, d, recv_face[m] % 2 == 0 ? -g : tile.size()[d]);
      for (std::size_t v = 0; v < arrays[t].size(); ++v) unpack(ghosts, recvs[m].first + v * ghosts.size(), *arrays[t][v]);
    }
  }
}

void exchange_buffers(const std::vector<std::vector<double>>& send, std::vector<std::vector<double>>& recv) {
  const int me = world_rank(), size = world_size();
  std::vector<MPI_Request> req;
  for (int r = 0; r < size; ++r) {
    const auto ur = static_cast<std::size_t>(r);
    if (r == me) {
      recv[ur] = send[ur];
      continue;
    }
    if (!recv[ur].empty()) {
      req.emplace_back();
      MPI_Irecv(recv[ur].data(), static_cast<int>(recv[ur].size()), MPI_DOUBLE, r, 77, MPI_COMM_WORLD, &req.back());
    }
    if (!send[ur].empty()) {
      req.emplace_back();
      MPI_Isend(send[ur].data(), static_cast<int>(send[ur].size()), MPI_DOUBLE, r, 77, MPI_COMM_WORLD, &req.back());
    }
  }
  if (!req.empty()) MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
}

std::string first_message(const std::string& mine) {
  const int size = world_size();
  if (size == 1) return mine;
  int root = mine.empty() ? size : world_rank();
  MPI_Allreduce(MPI_IN_PLACE, &root, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (root == size) return "";
  unsigned long long n = mine.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, MPI_COMM_WORLD);
  std::string out = world_rank() == root ? mine : std::string(n, '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
  return out;
}

}  // namespace freeflight::parallel

#include "freeflight/parallel/decomposition.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>

#include "freeflight/core/error.hpp"
#include "freeflight/parallel/environment.hpp"

namespace freeflight::parallel {

Decomposition decompose(const std::array<int, 3>& global, const std::array<bool, 3>& splittable, int min_points) {
  Decomposition d;
  const int size = world_size(), rank = world_rank();
  int dims[3] = {splittable[0] ? 0 : 1, splittable[1] ? 0 : 1, splittable[2] ? 0 : 1};
  if (size > 1 && !splittable[0] && !splittable[1] && !splittable[2]) {
    throw core::InputError(fmt::format("the block of {} x {} x {} points is periodic in every direction, and this "
                                       "version splits blocks over ranks only along non-periodic directions: run it on "
                                       "one rank",
                                       global[0], global[1], global[2]));
  }
  if (size > 1) MPI_Dims_create(size, 3, dims);
  for (int a = 0; a < 3; ++a) {
    if (dims[a] > 1 && global[a] / dims[a] < min_points) {
      throw core::InputError(fmt::format("{} ranks do not fit the block of {} x {} x {} points: {} parts along axis {} "
                                         "would be narrower than {} points; use fewer ranks",
                                         size, global[0], global[1], global[2], dims[a], a, min_points));
    }
    d.dims[a] = dims[a];
  }
  // The MPI Cartesian topology of the rank grid (not periodic, ranks not reordered, so the halo
  // messages keep using world ranks). MPI orders coordinates with the last fastest: the topology's
  // axes are (k, j, i), which makes i the fastest-varying rank direction.
  if (size > 1) {
    int cart_dims[3] = {dims[2], dims[1], dims[0]}, periods[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    MPI_Comm cart = MPI_COMM_NULL;
    MPI_Cart_create(MPI_COMM_WORLD, 3, cart_dims, periods, 0, &cart);
    MPI_Cart_coords(cart, rank, 3, c);
    d.coords = {c[2], c[1], c[0]};
    for (int a = 0; a < 3; ++a) {
      int lo = MPI_PROC_NULL, hi = MPI_PROC_NULL;
      MPI_Cart_shift(cart, 2 - a, 1, &lo, &hi);
      d.neighbour[2 * a] = lo == MPI_PROC_NULL ? -1 : lo;
      d.neighbour[2 * a + 1] = hi == MPI_PROC_NULL ? -1 : hi;
    }
    MPI_Comm_free(&cart);
  }
  for (int a = 0; a < 3; ++a) {
    const int base = global[a] / dims[a], extra = global[a] % dims[a], c = d.coords[a];
    d.begin[a] = c * base + std::min(c, extra);
    d.end[a] = d.begin[a] + base + (c < extra ? 1 : 0);
  }
  return d;
}

Halo::Halo(const Decomposition& d, const std::array<int, 3>& local, int ghosts) : m_d(d), m_n(local), m_g(ghosts) {}

void Halo::exchange(const std::vector<std::vector<double>*>& arrays) const {
  const int g = m_g, ext[3] = {m_n[0] + 2 * g, m_n[1] + 2 * g, m_n[2] + 2 * g};
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k + g) * ext[1] + static_cast<std::size_t>(j + g)) * ext[0] +
           static_cast<std::size_t>(i + g);
  };
  for (int d = 0; d < 3; ++d) {
    if (m_d.neighbour[2 * d] < 0 && m_d.neighbour[2 * d + 1] < 0) continue;
    // Layers along d: send the g real layers next to each side, receive into the g ghost layers.
    auto for_layers = [&](int first, int count, auto&& visit) {
      int lo[3] = {-g, -g, -g}, hi[3] = {m_n[0] + g, m_n[1] + g, m_n[2] + g};
      lo[d] = first;
      hi[d] = first + count;
      for (auto* a : arrays)
        for (int k = lo[2]; k < hi[2]; ++k)
          for (int j = lo[1]; j < hi[1]; ++j)
            for (int i = lo[0]; i < hi[0]; ++i) visit((*a)[index(i, j, k)]);
    };
    std::vector<double> send_lo, send_hi, recv_lo, recv_hi;
    std::vector<MPI_Request> req;
    const int n = m_n[d];
    auto count_of = [&] {
      std::size_t c = arrays.size() * static_cast<std::size_t>(g);
      for (int e = 0; e < 3; ++e)
        if (e != d) c *= static_cast<std::size_t>(ext[e]);
      return c;
    };
    const std::size_t count = count_of();
    if (m_d.neighbour[2 * d] >= 0) {
      recv_lo.resize(count);
      send_lo.reserve(count);
      for_layers(0, g, [&](double v) { send_lo.push_back(v); });
      req.emplace_back();
      MPI_Irecv(recv_lo.data(), static_cast<int>(count), MPI_DOUBLE, m_d.neighbour[2 * d], 100 + 2 * d, MPI_COMM_WORLD,
                &req.back());
      req.emplace_back();
      MPI_Isend(send_lo.data(), static_cast<int>(count), MPI_DOUBLE, m_d.neighbour[2 * d], 100 + 2 * d + 1,
                MPI_COMM_WORLD, &req.back());
    }
    if (m_d.neighbour[2 * d + 1] >= 0) {
      recv_hi.resize(count);
      send_hi.reserve(count);
      for_layers(n - g, g, [&](double v) { send_hi.push_back(v); });
      req.emplace_back();
      MPI_Irecv(recv_hi.data(), static_cast<int>(count), MPI_DOUBLE, m_d.neighbour[2 * d + 1], 100 + 2 * d + 1,
                MPI_COMM_WORLD, &req.back());
      req.emplace_back();
      MPI_Isend(send_hi.data(), static_cast<int>(count), MPI_DOUBLE, m_d.neighbour[2 * d + 1], 100 + 2 * d,
                MPI_COMM_WORLD, &req.back());
    }
    MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
    std::size_t m = 0;
    if (m_d.neighbour[2 * d] >= 0) for_layers(-g, g, [&](double& v) { v = recv_lo[m++]; });
    m = 0;
    if (m_d.neighbour[2 * d + 1] >= 0) for_layers(n, g, [&](double& v) { v = recv_hi[m++]; });
  }
}

void sum_all(double* values, int count) {
  if (world_size() > 1) MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void max_all(double* values, int count) {
  if (world_size() > 1) MPI_Allreduce(MPI_IN_PLACE, values, count, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

PartExchange part_exchange(std::shared_ptr<const Halo> halo) {
  PartExchange e;
  e.exchange = [h = std::move(halo)](const std::vector<std::vector<double>*>& a) { h->exchange(a); };
  e.sum = sum_all;
  e.max = max_all;
  return e;
}

}  // namespace freeflight::parallel

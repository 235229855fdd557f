#include "freeflight/parallel/environment.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace freeflight::parallel {
namespace {
bool mpi_active() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized && !finalized;
}
}  // namespace

Environment::Environment(int& argc, char**& argv) {
  if (!mpi_active()) MPI_Init(&argc, &argv);
}

Environment::~Environment() {
  if (mpi_active()) MPI_Finalize();
}

int world_rank() {
  if (!mpi_active()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int world_size() {
  if (!mpi_active()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

std::string broadcast_from_root(const std::string& text) {
  if (!mpi_active() || world_size() == 1) return text;
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = world_rank() == 0 ? text : std::string(n, '\0');
  // Large texts go in chunks that fit an int count.
  constexpr unsigned long long kChunk = 1ull << 30;
  for (unsigned long long offset = 0; offset < n; offset += kChunk) {
    const int count = static_cast<int>(std::min(kChunk, n - offset));
    MPI_Bcast(out.data() + offset, count, MPI_CHAR, 0, MPI_COMM_WORLD);
  }
  return out;
}

int max_over_ranks(int value) {
  if (!mpi_active() || world_size() == 1) return value;
  int out = value;
  MPI_Allreduce(&value, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

int ranks_on_this_node() {
  if (!mpi_active() || world_size() == 1) return 1;
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, world_rank(), MPI_INFO_NULL, &node);
  int n = 1;
  MPI_Comm_size(node, &n);
  MPI_Comm_free(&node);
  return n;
}

std::vector<char> all_gather(const std::vector<char>& mine) {
  if (!mpi_active() || world_size() == 1) return mine;
  const int n = world_size();
  const long long size = static_cast<long long>(mine.size());
  std::vector<long long> sizes(static_cast<std::size_t>(n));
  MPI_Allgather(&size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
  std::vector<int> counts(static_cast<std::size_t>(n)), offsets(static_cast<std::size_t>(n));
  long long total = 0;
  for (int r = 0; r < n; ++r) {
    if (total + sizes[r] > std::numeric_limits<int>::max())
      throw std::runtime_error("parallel::all_gather: more than 2 GiB gathered at once");
    offsets[r] = static_cast<int>(total), counts[r] = static_cast<int>(sizes[r]);
    total += sizes[r];
  }
  std::vector<char> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(mine.data(), counts[world_rank()], MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  return all;
}

void barrier() {
  if (mpi_active() && world_size() > 1) MPI_Barrier(MPI_COMM_WORLD);
}

void abort_all(int code) {
  if (mpi_active()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace freeflight::parallel

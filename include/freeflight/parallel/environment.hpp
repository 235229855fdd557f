// MPI start-up and the few collective helpers the driver needs; the only module that calls MPI.
#pragma once

#include <string>
#include <vector>

namespace freeflight::parallel {

/// Owns MPI for the life of the program: MPI_Init in the constructor, MPI_Finalize in the destructor.
class Environment {
 public:
  Environment(int& argc, char**& argv);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;
};

/// This process's rank in MPI_COMM_WORLD (0 before MPI is initialised).
int world_rank();
/// Number of ranks in MPI_COMM_WORLD (1 before MPI is initialised).
int world_size();

/// Rank 0's `text` on every rank (others' input is ignored).
std::string broadcast_from_root(const std::string& text);

/// The largest of every rank's `value`: lets all ranks agree on an error code.
int max_over_ranks(int value);

/// The number of ranks on this rank's node (those that share its memory); 1 before MPI is initialised.
int ranks_on_this_node();

/// Every rank's bytes, concatenated in rank order, on every rank (`mine` alone on one rank).
std::vector<char> all_gather(const std::vector<char>& mine);
/// Waits for every rank.
void barrier();

/// Ends every rank at once with `code` (for errors only some ranks see).
[[noreturn]] void abort_all(int code);

}  // namespace freeflight::parallel

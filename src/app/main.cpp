// freeflight: the executable. Every error ends here with a message and the exit code of design.md.
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>

#include "freeflight/app/cli.hpp"
#include "freeflight/app/driver.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/logger.hpp"
#include "freeflight/io/snapshot.hpp"
#include "freeflight/parallel/environment.hpp"

int main(int argc, char** argv) {
  using namespace freeflight;
  app::CliOptions options;
  if (auto code = app::parse_cli(argc, argv, options)) return *code;

  parallel::Environment mpi(argc, argv);
  const int rank = parallel::world_rank();
  int code = 0;
  try {
    core::init_logging(rank, options.log_level, options.quiet);
    code = app::run(options);
  } catch (const core::Error& e) {
    code = static_cast<int>(e.code());
    if (rank == 0 && *e.what() != '\0') {
      core::logger().flush();
      fmt::print(stderr, "freeflight: error: {}\n", e.what());
    }
  } catch (const std::bad_alloc&) {
    // Past the start-up memory check (an estimate): report it as the input it is, not an internal error.
    code = static_cast<int>(core::ExitCode::kBadInput);
    fmt::print(stderr, "freeflight: error: rank {} ran out of memory: the case needs more than this machine has "
                       "(see the memory estimate of --dry-run; use more ranks or coarser grids)\n", rank);
  } catch (const std::exception& e) {
    code = static_cast<int>(core::ExitCode::kInternal);
    fmt::print(stderr, "freeflight: internal error on rank {}: {}\n", rank, e.what());
  } catch (...) {
    code = static_cast<int>(core::ExitCode::kInternal);
    fmt::print(stderr, "freeflight: internal error on rank {}: unknown exception\n", rank);
  }
  if (io::unclosed_files()) {
    // HDF5 holds a file it cannot close (a full disk): MPI_Finalize would crash in HDF5's cleanup.
    core::logger().flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}

// libFuzzer entry: any bytes as a snapshot file (seeded with a valid 6x6x3 Taylor-Green snapshot, so
// the mutations are damaged snapshots): io::verify_snapshot, which --restart runs before reading
// anything, must name a problem or accept the file, never crash or hang; an accepted file's time is
// read back.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "freeflight/io/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/fuzz_snapshot_" + std::to_string(::getpid()) + ".h5";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  const std::string problem = freeflight::io::verify_snapshot(path);
  if (problem.empty()) (void)freeflight::io::snapshot_time(path);
  std::remove(path.c_str());
  return 0;
}

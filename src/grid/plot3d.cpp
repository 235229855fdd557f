#include "freeflight/grid/plot3d.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/core/error.hpp"
#include "freeflight/core/files.hpp"

namespace freeflight::grid {
namespace {

constexpr long long kMaxPoints = 2'000'000'000LL;

/// Marks the directions whose first and last planes coincide (an O-grid's seam stored twice).
void detect_seams(Block& b) {
  const Dims n = b.dims();
  for (int d = 0; d < 3; ++d) {
    const int m = d == 0 ? n.ni : (d == 1 ? n.nj : n.nk);
    if (m < 3) continue;
    double scale = 0.0, gap = 0.0;
    const int a_end = d == 0 ? n.nj : n.ni, b_end = d == 2 ? n.nj : n.nk;
    for (int p = 0; p < a_end; ++p)
      for (int q = 0; q < b_end; ++q) {
        int lo[3], hi[3];
        if (d == 0) lo[0] = 0, hi[0] = m - 1, lo[1] = hi[1] = p, lo[2] = hi[2] = q;
        else if (d == 1) lo[1] = 0, hi[1] = m - 1, lo[0] = hi[0] = p, lo[2] = hi[2] = q;
        else lo[2] = 0, hi[2] = m - 1, lo[0] = hi[0] = p, lo[1] = hi[1] = q;
        const Vec3 x0 = b.point(lo[0], lo[1], lo[2]), x1 = b.point(hi[0], hi[1], hi[2]);
        gap = std::max(gap, (x1 - x0).norm());
        scale = std::max(scale, x0.norm());
      }
    b.periodic()[d] = gap <= 1e-12 * std::max(scale, 1.0);
  }
}

}  // namespace

void write_plot3d(const std::string& path, const std::vector<Block>& blocks, bool binary) {
  std::ostringstream out(binary ? std::ios::binary : std::ios::out);
  if (binary) {
    auto put_i = [&](std::int32_t v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); };
    put_i(static_cast<std::int32_t>(blocks.size()));
    for (const Block& b : blocks) put_i(b.dims().ni), put_i(b.dims().nj), put_i(b.dims().nk);
    for (const Block& b : blocks)
      for (const auto* c : {&b.x(), &b.y(), &b.z()})
        for (int k = 0; k < b.dims().nk; ++k)
          for (int j = 0; j < b.dims().nj; ++j)
            for (int i = 0; i < b.dims().ni; ++i) {
              const double v = (*c)[b.index(i, j, k)];
              out.write(reinterpret_cast<const char*>(&v), sizeof v);
            }
  } else {
    out << blocks.size() << "\n";
    for (const Block& b : blocks) out << b.dims().ni << " " << b.dims().nj << " " << b.dims().nk << "\n";
    for (const Block& b : blocks)
      for (const auto* c : {&b.x(), &b.y(), &b.z()}) {
        int col = 0;
        for (int k = 0; k < b.dims().nk; ++k)
          for (int j = 0; j < b.dims().nj; ++j)
            for (int i = 0; i < b.dims().ni; ++i) {
              out << fmt::format("{:.17g}", (*c)[b.index(i, j, k)]) << (++col % 4 == 0 ? "\n" : " ");
            }
        if (col % 4) out << "\n";
      }
  }
  core::write_file_atomically(path, out.str());
}

std::vector<Block> read_plot3d(const std::string& path, bool binary, int ghosts) {
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in) {
    throw core::InputError(fmt::format("Plot3D file '{}' does not exist or cannot be read", path));
  }
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string data = buf.str();
  std::vector<Dims> dims;
  std::vector<Block> blocks;
  auto make_blocks = [&] {
    for (std::size_t b = 0; b < dims.size(); ++b) blocks.emplace_back(fmt::format("plot3d_{}", b), dims[b], ghosts);
  };
  auto check_count = [&](long long nb) {
    if (nb < 1 || nb > 100000) {
      throw core::InputError(fmt::format("Plot3D file '{}': block count {} is not plausible (wrong format flavour "
                                         "- binary vs ascii - or not a Plot3D grid?)",
                                         path, nb));
    }
  };
  auto check_dims = [&](long long nb, const std::vector<long long>& d) {
    check_count(nb);
    long long total = 0;
    for (std::size_t b = 0; b < static_cast<std::size_t>(nb); ++b) {
      const long long ni = d[3 * b], nj = d[3 * b + 1], nk = d[3 * b + 2];
      if (ni < 2 || nj < 2 || nk < 2 || ni * nj * nk > kMaxPoints) {
        throw core::InputError(fmt::format("Plot3D file '{}': block {} has dimensions {} x {} x {} (each must be >= 2)",
                                           path, b, ni, nj, nk));
      }
      total += ni * nj * nk;
      if (total > kMaxPoints) throw core::InputError(fmt::format("Plot3D file '{}': too many points", path));
      dims.push_back({static_cast<int>(ni), static_cast<int>(nj), static_cast<int>(nk)});
    }
    return total;
  };
  if (binary) {
    auto get_i = [&](std::size_t off) {
      std::int32_t v;
      std::memcpy(&v, data.data() + off, sizeof v);
      return static_cast<long long>(v);
    };
    if (data.size() < 4) throw core::InputError(fmt::format("Plot3D file '{}' is truncated: {} bytes", path, data.size()));
    const long long nb = get_i(0);
    check_count(nb);
    if (data.size() < 4 + 12 * static_cast<std::size_t>(nb)) {
      throw core::InputError(fmt::format("Plot3D file '{}' is truncated in its header", path));
    }
    std::vector<long long> d;
    for (long long m = 0; m < 3 * nb; ++m) d.push_back(get_i(4 + 4 * static_cast<std::size_t>(m)));
    const long long total = check_dims(nb, d);
    const std::size_t expected = 4 + 12 * static_cast<std::size_t>(nb) + 24 * static_cast<std::size_t>(total);
    if (data.size() != expected) {
      throw core::InputError(fmt::format("Plot3D file '{}' is {} bytes, but its header announces {} points, i.e. {} "
                                         "bytes: the file is {} (or has Fortran record markers, which are not read)",
                                         path, data.size(), total, expected,
                                         data.size() < expected ? "truncated" : "longer than its header says"));
    }
    make_blocks();
    std::size_t off = 4 + 12 * static_cast<std::size_t>(nb);
    for (Block& b : blocks)
      for (auto* c : {&b.x(), &b.y(), &b.z()})
        for (int k = 0; k < b.dims().nk; ++k)
          for (int j = 0; j < b.dims().nj; ++j)
            for (int i = 0; i < b.dims().ni; ++i) {
              double v;
              std::memcpy(&v, data.data() + off, sizeof v);
              off += sizeof v;
              if (!std::isfinite(v)) {
                throw core::InputError(fmt::format("Plot3D file '{}': block '{}' has a non-finite coordinate at "
                                                   "({}, {}, {})", path, b.name(), i + 1, j + 1, k + 1));
              }
              (*c)[b.index(i, j, k)] = v;
            }
  } else {
    std::istringstream s(data);
    long long count = 0;
    auto next = [&](const char* what) {
      std::string tok;
      if (!(s >> tok)) {
        throw core::InputError(fmt::format("Plot3D file '{}' is truncated: it ends after {} numbers, before {}", path,
                                           count, what));
      }
      ++count;
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw core::InputError(fmt::format("Plot3D file '{}': number {} ('{}') is not a finite number", path, count, tok));
      }
      return v;
    };
    const double nbd = next("the block count");
    if (nbd != std::floor(nbd)) throw core::InputError(fmt::format("Plot3D file '{}': the block count is not an integer", path));
    const long long nb = static_cast<long long>(nbd);
    check_count(nb);
    std::vector<long long> d;
    for (long long m = 0; m < 3 * nb; ++m) {
      const double v = next("the block dimensions");
      if (v != std::floor(v)) throw core::InputError(fmt::format("Plot3D file '{}': dimension {} is not an integer", path, v));
      d.push_back(static_cast<long long>(v));
    }
    check_dims(nb, d);
    make_blocks();
    for (Block& b : blocks)
      for (auto* c : {&b.x(), &b.y(), &b.z()})
        for (int k = 0; k < b.dims().nk; ++k)
          for (int j = 0; j < b.dims().nj; ++j)
            for (int i = 0; i < b.dims().ni; ++i) (*c)[b.index(i, j, k)] = next("the coordinates announced by the header");
    std::string extra;
    if (s >> extra) {
      throw core::InputError(fmt::format("Plot3D file '{}' has more numbers than its header announces", path));
    }
  }
  for (Block& b : blocks) {
    detect_seams(b);
    b.fill_ghosts();
  }
  return blocks;
}

}  // namespace freeflight::grid

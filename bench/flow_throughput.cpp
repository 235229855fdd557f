// Throughput of the flow solver: point-sub-iterations per second on a 64^3 curvilinear block with all
// terms on (Roe + MUSCL, viscous with cross derivatives, BDF2, LU-SGS), and a baseline in the same
// run: a plain 7-point stencil sweep over arrays of the same size (what the memory system allows).
//   mpiexec -n N build/bin/bench_flow_throughput [points_per_side=64] [subiterations=100] [runs=3] [--dump FILE]
// Each run is 2 BDF2 steps per rank of `subiterations` sub-iterations (about 11 s per run at 64^3 on this
// machine in 2026, at any rank count); the runs continue one another on the same solver. It prints, for its own rank
// count N (the block split as in a decomposed run), each run's rate, then
//   flow_throughput ranks=N points=P point_subiterations_per_second_per_core=X min=A max=B runs=R
// with X the median over the runs. --dump writes the final state (p, u, v, w at the real points of
// rank 0's part, i fastest, as raw doubles) to FILE, to compare two builds' results to round-off.
// bench/flow_throughput.sh runs it at 1 and 2 ranks and prints the parallel efficiency.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "freeflight/flow/solver.hpp"
#include "freeflight/parallel/decomposition.hpp"
#include "freeflight/parallel/environment.hpp"

using namespace freeflight;

namespace {
grid::Block wavy_block(int n) {
  grid::Block b("bench", {n, n, n}, 2);
  for (int k = -2; k < n + 2; ++k)
    for (int j = -2; j < n + 2; ++j)
      for (int i = -2; i < n + 2; ++i) {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1), z = double(k) / (n - 1);
        b.set_point(i, j, k, {x + 0.05 * std::sin(6.0 * y) * std::cos(4.0 * z), y + 0.05 * std::sin(5.0 * x + z),
                              z + 0.04 * std::cos(3.0 * x + 4.0 * y)});
      }
  b.compute_metrics();
  return b;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// The 7-point stencil baseline: point-sweeps per second over four arrays of the block's size.
double baseline_rate(const grid::Block& b, int sweeps) {
  const std::size_t N = b.size();
  std::vector<double> a[4], out(N, 0.0);
  for (auto& v : a) v.assign(N, 1.0);
  const std::size_t ei = b.ext_i(), eij = ei * b.ext_j();
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int c = 0; c < 4; ++c) {
      const auto& v = a[c];
      for (std::size_t m = eij + ei + 1; m + eij + ei + 1 < N; ++m) {
        out[m] = v[m - 1] + v[m + 1] + v[m - ei] + v[m + ei] + v[m - eij] + v[m + eij] - 6.0 * v[m];
      }
      sink += out[N / 2];
    }
  }
  const double s = seconds_since(t0);
  if (sink == 0.123) std::printf("!\n");  // keeps the loop
  return static_cast<double>(b.dims().points()) * sweeps / s;
}
}  // namespace

int main(int argc, char** argv) {
  parallel::Environment mpi(argc, argv);
  const int ranks = parallel::world_size(), rank = parallel::world_rank();
  std::vector<int> numbers;
  std::string dump;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--dump") == 0 && a + 1 < argc) dump = argv[++a];
    else numbers.push_back(std::atoi(argv[a]));
  }
  const int n = numbers.size() > 0 ? numbers[0] : 64;
  const int subits = numbers.size() > 1 ? numbers[1] : 100;
  const int runs = numbers.size() > 2 ? numbers[2] : 3;
  if (n < 8 || subits < 1 || runs < 1) {
    std::fprintf(stderr, "usage: bench_flow_throughput [points_per_side>=8] [subiterations>=1] [runs>=1] [--dump FILE]\n");
    return 2;
  }
  const unsigned cores = std::thread::hardware_concurrency();
  const grid::Block global = wavy_block(n);
  std::array<flow::FaceBc, 6> faces;
  for (auto& f : faces) f.type = flow::BcType::kFarfield;
  grid::Block b = global;
  flow::Coupling coupling;
  std::unique_ptr<parallel::Halo> halo;
  if (ranks > 1) {
    const auto dec = parallel::decompose({n, n, n}, {true, true, true}, 4);
    b = grid::cut(global, dec.begin, dec.end);
    for (int f = 0; f < 6; ++f)
      if (dec.neighbour[f] >= 0) faces[f].type = flow::BcType::kHalo;
    halo = std::make_unique<parallel::Halo>(dec, std::array<int, 3>{b.dims().ni, b.dims().nj, b.dims().nk}, 2);
    coupling.exchange = [h = halo.get()](const std::vector<std::vector<double>*>& a) { h->exchange(a); };
    coupling.sum = parallel::sum_all;
    coupling.max = parallel::max_all;
    coupling.decomposed = true;
  }
  flow::FlowParams p;
  p.nu = 0.01;
  p.max_subiterations = subits;
  p.residual_drop = 1e-30;  // never stop early: exactly `subits` sub-iterations
  p.divergence_tolerance = 0.0;
  flow::BlockSolver s(b, faces, p, coupling);
  s.set_state(
      [](const flow::Vec3& x) {
        return flow::State(0.1 * std::sin(3 * x.x()), 1.0 + 0.2 * std::cos(2 * x.y()), 0.3 * std::sin(2 * x.z()),
                           -0.1 * std::cos(x.x() + x.y()));
      },
      0.0);
  s.step(0.01, 0.01);  // warm-up step (first-touch of all arrays), BDF1
  const double points = static_cast<double>(global.dims().points());
  const int steps = 2 * ranks;  // the same seconds per run at any rank count
  std::vector<double> rates, seconds;
  double t_new = 0.01;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) s.step(0.01, t_new += 0.01);  // BDF2 steps
    double slowest = seconds_since(t0);
    parallel::max_all(&slowest, 1);
    seconds.push_back(slowest);
    rates.push_back(points * subits * steps / slowest / ranks);  // per core
  }
  const double base = baseline_rate(b, subits * steps);
  if (!dump.empty() && rank == 0) {
    std::FILE* f = std::fopen(dump.c_str(), "wb");
    for (int c = 0; c < 4 && f; ++c) {
      const auto v = s.real_values(0, c);
      std::fwrite(v.data(), sizeof(double), v.size(), f);
    }
    if (f) std::fclose(f);
  }
  if (rank != 0) return 0;
  const double med = median(rates);
  std::printf("machine: %u cores (hardware threads); block %dx%dx%d = %.0f points; %d runs of %d BDF2 steps x %d "
              "sub-iterations\n",
              cores, n, n, n, points, runs, steps, subits);
  for (int r = 0; r < runs; ++r)
    std::printf("run %d on %d rank%s: %.3f s (slowest rank), %.3e point-sub-iterations/s per core\n", r + 1, ranks,
                ranks == 1 ? "" : "s", seconds[r], rates[r]);
  std::printf("baseline 7-point stencil on 4 arrays (rank 0's part): %.3e point-sweeps/s (solver's median is %.1fx "
              "slower)\n",
              base, base / med);
  std::printf("flow_throughput ranks=%d points=%.0f point_subiterations_per_second_per_core=%.6g min=%.6g max=%.6g runs=%d\n",
              ranks, points, med, *std::min_element(rates.begin(), rates.end()),
              *std::max_element(rates.begin(), rates.end()), runs);
  return 0;
}

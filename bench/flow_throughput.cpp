// Throughput of the flow solver: point-sub-iterations per second on a 64^3 curvilinear block with all
// terms on (Roe + MUSCL, viscous with cross derivatives, BDF2, LU-SGS), and a baseline in the same
// run: a plain 7-point stencil sweep over arrays of the same size (what the memory system allows).
//   mpiexec -n N build/bin/bench_flow_throughput [points_per_side=64] [subiterations=10]
// prints, for its own rank count N (the block split as in a decomposed run),
//   flow_throughput ranks=N points=P point_subiterations_per_second_per_core=X
// bench/flow_throughput.sh runs it at 1 and 2 ranks and prints the parallel efficiency.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>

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
}  // namespace

int main(int argc, char** argv) {
  parallel::Environment mpi(argc, argv);
  const int ranks = parallel::world_size(), rank = parallel::world_rank();
  const int n = argc > 1 ? std::atoi(argv[1]) : 64;
  const int subits = argc > 2 ? std::atoi(argv[2]) : 10;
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
  auto t0 = std::chrono::steady_clock::now();
  const int steps = 2;
  for (int k = 0; k < steps; ++k) s.step(0.01, 0.02 + 0.01 * k);  // BDF2 steps
  const double solver_s = seconds_since(t0);
  double slowest = solver_s;
  parallel::max_all(&slowest, 1);
  const double points = static_cast<double>(global.dims().points());
  const double rate = points * subits * steps / slowest / ranks;  // per core

  // Baseline: a 7-point stencil over four arrays of the block's extended size, same number of sweeps.
  const std::size_t N = b.size();
  std::vector<double> a[4], out(N, 0.0);
  for (auto& v : a) v.assign(N, 1.0);
  const int ei = b.ext_i(), ej = b.ext_j();
  t0 = std::chrono::steady_clock::now();
  double sink = 0.0;
  for (int sweep = 0; sweep < subits * steps; ++sweep) {
    for (int c = 0; c < 4; ++c) {
      const auto& v = a[c];
      for (std::size_t m = static_cast<std::size_t>(ei * ej + ei + 1); m + ei * ej + ei + 1 < N; ++m) {
        out[m] = v[m - 1] + v[m + 1] + v[m - ei] + v[m + ei] + v[m - ei * ej] + v[m + ei * ej] - 6.0 * v[m];
      }
      sink += out[N / 2];
    }
  }
  const double base_s = seconds_since(t0);
  const double base_rate = static_cast<double>(b.dims().points()) * subits * steps / base_s;
  if (rank != 0) return 0;
  std::printf("machine: %u cores (hardware threads); block %dx%dx%d = %.0f points; %d BDF2 steps x %d sub-iterations\n",
              cores, n, n, n, points, steps, subits);
  std::printf("solver on %d rank%s: %.3f s (slowest rank), %.3e point-sub-iterations/s per core\n", ranks,
              ranks == 1 ? "" : "s", slowest, rate);
  std::printf("baseline 7-point stencil on 4 arrays: %.3f s, %.3e point-sweeps/s (solver is %.1fx slower)%s\n", base_s,
              base_rate, base_rate / rate, sink == 0.123 ? "!" : "");
  std::printf("flow_throughput ranks=%d points=%.0f point_subiterations_per_second_per_core=%.6g\n", ranks, points, rate);
  return 0;
}

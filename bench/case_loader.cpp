// Micro-benchmark of the case loader (Google Benchmark): parse + validate of the paper's Case 2, and
// the resolved-case writer, against a baseline of bare YAML parsing in the same run.
//   build/bin/bench_case_loader
#include <benchmark/benchmark.h>
#include <yaml-cpp/yaml.h>

#include "freeflight/config/loader.hpp"

using namespace freeflight;

namespace {
const config::CaseSource& case2() {
  static const config::CaseSource s =
      config::read_case_file(std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/case2.yaml");
  return s;
}
}  // namespace

static void BM_YamlParseBaseline(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(YAML::Load(case2().text));
}
BENCHMARK(BM_YamlParseBaseline);

static void BM_LoadCase(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(config::load_case(case2(), {}));
}
BENCHMARK(BM_LoadCase);

static void BM_ToYaml(benchmark::State& state) {
  const auto c = config::load_case(case2(), {});
  for (auto _ : state) benchmark::DoNotOptimize(config::to_yaml(c));
}
BENCHMARK(BM_ToYaml);

BENCHMARK_MAIN();

// The time loop with a fake run kind: x' = -x integrated by explicit Euler, its state in the snapshot.
// What the loop owns is checked against what a run must see: the cadences of rows, samples, lines,
// cycle ends and snapshots; a restart continuing bit for bit; a stop signal; an early end; the
// message of a divergence.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cctype>
#include <csignal>
#include <fstream>
#include <filesystem>
#include <map>
#include <vector>

#include "freeflight/app/time_loop.hpp"
#include "freeflight/core/error.hpp"
#include "freeflight/core/signals.hpp"
#include "freeflight/parallel/environment.hpp"

namespace fs = std::filesystem;
using namespace freeflight;

namespace {

/// Snapshots are parallel HDF5: MPI runs (on one rank) for the whole binary.
class MpiEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    int argc = 0;
    char** argv = nullptr;
    m_env = std::make_unique<parallel::Environment>(argc, argv);
  }
  void TearDown() override { m_env.reset(); }

 private:
  std::unique_ptr<parallel::Environment> m_env;
};
const auto* const kMpi = ::testing::AddGlobalTestEnvironment(new MpiEnvironment);

struct Calls {
  std::vector<std::int64_t> rows, samples, advanced, snapshots, cycles, cycle_steps;
  int starts = 0, restores = 0, finishes = 0;
  std::int64_t finished_at = -1;
};

class FakeRun final : public app::RunKind {
 public:
  FakeRun(app::Clock k, Calls& calls) : m_k(k), m_calls(calls) {}
  std::int64_t stop_at = -1, end_at = -1, diverge_at = -1;
  double x = 1.0;

  app::Clock clock() const override { return m_k; }
  std::string banner() const override { return "run: fake"; }
  std::string block_list() const override { return ""; }
  void start() override { ++m_calls.starts; }
  std::int64_t restore(const io::SnapshotReader& r) override {
    ++m_calls.restores;
    x = r.vector("fake", "x").at(0);
    return r.info().step;
  }
  void open(app::TimeSeries& series) override { m_csv = series.open("fake.csv", {"step", "t", "x"}, "fake [1]"); }
  bool advance(std::int64_t n, double, app::Timers&) override {
    m_calls.advanced.push_back(n);
    if (n == diverge_at) throw core::DivergedError("x blew up");
    x -= m_k.dt * x;
    if (n == stop_at) std::raise(SIGUSR1);
    return n != end_at;
  }
  void rows(std::int64_t n, double t) override {
    m_calls.rows.push_back(n);
    if (m_csv) m_csv->row({double(n), t, x});
  }
  void sample(std::int64_t n, double) override { m_calls.samples.push_back(n); }
  void step_line(std::int64_t n, double, core::KeyValueLine& line) const override { line.add("step", n).add("x", x); }
  void on_cycle_end(std::int64_t cycle, double) override {
    m_calls.cycles.push_back(cycle);
    m_calls.cycle_steps.push_back(m_calls.advanced.back());
  }
  std::vector<io::XdmfBlock> write_state(io::SnapshotWriter& w) override {
    m_calls.snapshots.push_back(m_calls.advanced.empty() ? 0 : m_calls.advanced.back());
    w.vector("fake", "x", {x}, "1");
    return {};
  }
  std::string finish(std::int64_t n, double) override {
    ++m_calls.finishes;
    m_calls.finished_at = n;
    return "";
  }

 private:
  app::Clock m_k;
  Calls& m_calls;
  io::CsvWriter* m_csv = nullptr;
};

struct LoopCase {
  config::CaseConfig c;
  config::Derived d;
  app::Clock k;
  std::string dir;
  explicit LoopCase(const std::string& name, std::int64_t steps = 20) {
    dir = (fs::path(FREEFLIGHT_TEST_TMP) / "time_loop" / name).string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    c.case_.type = "rigid_body";
    c.case_.name = name;
    c.output.directory = dir;
    c.output.progress_interval_s = 1e9;
    c.output.snapshots.keep = 100;
    d.dt_case = k.dt = 0.1;
    d.steps = k.steps = steps;
  }
  std::string snapshot(std::int64_t n) const {
    return (fs::path(dir) / "snapshots" / fmt::format("snapshot_{:08}.h5", n)).string();
  }
};

using V = std::vector<std::int64_t>;

}  // namespace

TEST(TimeLoop, CallsTheRunKindAtItsCadences) {
  LoopCase s("cadence");
  s.k.rows_every = 3;
  s.k.sample_every = 5;
  s.k.per_cycle = 4;
  s.c.output.snapshots.every_cycles = 2;  // after steps 8 and 16, and at the end (20)
  Calls calls;
  FakeRun run(s.k, calls);
  EXPECT_EQ(app::run_time_loop(run, s.c, s.d, s.dir, ""), 0);
  EXPECT_EQ(calls.starts, 1);
  EXPECT_EQ(calls.restores, 0);
  EXPECT_EQ(calls.rows, (V{0, 3, 6, 9, 12, 15, 18, 20}));  // step 0 of a fresh run, every 3, the last
  EXPECT_EQ(calls.samples, (V{5, 10, 15}));                  // never at the last step
  EXPECT_EQ(calls.cycles, (V{1, 2, 3, 4, 5}));
  EXPECT_EQ(calls.cycle_steps, (V{4, 8, 12, 16, 20}));
  EXPECT_EQ(calls.snapshots, (V{8, 16, 20}));
  EXPECT_EQ(calls.finished_at, 20);
  for (std::int64_t n : {8, 16, 20}) EXPECT_TRUE(fs::exists(s.snapshot(n))) << n;
  EXPECT_FALSE(fs::exists(s.snapshot(4)));
}

TEST(TimeLoop, ARestartContinuesBitForBit) {
  LoopCase straight("straight"), first("first_half"), second("second_half");
  Calls a, b, c;
  FakeRun whole(straight.k, a);
  app::run_time_loop(whole, straight.c, straight.d, straight.dir, "");
  first.c.output.snapshots.every_steps = 10;
  FakeRun half(first.k, b);
  half.end_at = 10;  // a run that ends itself at step 10 writes its snapshot at 10 as well
  app::run_time_loop(half, first.c, first.d, first.dir, "");
  ASSERT_TRUE(fs::exists(first.snapshot(10)));
  FakeRun rest(second.k, c);
  app::run_time_loop(rest, second.c, second.d, second.dir, first.snapshot(10));
  EXPECT_EQ(c.starts, 0);
  EXPECT_EQ(c.restores, 1);
  EXPECT_EQ(c.advanced.front(), 11);
  EXPECT_EQ(c.advanced.back(), 20);
  EXPECT_EQ(c.rows.front(), 11);  // no step-0 row after a restart
  EXPECT_EQ(rest.x, whole.x);      // bit for bit
  // The restarted run's CSV holds the first run's rows up to the snapshot, then its own.
  std::ifstream in(fs::path(second.dir) / "fake.csv");
  std::string line;
  int rows = 0;
  while (std::getline(in, line))
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0]))) ++rows;
  EXPECT_EQ(rows, 21);
}

TEST(TimeLoop, AStopSignalEndsTheRunWithASnapshot) {
  core::install_stop_handlers();
  LoopCase s("stop");
  Calls calls;
  FakeRun run(s.k, calls);
  run.stop_at = 7;
  EXPECT_EQ(app::run_time_loop(run, s.c, s.d, s.dir, ""), 0);
  core::clear_stop_signal();
  EXPECT_EQ(calls.advanced.back(), 7);
  EXPECT_EQ(calls.snapshots, (V{7}));
  EXPECT_TRUE(fs::exists(s.snapshot(7)));
  EXPECT_EQ(calls.finishes, 0);  // a stopped run is continued, not finished
}

TEST(TimeLoop, ARunKindMayEndEarlyAndGetsItsFinalSnapshot) {
  LoopCase s("early");
  s.k.snapshot_at_end = true;
  Calls calls;
  FakeRun run(s.k, calls);
  run.end_at = 12;
  app::run_time_loop(run, s.c, s.d, s.dir, "");
  EXPECT_EQ(calls.advanced.back(), 12);
  EXPECT_EQ(calls.finished_at, 12);
  EXPECT_EQ(calls.snapshots, (V{12}));
  EXPECT_EQ(calls.rows.back(), 12);
}

TEST(TimeLoop, ADivergenceNamesTheStepAndTheLastGoodSnapshot) {
  LoopCase s("diverge");
  s.c.output.snapshots.every_steps = 5;
  Calls calls;
  FakeRun run(s.k, calls);
  run.diverge_at = 6;
  try {
    app::run_time_loop(run, s.c, s.d, s.dir, "");
    FAIL() << "no DivergedError";
  } catch (const core::DivergedError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("step 6"), std::string::npos) << m;
    EXPECT_NE(m.find("x blew up"), std::string::npos) << m;
    EXPECT_NE(m.find("the last good snapshot is kept: " + s.snapshot(5)), std::string::npos) << m;
  }
}

TEST(TimeLoop, SnapshotCadenceCountsStepsAndCycles) {
  app::Clock k;
  k.steps = 30;
  k.per_cycle = 8;
  config::SnapshotConfig none, steps, cycles;
  steps.every_steps = 7;
  cycles.every_cycles = 2;
  for (std::int64_t n = 1; n <= 30; ++n) {
    EXPECT_FALSE(app::snapshot_due(none, k, n)) << n;
    EXPECT_EQ(app::snapshot_due(steps, k, n), n % 7 == 0 || n == 30) << n;
    EXPECT_EQ(app::snapshot_due(cycles, k, n), n == 16 || n == 30) << n;
  }
}

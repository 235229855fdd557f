// The executable as a user meets it: exit codes (design.md) and what the messages say.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr together
};

/// Runs freeflight with `args` (shell syntax) and collects its output and exit code.
Result run(const std::string& args) {
  const std::string cmd = std::string(FREEFLIGHT_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(FREEFLIGHT_TEST_TMP) / "cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kTethered = std::string(FREEFLIGHT_SOURCE_DIR) + "/cases/drosophila/tethered.yaml";

bool contains(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

}  // namespace

TEST(Cli, HelpAndVersion) {
  const Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* opt : {"--dry-run", "--set", "--output", "--restart", "--quiet", "--log-level", "--version"}) {
    EXPECT_TRUE(contains(help, opt)) << opt << "\n" << help.output;
  }
  const Result version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_TRUE(contains(version, "freeflight 0.")) << version.output;
  EXPECT_TRUE(contains(version, "(git ")) << version.output;
}

TEST(Cli, CommandLineErrorsExit2) {
  const Result unknown = run(kTethered + " --no-such-option");
  EXPECT_EQ(unknown.code, 2) << unknown.output;
  EXPECT_TRUE(contains(unknown, "--no-such-option")) << unknown.output;
  const Result none = run("");
  EXPECT_EQ(none.code, 2);
  EXPECT_TRUE(contains(none, "no case file given")) << none.output;
  const Result bad_set = run(kTethered + " --dry-run --set time.steps");
  EXPECT_EQ(bad_set.code, 2);
  EXPECT_TRUE(contains(bad_set, "expected key.path=value")) << bad_set.output;
  const Result level = run(kTethered + " --dry-run --log-level loud");
  EXPECT_EQ(level.code, 2);
  EXPECT_TRUE(contains(level, "unknown level 'loud'")) << level.output;
}

TEST(Cli, WhatIsNotACaseFileExits2WithAMessage) {
  const fs::path dir = scratch("not_a_case");
  std::ofstream(dir / "empty.yaml").close();
  {
    std::ofstream bin(dir / "binary.yaml", std::ios::binary);
    const char bytes[] = {'\x7f', 'E', 'L', 'F', '\0', '\x01', '\xff', '\xfe'};
    bin.write(bytes, sizeof bytes);
  }
  const struct {
    std::string path, message;
  } cases[] = {{(dir / "missing.yaml").string(), "does not exist"},
               {dir.string(), "is a directory, not a case file"},
               {(dir / "empty.yaml").string(), "is empty"},
               {(dir / "binary.yaml").string(), "is not a text file"}};
  for (const auto& c : cases) {
    const Result r = run(c.path + " --dry-run");
    EXPECT_EQ(r.code, 2) << c.path << "\n" << r.output;
    EXPECT_TRUE(contains(r, c.message)) << r.output;
    EXPECT_FALSE(contains(r, "internal error")) << r.output;
  }
}

TEST(Cli, MisspeltKeyExits2WithLocationPathAndSuggestion) {
  const fs::path dir = scratch("misspelt");
  std::string text = slurp(kTethered);
  const std::string from = "  steps_per_cycle: 400";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "  stpes_per_cycle: 400");
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  std::ofstream(dir / "case.yaml") << text;
  const Result r = run((dir / "case.yaml").string() + " --dry-run --output " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "case.yaml:" + std::to_string(line) +
                              ":3: unknown key 'time.stpes_per_cycle'; did you mean 'time.steps_per_cycle'?"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "case.resolved.yaml"));
}

TEST(Cli, NegativeViscosityExits2NamingTheKey) {
  const Result r = run(kTethered + " --dry-run --set fluid.kinematic_viscosity=-1.5e-5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "fluid.kinematic_viscosity = -1.5e-5: must be > 0")) << r.output;
}

TEST(Cli, DryRunPrintsTable2QuantitiesAndWritesTheResolvedCase) {
  const fs::path out = scratch("dry_run");
  const Result r = run(kTethered + " --dry-run --output " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "u_ref = 2*Phi*R*f = 2.41 m/s")) << r.output;
  EXPECT_TRUE(contains(r, "Re = c_m*u_ref/nu = 129")) << r.output;
  EXPECT_TRUE(contains(r, "k = pi*f*c_m/u_ref = 0.23")) << r.output;
  EXPECT_TRUE(contains(r, "memory estimate:")) << r.output;
  ASSERT_TRUE(fs::exists(out / "case.resolved.yaml"));
  const std::string resolved = slurp(out / "case.resolved.yaml");
  EXPECT_NE(resolved.find("steps_per_cycle: 400"), std::string::npos);
  EXPECT_NE(resolved.find("beta: 10"), std::string::npos);  // a default, written out

  // The resolved case reruns to the same resolved case (its own folder included).
  const Result r2 = run((out / "case.resolved.yaml").string() + " --dry-run");
  ASSERT_EQ(r2.code, 0) << r2.output;
  auto body = [](const std::string& s) { return s.substr(s.find("\ncase:")); };
  EXPECT_EQ(body(slurp(out / "case.resolved.yaml")), body(resolved));
}

TEST(Cli, SetOverridesReachTheResolvedCase) {
  const fs::path out = scratch("sweep");
  const Result r = run(kTethered + " --dry-run --output " + out.string() +
                       " --set time.steps_per_cycle=200 --set 'flier.inertia=[1e-13, 2e-12, 2e-12]'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r, "T/200; 1000 steps")) << r.output;
  const std::string resolved = slurp(out / "case.resolved.yaml");
  EXPECT_NE(resolved.find("steps_per_cycle: 200"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("inertia: [1.0e-13, 2.0e-12, 2.0e-12]"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("#   --set time.steps_per_cycle=200"), std::string::npos);
}

TEST(Cli, BadInputNeverDamagesAnExistingResolvedCase) {
  const fs::path out = scratch("keep");
  ASSERT_EQ(run(kTethered + " --dry-run --output " + out.string()).code, 0);
  const std::string before = slurp(out / "case.resolved.yaml");
  const Result r = run(kTethered + " --dry-run --output " + out.string() + " --set flier.mass=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(slurp(out / "case.resolved.yaml"), before);
}

TEST(Cli, UnwritableOutputIsAnIoError) {
  const fs::path dir = scratch("io");
  std::ofstream(dir / "a_file") << "x";
  const Result r = run(kTethered + " --dry-run --output " + (dir / "a_file").string());
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_TRUE(contains(r, "exists and is not a folder")) << r.output;
}

TEST(Cli, WhatThisVersionCannotRunIsSaidPlainly) {
  const fs::path out = scratch("not_yet");
  const Result r = run(kTethered + " --output " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r, "not implemented yet")) << r.output;
}

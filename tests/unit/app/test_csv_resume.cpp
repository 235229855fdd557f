// A time series continued after a restart (io::CsvWriter's resume): rows up to the snapshot's step kept,
// later ones dropped, and a row cut short by a kill dropped whatever its step (issue 15: a kill at 12 s
// left a row of 7 of 10 columns, and a fragment such as "1" would parse as step 1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "freeflight/io/timeseries.hpp"

namespace fs = std::filesystem;
using freeflight::io::CsvWriter;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(CsvResume, KeepsWholeRowsUpToTheSnapshotAndDropsCutOnes) {
  const fs::path dir = fs::path(FREEFLIGHT_TEST_TMP) / "unit" / "csv_resume";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path f = dir / "history.csv";
  // Steps 1-4 whole, a row of step 2 with a field missing (a torn write), then a last line without its
  // newline whose first field reads as step 1.
  { std::ofstream(f) << "# units\nstep,a,b\n1,0.1,0.2\n2,0.3,0.4\n2,0.3\n3,0.5,0.6\n4,0.7,0.8\n1"; }
  {
    CsvWriter w(f.string(), {"step", "a", "b"}, "units", 3, "");
    w.row({4.0, 9.0, 9.5});
    w.flush();
  }
  EXPECT_EQ(slurp(f), "# units\nstep,a,b\n1,0.1,0.2\n2,0.3,0.4\n3,0.5,0.6\n4,9,9.5\n");
}

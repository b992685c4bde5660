// The same scene, solver and build give bit-identical results run to run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DeterminismRegression, TwoRunsGiveIdenticalTimeHistoriesAndEvents) {
  const auto base = std::filesystem::temp_directory_path() / "quakerail-determinism";
  std::filesystem::remove_all(base);
  std::string series[2], events[2];
  for (int run = 0; run < 2; ++run) {
    const auto dir = base / std::to_string(run);
    // 2 s of the paper's excitation with the side walls: flange impacts, lifts
    // and the first derailment all happen within it.
    const std::string command = std::string(QUAKERAIL_BINARY) + " run " + kSource +
                                "/scenes/paper-example-2.xml --quiet --out " + dir.string() +
                                " --set solver.duration=2s --set output.rate=500Hz > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    series[run] = read_all(dir / "timeseries.csv");
    events[run] = read_all(dir / "events.csv");
  }
  ASSERT_GT(series[0].size(), 1000u);
  EXPECT_TRUE(series[0] == series[1]) << "timeseries.csv differs between two identical runs";
  EXPECT_TRUE(events[0] == events[1]) << "events.csv differs between two identical runs";
  EXPECT_NE(events[0].find("derailment"), std::string::npos);
  std::filesystem::remove_all(base);
}

}  // namespace

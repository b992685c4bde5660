// A run that cannot converge stops with exit code 1, names time, place and
// cause, keeps what it computed, and its summary says "failed".
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;

TEST(FailureRegression, NonConvergenceStopsWithTimePlaceCauseAndKeepsResults) {
  const auto dir = std::filesystem::temp_directory_path() / "quakerail-failure-regression";
  std::filesystem::remove_all(dir);
  // Two iterations and no subdivision cannot follow the first flange impact.
  const std::string command = std::string(QUAKERAIL_BINARY) + " run " + kSource +
                              "/scenes/paper-excitation-stiff.xml --quiet --out " + dir.string() +
                              " --set solver.max-iterations=2 --set solver.max-subdivisions=0"
                              " --set solver.duration=1s 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("simulation failed at t = "), std::string::npos) << output;
  EXPECT_NE(output.find(" in car1."), std::string::npos) << "the place must name a DOF: " << output;
  EXPECT_NE(output.find("did not converge"), std::string::npos) << output;

  std::ifstream in(dir / "summary.json");
  ASSERT_TRUE(in) << "summary.json must be written for a failed run";
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "failed");
  const double failure_time = summary["error"]["time"].get<double>();
  EXPECT_GT(failure_time, 0.0);
  EXPECT_LT(failure_time, 1.0);
  EXPECT_NE(summary["error"]["place"].get<std::string>().find("car1."), std::string::npos);
  // The time history up to the failure is kept, and ends at it.
  std::ifstream series(dir / "timeseries.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(series, line)) {
    if (!line.empty()) last = line;
    ++rows;
  }
  EXPECT_GT(rows, 10);
  const double last_time = std::stod(last.substr(0, last.find(',')));
  EXPECT_LE(last_time, failure_time + 1e-9);
  EXPECT_GT(last_time, failure_time - 0.01);
  std::filesystem::remove_all(dir);
}

}  // namespace

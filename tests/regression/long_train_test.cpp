// Regression: a sixteen-car train keeps every event. Its paper excitation
// makes more than 4096 events (the flange contacts and lifts of 128 wheels)
// before any wheel derails; the log once stopped there, and the run was then
// reported as not derailed although every car's wheels had left the rails.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

TEST(LongTrain, SixteenCarsKeepEveryEventAndReportTheirDerailment) {
  const fs::path out = fs::temp_directory_path() / "quakerail-sixteen-cars";
  fs::remove_all(out);
  const auto r = quakerail::testing::run_quakerail(
      "run " + quakerail::testing::source_path("scenes/paper-excitation-stiff.xml") + " --out " + out.string() +
      " --quiet --solver newmark --set train.car.count=16 --set solver.duration=2.2s --set output.rate=50Hz");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(quakerail::testing::read_text((out / "summary.json").string()));
  ASSERT_TRUE(summary["derailed"].get<bool>()) << "the summary must follow the wheels' state";
  ASSERT_FALSE(summary["first_derailment"].is_null());
  const double first = summary["first_derailment"]["time_s"];

  std::istringstream events(quakerail::testing::read_text((out / "events.csv").string()));
  std::string line;
  std::getline(events, line);
  ASSERT_EQ(line.rfind("time [s],kind,car,", 0), 0u) << line;
  long rows = 0;
  double earliest_derailment = 1e9, previous_flange_time = -1.0;
  std::set<int> derailed_cars;
  while (std::getline(events, line)) {
    ++rows;
    std::istringstream cells(line);
    std::string time, kind, car;
    std::getline(cells, time, ',');
    std::getline(cells, kind, ',');
    std::getline(cells, car, ',');
    if (kind == "derailment") {
      derailed_cars.insert(std::stoi(car));
      earliest_derailment = std::min(earliest_derailment, std::stod(time));
    }
    if (kind == "flange-contact") previous_flange_time = std::stod(time);
  }
  EXPECT_GT(rows, 4096) << "more events than the log once kept";
  EXPECT_EQ(summary["events"].size(), static_cast<size_t>(rows)) << "summary.json and events.csv hold the same events";
  EXPECT_EQ(derailed_cars.size(), 16u) << "every car of the train derails under this excitation";
  EXPECT_DOUBLE_EQ(first, earliest_derailment);
  EXPECT_GT(previous_flange_time, 0.0);
}

}  // namespace

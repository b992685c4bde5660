// Regression: the DIASTARS paper's two examples (scenes/paper-example-1.xml and
// -2.xml) through the command-line program, shortened to 3 s (the first wall
// contacts of our model happen before 2.5 s; the full 8 s is for users), at a
// 100 Hz output rate. Checks the run completes, the sequence derailment →
// touch-down → car-body contact, and the contact summary in N and tonf.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct PaperRun {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
  json summary;
  std::vector<std::vector<std::string>> events;  ///< rows of events.csv without the header
  int kind_column = -1, surface_column = -1;      ///< by the header's names
};

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

PaperRun run_paper_scene(const std::string& scene) {
  const fs::path out = fs::temp_directory_path() / ("quakerail-paper-" + scene);
  fs::remove_all(out);
  const quakerail::testing::CommandResult command = quakerail::testing::run_quakerail(
      "run " + quakerail::testing::source_path("scenes/" + scene + ".xml") + " --out " + out.string() +
      " --quiet --set solver.duration=3s --set output.rate=100Hz");
  PaperRun r;
  r.exit_code = command.exit_code;
  r.output = command.output;
  std::ifstream summary(out / "summary.json");
  if (summary) r.summary = json::parse(summary);
  std::ifstream events(out / "events.csv");
  std::string line;
  std::getline(events, line);
  const std::vector<std::string> header = csv_cells(line);
  for (size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "kind") r.kind_column = static_cast<int>(c);
    if (header[c] == "surface") r.surface_column = static_cast<int>(c);
  }
  while (std::getline(events, line)) r.events.push_back(csv_cells(line));
  return r;
}

/// Time of the first event of `kind` (and surface, for body contacts), or −1.
double first_event(const PaperRun& r, const std::string& kind, const std::string& surface = "") {
  EXPECT_GE(r.kind_column, 0) << "events.csv has no column 'kind'";
  EXPECT_GE(r.surface_column, 0) << "events.csv has no column 'surface'";
  if (r.kind_column < 0 || r.surface_column < 0) return -1.0;
  const auto k = static_cast<size_t>(r.kind_column), s = static_cast<size_t>(r.surface_column);
  for (const auto& e : r.events)
    if (e.size() > std::max(k, s) && e[k] == kind && (surface.empty() || e[s] == surface)) return std::stod(e[0]);
  return -1.0;
}

void expect_contact_summary(const PaperRun& r) {
  ASSERT_TRUE(r.summary.contains("body_contact")) << r.output;
  const json& points = r.summary["body_contact"]["points"];
  ASSERT_EQ(points.size(), 4u);
  const char* names[] = {"car1.carbody.C1", "car1.carbody.C2", "car1.carbody.C3", "car1.carbody.C4"};
  double largest = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(points[i]["point"], names[i]);
    const double newtons = points[i]["max_force_N"], tonf = points[i]["max_force_tonf"];
    EXPECT_NEAR(tonf, newtons / 9806.65, 1e-9 * (1 + newtons));
    largest = std::max(largest, newtons);
  }
  // A car body striking a wall: tens to hundreds of kN per half car length, not zero, not absurd.
  EXPECT_GT(largest, 10e3);
  EXPECT_LT(largest, 5e6);
}

TEST(PaperExamples, Example1SideWalls) {
  const PaperRun r = run_paper_scene("paper-example-1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "completed");
  ASSERT_TRUE(r.summary["derailed"].get<bool>());
  const double derailment = first_event(r, "derailment"), touch_down = first_event(r, "touch-down");
  const double wall = first_event(r, "body-contact");
  EXPECT_GT(derailment, 0.0);
  EXPECT_GE(touch_down, derailment);
  EXPECT_GT(wall, touch_down) << "the car body should strike a wall after the wheels have come off";
  expect_contact_summary(r);
}

TEST(PaperExamples, Example2LeaningRightWallIsStruckFirstThenTheLeft) {
  const PaperRun r = run_paper_scene("paper-example-2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "completed");
  ASSERT_TRUE(r.summary["derailed"].get<bool>());
  const double right = first_event(r, "body-contact", "right-wall");
  const double left = first_event(r, "body-contact", "left-wall");
  EXPECT_GT(right, 0.0);
  EXPECT_GT(left, right) << "paper §5.2: the right wall first, then the left";
  expect_contact_summary(r);
}

}  // namespace

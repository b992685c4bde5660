// Regression: the DIASTARS paper's two examples (scenes/paper-example-1.xml and
// -2.xml) through the command-line program with both solvers, shortened to 3 s
// (the first wall contacts of our model happen before 2.5 s; the full 8 s is
// for users), at a 100 Hz output rate. Checks the run completes, the sequence
// derailment → touch-down → car-body contact and the contact summary in N and
// tonf, and pins docs/validation.md F (table F): the first derailment (time,
// wheelset, wheels and sides), each censor point's first wall contact and its
// peak force.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/validation_record.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using quakerail::testing::expect_case;
using quakerail::testing::Reference;

const char* kPinned = "regression: pinned from 552af66";

struct PaperRun {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
  json summary;
  std::vector<std::string> header;               ///< events.csv's columns
  std::vector<std::vector<std::string>> events;  ///< rows of events.csv without the header
  int kind_column = -1, surface_column = -1;      ///< by the header's names

  int column(const std::string& name) const {
    for (size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  }
  /// The first event of `kind` whose column `name` is `value` (empty row: none).
  std::vector<std::string> first(const std::string& kind, const std::string& name, const std::string& value) const {
    const int c = column(name);
    EXPECT_GE(c, 0) << "events.csv has no column " << name;
    for (const auto& e : events)
      if (c >= 0 && e.size() > static_cast<size_t>(std::max(c, kind_column)) && e[kind_column] == kind && e[c] == value)
        return e;
    return {};
  }
};

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

PaperRun run_paper_scene(const std::string& scene, const std::string& solver, const std::string& duration = "3s") {
  const fs::path out = fs::temp_directory_path() / ("quakerail-paper-" + scene + "-" + solver);
  fs::remove_all(out);
  const quakerail::testing::CommandResult command = quakerail::testing::run_quakerail(
      "run " + quakerail::testing::source_path("scenes/" + scene + ".xml") + " --out " + out.string() +
      " --solver " + solver + " --quiet --set solver.duration=" + duration + " --set output.rate=100Hz");
  PaperRun r;
  r.exit_code = command.exit_code;
  r.output = command.output;
  std::ifstream summary(out / "summary.json");
  if (summary) r.summary = json::parse(summary);
  std::ifstream events(out / "events.csv");
  std::string line;
  std::getline(events, line);
  r.header = csv_cells(line);
  r.kind_column = r.column("kind");
  r.surface_column = r.column("surface");
  while (std::getline(events, line)) r.events.push_back(csv_cells(line));
  fs::remove_all(out);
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

/// What a run of one example is pinned to (docs/validation.md F).
struct Pinned {
  double derailment;         ///< s, wheelset 1: left wheel field side, right wheel gauge side in the same step
  double second_derailment;  ///< s, wheelset 2, the same wheels
  /// Per censor point C1…C4: first wall contact (s) and peak force to 3 s (tonf); −1: no contact.
  double contact[4], peak_tonf[4];
  const char* surface[4];  ///< the wall it strikes
};

void expect_pinned(const PaperRun& r, const std::string& example, const std::string& solver, const Pinned& p) {
  const std::string prefix = "F " + example + ", " + solver + ": ";
  // The first derailment: wheelset 1's left wheel to the field side (summary.json reports the climbing wheel)…
  const json& first = r.summary["first_derailment"];
  ASSERT_TRUE(first.is_object()) << r.output;
  EXPECT_EQ(first["car"], 1);
  EXPECT_EQ(first["wheelset"], 1);
  EXPECT_EQ(first["wheel"], "left");
  EXPECT_EQ(first["side"], "field");
  // Times to 1 ms (10 steps): a pinned event time moves by whole steps.
  expect_case({"F", prefix + "first derailment (wheelset 1)", p.derailment, first["time_s"].get<double>(), "s", 1e-3,
               false, Reference::Regression, kPinned, 5});
  // …and its right wheel to the gauge side in the same step; then wheelset 2 alike.
  const int wheelset = r.column("wheelset"), wheel = r.column("wheel"), side = r.column("side");
  ASSERT_GE(wheelset, 0);
  ASSERT_GE(wheel, 0);
  ASSERT_GE(side, 0);
  for (const char* ws : {"1", "2"}) {
    double left = -1.0, right = -1.0;
    for (const auto& e : r.events) {
      if (e[r.kind_column] != "derailment" || e[wheelset] != ws) continue;
      if (e[wheel] == "left" && left < 0) {
        left = std::stod(e[0]);
        EXPECT_EQ(e[side], "field") << ws;
      }
      if (e[wheel] == "right" && right < 0) {
        right = std::stod(e[0]);
        EXPECT_EQ(e[side], "gauge") << ws;
      }
    }
    EXPECT_GE(left, 0.0) << "wheelset " << ws;
    EXPECT_EQ(left, right) << "wheelset " << ws << ": both wheels in the same step";
    if (std::string(ws) == "2")
      expect_case({"F", prefix + "wheelset 2 derails", p.second_derailment, left, "s", 1e-3, false,
                   Reference::Regression, kPinned, 5});
  }
  // Each censor point: its first wall contact and the wall, its peak force to 3 s.
  const json& points = r.summary["body_contact"]["points"];
  ASSERT_EQ(points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const std::string name = "C" + std::to_string(i + 1);
    const std::vector<std::string> contact = r.first("body-contact", "body", name);
    if (p.contact[i] < 0) {
      EXPECT_TRUE(contact.empty()) << name << " touches a wall at " << contact[0] << " s";
      EXPECT_EQ(points[i]["contacts"], 0) << name;
      EXPECT_EQ(points[i]["max_force_N"].get<double>(), 0.0) << name;
      continue;
    }
    ASSERT_FALSE(contact.empty()) << name << " touches no wall";
    EXPECT_EQ(contact[r.surface_column], p.surface[i]) << name;
    EXPECT_EQ(points[i]["surface"], p.surface[i]) << name;
    expect_case({"F", prefix + name + " first wall contact (" + p.surface[i] + ")", p.contact[i],
                 std::stod(contact[0]), "s", 1e-3, false, Reference::Regression, kPinned, 5});
    // 1 %: the summary's tonf, which tracks the impact sequence step by step.
    expect_case({"F", prefix + name + " peak contact force to 3 s", p.peak_tonf[i],
                 points[i]["max_force_tonf"].get<double>(), "tonf", 0.01, true, Reference::Regression, kPinned, 4});
  }
}

// Example 1, both walls: after the derailment the car body strikes the left
// wall with C1 only (the paper: C3 on the right wall).
void example_1(const std::string& solver) {
  const PaperRun r = run_paper_scene("paper-example-1", solver);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "completed");
  ASSERT_TRUE(r.summary["derailed"].get<bool>());
  const double derailment = first_event(r, "derailment"), touch_down = first_event(r, "touch-down");
  const double wall = first_event(r, "body-contact");
  EXPECT_GT(derailment, 0.0);
  EXPECT_GE(touch_down, derailment);
  EXPECT_GT(wall, touch_down) << "the car body should strike a wall after the wheels have come off";
  expect_contact_summary(r);
  const char* left = "left-wall";
  if (solver == "bullet")
    expect_pinned(r, "ex. 1", solver, {1.7652, 1.8757, {2.1549, -1, -1, -1}, {28.81, 0, 0, 0}, {left, "", "", ""}});
  else
    expect_pinned(r, "ex. 1", solver, {1.7471, 1.8539, {2.1466, -1, -1, -1}, {33.81, 0, 0, 0}, {left, "", "", ""}});
}

// Example 2, the right wall leaning in: C3 and C4 strike it before the
// derailment, then C1 the left wall (the paper's order).
void example_2(const std::string& solver) {
  const PaperRun r = run_paper_scene("paper-example-2", solver);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "completed");
  ASSERT_TRUE(r.summary["derailed"].get<bool>());
  const double right = first_event(r, "body-contact", "right-wall");
  const double left = first_event(r, "body-contact", "left-wall");
  EXPECT_GT(right, 0.0);
  EXPECT_GT(left, right) << "paper §5.2: the right wall first, then the left";
  expect_contact_summary(r);
  const char *l = "left-wall", *rw = "right-wall";
  if (solver == "bullet")
    expect_pinned(r, "ex. 2", solver,
                  {1.7019, 1.7965, {2.0675, -1, 1.5460, 1.5872}, {41.91, 0, 6.115, 3.880}, {l, "", rw, rw}});
  else
    expect_pinned(r, "ex. 2", solver,
                  {1.6991, 1.7984, {2.0807, -1, 1.5450, 1.5879}, {42.07, 0, 5.225, 5.607}, {l, "", rw, rw}});
}

}  // namespace

TEST(PaperExamples, Example1SideWalls) {
  for (const char* solver : {"bullet", "newmark"}) {
    SCOPED_TRACE(solver);
    example_1(solver);
  }
}

TEST(PaperExamples, Example2LeaningRightWallIsStruckFirstThenTheLeft) {
  for (const char* solver : {"bullet", "newmark"}) {
    SCOPED_TRACE(solver);
    example_2(solver);
  }
}

// Example 1 on the 300 m flexible viaduct (200 modes, the walls' shells as Γ),
// Bullet, the whole scene (3.4 s): its derailments come earlier than on the
// stiff structure, on wheelset 2 first, the left wheel to the gauge side and
// the right to the field side in the same step, then wheelset 4 alike; then C2
// alone strikes the left wall.
TEST(PaperExamples, Example1OnTheViaduct) {
  const PaperRun r = run_paper_scene("paper-example-1-viaduct", "bullet", "3.4s");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const int kind = r.column("kind"), wheelset = r.column("wheelset"), wheel = r.column("wheel"), side = r.column("side");
  ASSERT_TRUE(kind >= 0 && wheelset >= 0 && wheel >= 0 && side >= 0);
  std::vector<std::vector<std::string>> derailments;
  for (const auto& e : r.events)
    if (e[kind] == "derailment") derailments.push_back(e);
  ASSERT_GE(derailments.size(), 4u) << "wheelsets 2 and 4, both wheels each";
  const char* expected[4][3] = {{"2", "left", "gauge"}, {"2", "right", "field"}, {"4", "left", "gauge"}, {"4", "right", "field"}};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(derailments[i][wheelset], expected[i][0]) << i;
    EXPECT_EQ(derailments[i][wheel], expected[i][1]) << i;
    EXPECT_EQ(derailments[i][side], expected[i][2]) << i;
  }
  EXPECT_EQ(derailments[0][0], derailments[1][0]) << "both wheels of wheelset 2 in the same step";
  const char* pinned = "pinned from 06e99b6";
  expect_case({"F-viaduct", "F ex. 1 on the 300 m viaduct, bullet: first derailment (wheelset 2)", 1.4742,
               std::stod(derailments[0][0]), "s", 1e-3, false, Reference::Regression, pinned, 5});
  expect_case({"F-viaduct", "F ex. 1 on the 300 m viaduct, bullet: wheelset 4 derails", 1.4839,
               std::stod(derailments[2][0]), "s", 1e-3, false, Reference::Regression, pinned, 5});
  // The car body: C2 alone meets a wall, the left one.
  EXPECT_LT(first_event(r, "body-contact", "right-wall"), 0.0);
  ASSERT_TRUE(r.summary.contains("body_contact")) << r.output;
  const json& points = r.summary["body_contact"]["points"];
  ASSERT_EQ(points.size(), 4u);
  for (size_t i : {0u, 2u, 3u}) EXPECT_EQ(points[i]["max_force_tonf"].get<double>(), 0.0) << points[i]["point"];
  expect_case({"F-viaduct", "F ex. 1 on the 300 m viaduct, bullet: C2 first wall contact (left-wall)", 2.236,
               first_event(r, "body-contact", "left-wall"), "s", 1e-3, false, Reference::Regression, pinned, 4});
  expect_case({"F-viaduct", "F ex. 1 on the 300 m viaduct, bullet: C2 peak contact force", 20.56,
               points[1]["max_force_tonf"].get<double>(), "tonf", 0.01, true, Reference::Regression, pinned, 4});
}

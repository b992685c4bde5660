// Study files (engine/study): reading, grids, ranges, random draws, the
// bisection plan, the table format, and the generated format reference.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "study/runner.hpp"
#include "study/study.hpp"
#include "study/table.hpp"

namespace qs = quakerail::study;
namespace fs = std::filesystem;

namespace {

const std::string kSource = QUAKERAIL_SOURCE_DIR;

/// Writes a study into a temporary directory beside a copy-free reference to the project's scenes.
std::string write_study(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / ("quakerail-study-unit-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".xml");
  std::ofstream(file) << "<?xml version=\"1.0\"?>\n<study name=\"" << name << "\">\n  <scene file=\"" << kSource
                      << "/scenes/paper-excitation-stiff.xml\"/>\n"
                      << body << "</study>\n";
  return file.string();
}

std::string error_of(const std::string& file) {
  try {
    qs::Study s = qs::read_study(file);
    qs::validate(s);
  } catch (const quakerail::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Study, GeneratedFormatDocumentIsUpToDate) {
  std::ifstream in(kSource + "/docs/study-format.md");
  ASSERT_TRUE(in) << "docs/study-format.md is missing: quakerail schema --study > docs/study-format.md";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), qs::study_format_markdown())
      << "docs/study-format.md is out of date: quakerail schema --study > docs/study-format.md";
}

TEST(Study, GridOfListAndRangeLastAxisFastest) {
  const qs::Study s = qs::read_study(write_study("grid",
      "  <parameter name=\"a\" path=\"excitation.lateral.sine.amplitude\" values=\"1 m/s^2, 0.1 g\"/>\n"
      "  <parameter name=\"f\" path=\"excitation.lateral.sine.frequency\" from=\"0.5 Hz\" to=\"1.5 Hz\" step=\"0.5 Hz\"/>\n"));
  ASSERT_EQ(qs::grid_size(s), 6);
  EXPECT_EQ(qs::parameter_columns(s), (std::vector<std::string>{"a", "f"}));
  EXPECT_EQ(qs::grid_values(s, 0), (std::vector<std::string>{"1", "0.5"}));
  EXPECT_EQ(qs::grid_values(s, 2), (std::vector<std::string>{"1", "1.5"}));
  EXPECT_EQ(qs::grid_values(s, 3), (std::vector<std::string>{"0.980665", "0.5"}));  // 0.1 g in SI
  EXPECT_EQ(s.metrics.front(), "derailed");
}

TEST(Study, LogRangeZipAndRandomDrawsAreDeterministic) {
  const std::string body =
      "  <parameter name=\"f\" path=\"excitation.lateral.sine.frequency\" from=\"0.3 Hz\" to=\"3 Hz\" count=\"3\" "
      "spacing=\"log\"/>\n"
      "  <zip>\n"
      "    <parameter name=\"w\" path=\"excitation.lateral.sine.waves\" values=\"3, 5\"/>\n"
      "    <parameter name=\"d\" path=\"solver.duration\" values=\"4 s, 6 s\"/>\n"
      "  </zip>\n"
      "  <random count=\"4\" seed=\"7\">\n"
      "    <uniform name=\"u\" path=\"train.speed\" min=\"200 km/h\" max=\"300 km/h\"/>\n"
      "    <normal name=\"n\" path=\"excitation.lateral.sine.phase\" mean=\"0 rad\" deviation=\"0.1 rad\"/>\n"
      "  </random>\n";
  const qs::Study s = qs::read_study(write_study("mixed", body));
  const qs::Study again = qs::read_study(write_study("mixed", body));
  ASSERT_EQ(qs::grid_size(s), 3 * 2 * 4);
  EXPECT_NEAR(std::stod(qs::grid_values(s, 8)[0]), std::sqrt(0.3 * 3.0), 1e-9);  // middle of the log range
  EXPECT_EQ(qs::grid_values(s, 4)[1], "5");
  EXPECT_EQ(qs::grid_values(s, 4)[2], "6");
  for (long g = 0; g < qs::grid_size(s); ++g) {
    EXPECT_EQ(qs::grid_values(s, g), qs::grid_values(again, g));
    const double speed = std::stod(qs::grid_values(s, g)[3]);
    EXPECT_GE(speed, 200 / 3.6);
    EXPECT_LT(speed, 300 / 3.6);
  }
  EXPECT_NE(qs::grid_values(s, 0)[3], qs::grid_values(s, 1)[3]);
  EXPECT_NO_THROW(qs::validate(s));
}

TEST(Study, BadInputNamesTheLine) {
  EXPECT_NE(error_of(write_study("p", "  <parameter path=\"excitation.lateral.sine.amplitud\" values=\"1\"/>\n"))
                .find("p.xml:4: error: <parameter> attribute 'path'"),
            std::string::npos);
  const std::string empty = error_of(write_study("e",
      "  <parameter path=\"solver.duration\" from=\"2 s\" to=\"1 s\" step=\"0.5 s\"/>\n"));
  EXPECT_NE(empty.find("e.xml:4: error:"), std::string::npos) << empty;
  EXPECT_NE(empty.find("empty range"), std::string::npos) << empty;
  const std::string unit = error_of(write_study("u", "  <parameter path=\"solver.duration\" values=\"2 m\"/>\n"));
  EXPECT_NE(unit.find("u.xml:4: error:"), std::string::npos) << unit;
  const std::string range = error_of(write_study("r", "  <parameter path=\"solver.time-step\" values=\"1 s\"/>\n"));
  EXPECT_NE(range.find("r.xml:4: error: parameter 'solver.time-step' = 1"), std::string::npos) << range;
  const std::string bracket = error_of(write_study("b",
      "  <search path=\"excitation.lateral.sine.amplitude\" lower=\"3 m/s^2\"\n"
      "          upper=\"2 m/s^2\" tolerance=\"0.1 m/s^2\"/>\n"));
  EXPECT_NE(bracket.find("b.xml:5: error: <search> attribute 'upper': empty bracket"), std::string::npos) << bracket;
  const std::string unknown = error_of(write_study("k", "  <sweep/>\n"));
  EXPECT_NE(unknown.find("k.xml:4: error: unknown element <sweep>"), std::string::npos) << unknown;
  const std::string set = error_of(write_study("s", "  <set path=\"solver.durations\" value=\"1 s\"/>\n"));
  EXPECT_NE(set.find("s.xml:4: error:"), std::string::npos) << set;
}

namespace {
// A stand-in for the simulation: derails above a threshold that depends on the grid point.
qs::RunRecord fake_run(const qs::RunSpec& spec, double threshold) {
  qs::RunRecord r;
  r.index = spec.index;
  r.values = spec.values;
  r.status = "completed";
  r.metrics = {std::stod(spec.values.back()) >= threshold ? "1" : "0"};
  return r;
}
}  // namespace

TEST(Study, BisectionNarrowsEveryBracketToTheTolerance) {
  const qs::Study s = qs::read_study(write_study("bisect",
      "  <parameter name=\"f\" path=\"excitation.lateral.sine.frequency\" values=\"1 Hz, 2 Hz\"/>\n"
      "  <search name=\"a\" path=\"excitation.lateral.sine.amplitude\" lower=\"0.5 m/s^2\" upper=\"10 m/s^2\" "
      "tolerance=\"0.05 m/s^2\"/>\n"));
  ASSERT_EQ(s.search->max_bisections, 8);  // 9.5 / 2^8 = 0.037 ≤ 0.05 < 9.5 / 2^7
  qs::Plan plan(s);
  std::vector<long> indices;
  while (!plan.done()) {
    std::vector<qs::RunSpec> batch;
    while (auto spec = plan.next()) batch.push_back(*spec);  // as many workers as there are runs
    ASSERT_FALSE(batch.empty());
    for (const auto& spec : batch) {
      indices.push_back(spec.index);
      plan.complete(fake_run(spec, spec.values[0] == "1" ? 3.72 : 6.1));
    }
  }
  const auto limits = plan.limits();
  ASSERT_EQ(limits.size(), 2u);
  for (const auto& l : limits) {
    EXPECT_EQ(l.status, "found");
    EXPECT_LE(l.upper - l.lower, 0.05 + 1e-12);
    EXPECT_EQ(l.runs, 10);
  }
  EXPECT_LT(limits[0].lower, 3.72);
  EXPECT_GE(limits[0].upper, 3.72);
  EXPECT_LT(limits[1].lower, 6.1);
  EXPECT_GE(limits[1].upper, 6.1);
  std::sort(indices.begin(), indices.end());
  EXPECT_EQ(indices.front(), 0);
  EXPECT_EQ(indices.back(), 10 + 9);  // grid point 1, last midpoint
}

TEST(Study, BracketThatDoesNotBracketIsAnErrorAtTheUpperBound) {
  const std::string file = write_study("nobracket",
      "  <search name=\"a\" path=\"excitation.lateral.sine.amplitude\" lower=\"0.5 m/s^2\"\n"
      "          upper=\"1 m/s^2\" tolerance=\"0.05 m/s^2\"/>\n");
  const qs::Study s = qs::read_study(file);
  qs::Plan plan(s);
  std::vector<qs::RunSpec> batch;
  while (auto spec = plan.next()) batch.push_back(*spec);
  ASSERT_EQ(batch.size(), 2u);  // the two bounds, nothing else before they are known
  for (const auto& spec : batch) plan.complete(fake_run(spec, 3.0));
  EXPECT_TRUE(plan.done());
  ASSERT_TRUE(plan.error().has_value());
  EXPECT_NE(std::string(plan.error()->what()).find("nobracket.xml:5: error: <search> attribute 'upper'"),
            std::string::npos)
      << plan.error()->what();
  EXPECT_FALSE(plan.next().has_value());
}

TEST(Study, CsvLinesRoundTripWithQuotes) {
  const std::vector<std::string> fields{"1", "a,b", "say \"x\"", "", "line\nbreak"};
  const std::string line = qs::csv_line(fields);
  ASSERT_EQ(line.back(), '\n');
  std::vector<std::string> back;
  ASSERT_TRUE(qs::parse_csv_line(line.substr(0, line.size() - 1), back));
  EXPECT_EQ(back[1], "a,b");
  EXPECT_EQ(back[2], "say \"x\"");
  EXPECT_EQ(back[3], "");
  EXPECT_EQ(back[4], "line break");
  EXPECT_FALSE(qs::parse_csv_line("1,\"open", back));
}

TEST(Study, TableDropsAPartialLastLineAndKeepsWholeRows) {
  const qs::Study s = qs::read_study(write_study("table",
      "  <parameter name=\"a\" path=\"excitation.lateral.sine.amplitude\" values=\"1 m/s^2, 2 m/s^2\"/>\n"));
  const fs::path dir = fs::temp_directory_path() / ("quakerail-study-unit-" + std::to_string(getpid())) / "table-out";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "table.csv").string();
  {
    qs::Table table(path, s);
    qs::RunRecord r{0, {"1"}, "completed", {"0", "", "1.5", "0.2", "0.01"}, 0.5, ""};
    table.append(r);
  }
  std::ofstream(path, std::ios::app) << "1,2,compl";  // a row cut by a kill
  qs::Table reopened(path, s);
  ASSERT_EQ(reopened.previous().size(), 1u);
  EXPECT_EQ(reopened.previous().at(0).metrics[2], "1.5");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("1,2,compl"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
  fs::remove_all(dir);
}

TEST(Study, ScanFindsTheSmallestDerailingValueWhenTheLimitIsNotMonotonic) {
  // Derails in [4.4, 5.2) and from 5.9 on, as the car does at 1.1 Hz.
  auto derails = [](double a) { return (a >= 4.4 && a < 5.2) || a >= 5.9; };
  auto search = [&](int scan) {
    const qs::Study s = qs::read_study(write_study("scan" + std::to_string(scan),
        "  <search name=\"a\" path=\"excitation.lateral.sine.amplitude\" lower=\"0.5 m/s^2\" upper=\"7.5 m/s^2\" "
        "tolerance=\"0.05 m/s^2\" scan=\"" + std::to_string(scan) + "\"/>\n"));
    qs::Plan plan(s);
    while (!plan.done()) {
      std::vector<qs::RunSpec> batch;
      while (auto spec = plan.next()) batch.push_back(*spec);
      EXPECT_FALSE(batch.empty());
      if (batch.empty()) break;
      for (const auto& spec : batch) {
        qs::RunRecord r{spec.index, spec.values, "completed", {derails(std::stod(spec.values.back())) ? "1" : "0"}, 0, ""};
        plan.complete(r);
      }
    }
    return plan.limits().at(0);
  };
  const qs::Limit plain = search(0), scanned = search(13);
  EXPECT_GT(plain.lower, 5.2);  // bisection alone jumps over the lower window
  EXPECT_EQ(scanned.status, "found");
  EXPECT_LT(scanned.lower, 4.4);
  EXPECT_GE(scanned.upper, 4.4);
  EXPECT_LE(scanned.upper - scanned.lower, 0.05 + 1e-12);
  EXPECT_EQ(scanned.runs, 2 + 13 + 4);  // bounds, scan, 0.5 → 0.03125 in four halvings
}

TEST(Study, FilesAreResolvedAgainstTheStudyFileAndMustExist) {
  const std::string dir = fs::path(write_study("files-probe", "")).parent_path().string();
  std::ofstream(dir + "/a.dat") << "0 0\n0.01 0.1\n";
  std::ofstream(dir + "/b.dat") << "0 0\n0.01 0.2\n";
  const qs::Study s = qs::read_study(write_study("files",
      "  <parameter name=\"record\" path=\"excitation.lateral.record.file\" files=\"a.dat, b.dat\"/>\n"));
  ASSERT_EQ(qs::grid_size(s), 2);
  EXPECT_EQ(qs::grid_values(s, 1)[0], (fs::path(dir) / "b.dat").string());
  const std::string missing = error_of(write_study("nofile",
      "  <parameter path=\"excitation.lateral.record.file\" files=\"a.dat, c.dat\"/>\n"));
  EXPECT_NE(missing.find("nofile.xml:4: error: <parameter> attribute 'files': file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("c.dat' not found"), std::string::npos) << missing;
}

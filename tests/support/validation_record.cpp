#include "support/validation_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace quakerail::testing {

namespace {

const char* reference_name(Reference r) {
  switch (r) {
    case Reference::ClosedForm: return "closed form";
    case Reference::Published: return "published";
    case Reference::PeerCode: return "peer code";
    case Reference::CrossCheck: return "cross-check";
    case Reference::Regression: return "regression";
  }
  return "?";
}

std::string current_test_name() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return info ? std::string(info->test_suite_name()) + "." + info->name() : "outside a test";
}

}  // namespace

bool expect_case(const ValidationCase& c) {
  const double error = c.obtained - c.expected;
  const double allowed = c.relative ? c.tolerance * std::abs(c.expected) : c.tolerance;
  const bool passed = std::isfinite(c.obtained) && std::abs(error) <= allowed;
  EXPECT_TRUE(passed) << c.table << " / " << c.id << ": obtained " << c.obtained << ' ' << c.unit << ", expected "
                      << c.expected << ' ' << c.unit << " ± " << allowed << ' ' << c.unit << " ("
                      << reference_name(c.reference) << ": " << c.source << ")";
  EXPECT_FALSE(c.table.empty() || c.id.empty() || c.source.empty()) << "a validation case names its table, row and source";

  const char* directory = std::getenv("QUAKERAIL_VALIDATION_RECORDS");
  if (!directory || !*directory) return passed;  // run outside ctest: checked, not recorded
  const std::string test = current_test_name();
  std::filesystem::create_directories(directory);
  std::ofstream out(std::filesystem::path(directory) / (test + ".jsonl"), std::ios::app);
  EXPECT_TRUE(out) << "cannot write the validation records in " << directory;
  nlohmann::json row = {{"table", c.table},
                        {"case", c.id},
                        {"expected", c.expected},
                        {"obtained", std::isfinite(c.obtained) ? nlohmann::json(c.obtained) : nlohmann::json(nullptr)},
                        {"error", std::isfinite(error) ? nlohmann::json(error) : nlohmann::json(nullptr)},
                        {"relative_error", c.expected != 0.0 && std::isfinite(error)
                                               ? nlohmann::json(error / std::abs(c.expected))
                                               : nlohmann::json(nullptr)},
                        {"unit", c.unit},
                        {"tolerance", c.tolerance},
                        {"relative", c.relative},
                        {"reference", reference_name(c.reference)},
                        {"source", c.source},
                        {"digits", c.digits},
                        {"passed", passed},
                        {"test", test}};
  out << row.dump() << '\n';
  return passed;
}

}  // namespace quakerail::testing

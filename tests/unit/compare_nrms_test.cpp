// The arithmetic of `quakerail compare` (engine/compare) on synthetic
// histories: the NRMS of a sine against a phase-shifted sine in closed form,
// the window at the first derailment, and a comparison of nothing, which
// must not pass for agreement.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/comparison.hpp"

namespace qs = quakerail::solver;
namespace cmp = quakerail::compare;

namespace {

constexpr double kDt = 1e-3;  // s, output step
constexpr int kRows = 2000;   // 0 … 1.999 s: two whole periods at 1 Hz

/// time, car1.carbody.y = A·sin(2π t + phase), car1.carbody.z = constant,
/// car1.wheelset1.y = A·sin(2π t + phase_ws).
qs::TimeHistory history(double amplitude, double phase, double phase_ws, double z) {
  qs::TimeHistory h({{"time", "s"}, {"car1.carbody.y", "m"}, {"car1.carbody.z", "m"}, {"car1.wheelset1.y", "m"}},
                    kRows);
  for (int k = 0; k < kRows; ++k) {
    const double t = kDt * k;
    double* row = h.append_row();
    row[0] = t;
    row[1] = amplitude * std::sin(2 * M_PI * t + phase);
    row[2] = z;
    row[3] = amplitude * std::sin(2 * M_PI * t + phase_ws);
  }
  return h;
}

const cmp::ChannelDifference* channel(const cmp::Comparison& c, const std::string& name) {
  for (const auto& d : c.channels)
    if (d.channel == name) return &d;
  return nullptr;
}

}  // namespace

// b − a = 2A·sin(φ/2)·cos(2πt + φ/2): over whole periods its RMS is
// √2·A·|sin(φ/2)|, and the reference's peak to peak is 2A (its peaks fall on
// samples), so NRMS = |sin(φ/2)|/√2.
TEST(CompareNrms, ShiftedSineHasTheClosedFormNrms) {
  const double A = 0.01, phi_body = 0.1, phi_ws = 0.3;
  const qs::TimeHistory a = history(A, 0.0, 0.0, 0.5), b = history(A, phi_body, phi_ws, 0.5);
  const cmp::Comparison c = cmp::compare_histories(a, {}, b, {}, "a", "b");
  EXPECT_NEAR(c.window_end, kDt * (kRows - 1), 1e-12);
  const cmp::ChannelDifference* body = channel(c, "car1.carbody.y");
  ASSERT_NE(body, nullptr);
  EXPECT_NEAR(body->range, 2 * A, 1e-15);
  EXPECT_NEAR(body->rms_difference, std::sqrt(2.0) * A * std::sin(phi_body / 2), 1e-14);
  EXPECT_NEAR(body->nrms, std::sin(phi_body / 2) / std::sqrt(2.0), 1e-12);
  // The largest sampled |b − a| is within one sample's phase of 2A·sin(φ/2).
  EXPECT_NEAR(body->peak_difference, 2 * A * std::sin(phi_body / 2), 2 * A * std::sin(phi_body / 2) * 2e-5);
  // The worst lateral NRMS is the wheelset's larger shift, over both .y channels.
  const cmp::WorstNrms lateral = cmp::worst_nrms_of(c, ".y");
  EXPECT_EQ(lateral.channels, 2);
  EXPECT_NEAR(lateral.value, std::sin(phi_ws / 2) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(cmp::worst_nrms(c, ".y"), lateral.value);
}

// A derailment at 1 s ends the window there: before it one whole period
// (the closed form again, over 0 … 1 s inclusive), after it the rest.
TEST(CompareNrms, WindowEndsAtTheFirstDerailment) {
  const double A = 0.02, phi = 0.2;
  const qs::TimeHistory a = history(A, 0.0, 0.0, 0.0), b = history(A, phi, phi, 0.0);
  qs::Event derailment;
  derailment.time = 1.0;
  derailment.kind = qs::EventKind::Derailment;
  derailment.car = 1;
  derailment.wheelset = 1;
  derailment.wheel = "left";
  derailment.side = "field";
  const cmp::Comparison c = cmp::compare_histories(a, {derailment}, b, {}, "a", "b");
  EXPECT_DOUBLE_EQ(c.window_end, 1.0);
  EXPECT_DOUBLE_EQ(c.derailment_a, 1.0);
  EXPECT_LT(c.derailment_b, 0.0);
  const cmp::ChannelDifference* body = channel(c, "car1.carbody.y");
  ASSERT_NE(body, nullptr);
  // 1001 samples: one whole period of 1000 and the sample at t = 1 s, where
  // (b − a)² = (A·sin φ)².
  const double whole = 2 * A * A * std::sin(phi / 2) * std::sin(phi / 2) * 1000;
  const double rms = std::sqrt((whole + std::pow(A * std::sin(phi), 2)) / 1001);
  EXPECT_NEAR(body->nrms, rms / (2 * A), 1e-12);
  // After the window: 999 samples from 1.001 s, again nearly one period.
  EXPECT_NEAR(body->nrms_after, std::sin(phi / 2) / std::sqrt(2.0), 2e-3 * std::sin(phi / 2));
}

// Nothing to compare: a still reference gets no NRMS, a suffix no channel
// has none either, and both give NaN with no channel counted, so that a test
// asserting `worst < bound` on them fails; compare.json says null and 0.
TEST(CompareNrms, NothingToCompareIsNotAgreement) {
  const qs::TimeHistory a = history(0.01, 0.0, 0.0, 0.5), b = history(0.01, 0.1, 0.1, 0.7);
  const cmp::Comparison c = cmp::compare_histories(a, {}, b, {}, "a", "b");
  const cmp::ChannelDifference* z = channel(c, "car1.carbody.z");
  ASSERT_NE(z, nullptr);
  EXPECT_LT(z->nrms, 0.0);  // the reference does not move
  EXPECT_NEAR(z->rms_difference, 0.2, 1e-12);
  for (const char* suffix : {".z", ".roll", ".lateral-force", ".uy"}) {
    const cmp::WorstNrms w = cmp::worst_nrms_of(c, suffix);
    EXPECT_EQ(w.channels, 0) << suffix;
    EXPECT_TRUE(std::isnan(w.value)) << suffix;
    EXPECT_TRUE(std::isnan(cmp::worst_nrms(c, suffix))) << suffix;
    EXPECT_FALSE(cmp::worst_nrms(c, suffix) < 0.02) << suffix;
  }
  const nlohmann::json j = nlohmann::json::parse(cmp::comparison_json(c));
  EXPECT_TRUE(j["worst_nrms"]["vertical"].is_null());
  EXPECT_EQ(j["worst_nrms_channels"]["vertical"], 0);
  EXPECT_EQ(j["worst_nrms_channels"]["lateral"], 2);
  EXPECT_TRUE(j["worst_nrms"]["lateral"].is_number());
  // No sample after the window (no derailment): nothing compared there either.
  EXPECT_EQ(j["worst_nrms_after_window_channels"]["lateral"], 0);
  EXPECT_TRUE(j["worst_nrms_after_window"]["lateral"].is_null());
}

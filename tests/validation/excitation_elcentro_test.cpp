// docs/validation.md E1: the El Centro 1940 N–S record (Peknold version, 0.02 s, g).
// The reader must return exactly the file's values; the elastic response
// spectrum computed from them is compared with the values printed in
// Chopra, Dynamics of Structures (4th/5th ed.), §6.4 and Fig. 6.4.1, for the
// same ground motion (Chopra's Appendix 6 digitisation).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/constants.hpp"
#include "excitation/ground_motion.hpp"
#include "excitation/records.hpp"
#include "excitation/response_spectrum.hpp"
#include "support/validation_record.hpp"

using namespace quakerail;
using namespace quakerail::excitation;

namespace {
using quakerail::testing::expect_case;
using quakerail::testing::Reference;
const std::string kElCentro = std::string(QUAKERAIL_SHARED_DATA) + "/ground-motion/elcentro-1940-ns.dat";
constexpr double kInch = 0.0254;  // m
}  // namespace

TEST(ExcitationElCentro, ReaderHonoursTheHeaderCount) {
  const RecordSamples samples = read_record_samples(kElCentro, RecordOptions{});
  EXPECT_EQ(samples.format, RecordFormat::SingleColumn);
  EXPECT_EQ(samples.header_count, 1559);
  EXPECT_DOUBLE_EQ(samples.step, 0.02);
  EXPECT_DOUBLE_EQ(samples.unit_to_si, kStandardGravity);  // "The units are (g)"
  expect_case({"E1", "E1 El Centro 1940 NS, values read (header count honoured)", 1559.0,
               static_cast<double>(samples.values.size()), "", 0.0, false, Reference::Published,
               "the record file's header: 1559 points at 0.02 s", 5});
  ASSERT_EQ(samples.values.size(), 1559u);
  // First and last values of the file (last honoured: the 1559th, 0.00000; the
  // one before it is −0.00006).
  EXPECT_DOUBLE_EQ(samples.values.front(), 0.00630 * kStandardGravity);
  EXPECT_DOUBLE_EQ(samples.values[1557], -0.00006 * kStandardGravity);
  EXPECT_DOUBLE_EQ(samples.values.back(), 0.0);
  // Peak |a| = 0.31882 g: the 102nd value, −0.31882 g at t = 2.02 s.
  double peak = 0.0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < samples.values.size(); ++i)
    if (std::abs(samples.values[i]) > peak) peak = std::abs(samples.values[i]), at = i;
  expect_case({"E1", "E1 peak acceleration (absolute)", 0.31882, peak / kStandardGravity, "g", 0.0, false, Reference::Published,
               "the record file: sample 102, -0.31882 g", 5});
  expect_case({"E1", "E1 time of the peak", 2.02, static_cast<double>(at) * samples.step, "s", 1e-12, false,
               Reference::Published, "the record file: sample 102 at 0.02 s", 4});

  const AccelerationHistory history = read_record(kElCentro, RecordOptions{});
  EXPECT_DOUBLE_EQ(history.peak(), 0.31882 * kStandardGravity);
  EXPECT_NEAR(history.end_time(), 1558 * 0.02, 1e-9);
  EXPECT_NEAR(history(2.02), -0.31882 * kStandardGravity, 1e-12);
  EXPECT_DOUBLE_EQ(samples.values[101], -0.31882 * kStandardGravity);
  EXPECT_NEAR(history(0.01), 0.5 * (0.00630 + 0.00364) * kStandardGravity, 1e-12);
}

TEST(ExcitationElCentro, ReaderWithoutTheHeaderCountKeepsThePaddingZero) {
  RecordOptions options;
  options.honour_header_count = false;
  const RecordSamples samples = read_record_samples(kElCentro, options);
  expect_case({"E1", "E1 values read (header count not honoured)", 1560.0,
               static_cast<double>(samples.values.size()), "", 0.0, false, Reference::Published,
               "the record file: 195 rows of 8, the last value padding", 5});
  ASSERT_EQ(samples.values.size(), 1560u);
  EXPECT_DOUBLE_EQ(samples.values[1558], 0.0);
  EXPECT_DOUBLE_EQ(samples.values[1559], 0.0);
  EXPECT_NEAR(read_record(kElCentro, options).end_time(), 1559 * 0.02, 1e-9);
}

TEST(ExcitationElCentro, ResponseSpectrumMatchesChopra) {
  const RecordSamples record = read_record_samples(kElCentro, RecordOptions{});
  // Chopra §6.4 / Fig. 6.4.1 print the peak deformation of 2 %-damped systems
  // under this motion: D = 2.67 in (T = 0.5 s), 5.97 in (1 s), 7.47 in (2 s).
  // These are printed numbers (3 significant figures), not read off a graph.
  // Tolerance 3 %: the textbook's digitisation of the record (Appendix 6) and
  // this file (Peknold version) are different copies of the same accelerogram.
  struct Case {
    double period, chopra_inches;
  };
  for (const Case c : {Case{0.5, 2.67}, Case{1.0, 5.97}, Case{2.0, 7.47}}) {
    const SpectralResponse r = spectral_response(record.values, record.step, c.period, 0.02);
    char id[80];
    std::snprintf(id, sizeof id, "E1 Chopra, D at zeta = 2 %%, T = %.1f s", c.period);
    expect_case({"E1", id, c.chopra_inches, r.peak_deformation / kInch, "in", 0.03, true, Reference::Published,
                 "Chopra, Dynamics of Structures, §6.4 (another digitisation of the record)", 4});
  }
}

namespace {

struct ReferencePoint {
  double damping, period, peak_deformation, pseudo_acceleration_g, substep;
};

// The spectrum by tests/validation/elcentro_spectrum_reference.py (NumPy/SciPy),
// an implementation independent of engine/excitation.
std::vector<ReferencePoint> reference_spectrum(const std::vector<double>& periods,
                                               const std::vector<double>& dampings, std::string& error) {
  const std::string script = std::string(QUAKERAIL_SOURCE_DIR) + "/tests/validation/elcentro_spectrum_reference.py";
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string command = python + " \"" + script + "\" \"" + kElCentro + "\"";
  for (double t : periods) command += " " + std::to_string(t);
  command += " --damping";
  for (double z : dampings) command += " " + std::to_string(z);
  command += " 2>&1";
  std::vector<ReferencePoint> points;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    error = "could not start " + python;
    return points;
  }
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  if (status != 0) {
    error = "'" + command + "' failed (Python 3 with NumPy and SciPy is needed):\n" + output;
    return points;
  }
  std::istringstream lines(output);
  ReferencePoint p;
  while (lines >> p.damping >> p.period >> p.peak_deformation >> p.pseudo_acceleration_g >> p.substep)
    points.push_back(p);
  if (points.size() != periods.size() * dampings.size()) error = "unexpected output:\n" + output;
  return points;
}

}  // namespace

// The pseudo-acceleration spectrum A = ω²·max|u| at 2, 5 and 10 % damping
// against the independent implementation. Both integrate the same recurrence
// exactly (the record linear between samples), so they differ only in where
// the peak is sought: every h ≤ T/100 here, every T/2000 in the reference.
// Between samples |u| falls short of its peak by at most h²·max|ü|/8, with
// |ü| ≤ max|ü + a_g| + max|a_g|: that bound (both codes' h) is the tolerance.
TEST(ExcitationElCentro, ElasticSpectrumAgainstAnIndependentImplementation) {
  const std::vector<double> periods = {0.1, 0.3, 0.5, 1.0, 2.0, 3.0}, dampings = {0.02, 0.05, 0.10};
  std::string error;
  const std::vector<ReferencePoint> reference = reference_spectrum(periods, dampings, error);
  ASSERT_TRUE(error.empty()) << error;
  const RecordSamples record = read_record_samples(kElCentro, RecordOptions{});
  const double pga = 0.31882 * kStandardGravity;
  for (const ReferencePoint& p : reference) {
    const SpectralResponse r = spectral_response(record.values, record.step, p.period, p.damping);
    const double h = record.step / std::ceil(record.step / (p.period / 100.0));
    const double bound =
        (h * h + p.substep * p.substep) * (r.peak_total_acceleration + pga) / (8.0 * p.peak_deformation);
    char id[80];
    std::snprintf(id, sizeof id, "E1 A, zeta = %.0f %%, T = %.1f s", 100.0 * p.damping, p.period);
    expect_case({"E1", id, p.pseudo_acceleration_g, r.pseudo_acceleration / kStandardGravity, "g", bound + 1e-8,
                 true, Reference::PeerCode,
                 "tests/validation/elcentro_spectrum_reference.py (Nigam & Jennings 1969, SciPy)", 5});
  }
}

#pragma once
// Earthquake input (MODEL.md §8): base acceleration histories in the lateral
// and vertical directions of the track frame. Vehicle and structure
// coordinates are relative to the ground; the acceleration enters as the
// inertial load −m·ι·ü_g, so no record is ever integrated to displacement.
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace quakerail::excitation {

/// A base acceleration history a(t) in m/s^2, zero outside its support.
/// Evaluation is allocation-free and thread-safe (const).
class AccelerationHistory {
 public:
  AccelerationHistory();  ///< a(t) = 0
  double operator()(double t) const;
  /// Time after which a(t) is zero for good (s); 0 for the null history.
  double end_time() const;
  /// Largest |a| (m/s^2).
  double peak() const;
  /// A short description for summaries ("sine 1 Hz, 3.8 m/s^2, 5 waves").
  const std::string& description() const;

  struct Impl;  // defined in the .cpp
  explicit AccelerationHistory(std::shared_ptr<const Impl> impl);

 private:
  std::shared_ptr<const Impl> impl_;
};

/// A(t) = amplitude·sin(2π f (t − start) + phase) for start ≤ t ≤ start + waves/f.
AccelerationHistory make_sine(double frequency, double amplitude, double waves, double start = 0.0,
                              double phase = 0.0);

enum class RecordFormat {
  Automatic,      ///< detected from the contents (PEER header, step header, two columns)
  TwoColumn,      ///< "t a" per line
  SingleColumn,   ///< values only, step given by a header line ("... at 0.02 sec") or by `step`
  PeerAt2,        ///< PEER NGA .AT2 (NPTS=…, DT=… header; values in g)
};

struct RecordOptions {
  RecordFormat format = RecordFormat::Automatic;
  /// Factor from the file's unit to m/s^2 (9.80665 for g). 0 = from the file
  /// where the format says (AT2: g), else an InputError asks for it.
  double unit_to_si = 0.0;
  double scale = 1.0;   ///< extra multiplier
  double start = 0.0;   ///< s, time at which the record's first sample applies
  double step = 0.0;    ///< s, sample step when the file gives none (SingleColumn)
  /// Honour a point count stated in the header ("1559 points") by reading
  /// exactly that many values (extra values, e.g. a padding zero, are ignored).
  bool honour_header_count = true;
};

/// Reads an acceleration record; linear interpolation between samples.
/// Bad input throws InputError with file and line.
AccelerationHistory read_record(const std::string& path, const RecordOptions& options);

/// The samples of a record as read (for tests and summaries).
struct RecordSamples {
  double step = 0.0;
  std::vector<double> values;  ///< m/s^2 after unit and scale
  int header_count = -1;       ///< point count stated in the header, −1 if none
};
RecordSamples read_record_samples(const std::string& path, const RecordOptions& options);

/// Base excitation of a scene: one history per direction.
struct GroundMotion {
  AccelerationHistory lateral;   ///< ÿ_g (m/s^2), track-frame y (left positive)
  AccelerationHistory vertical;  ///< z̈_g (m/s^2), up positive
};

}  // namespace quakerail::excitation

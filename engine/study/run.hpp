#pragma once
// One run of a study, in process: the base scene with the run's overrides,
// compiled into its own Model and simulated, reduced to a table row.
#include <string>
#include <vector>

#include "study/study.hpp"

namespace quakerail::study {

struct RunSpec {
  long index = 0;                   ///< row of the table; fixes the order
  std::vector<std::string> values;  ///< override text per parameter column
};

struct RunRecord {
  long index = 0;
  std::vector<std::string> values;   ///< parameter columns
  std::string status;                ///< completed | failed
  std::vector<std::string> metrics;  ///< per Study::metrics, formatted
  double wall_time = 0.0;            ///< s, the only column that may differ between two runs of a study
  std::string error;                 ///< failure message (empty when completed)
  bool derailed() const { return !metrics.empty() && metrics[0] == "1"; }
};

/// Runs one study run. Never throws for a failing run: a scene that does not
/// compile or a simulation that fails gives status "failed" with its message.
RunRecord execute(const Study& study, const RunSpec& spec);

/// Text forms for passing runs between MPI ranks.
std::string to_json(const RunSpec& spec);
std::string to_json(const RunRecord& record);
RunSpec spec_from_json(const std::string& text);
RunRecord record_from_json(const std::string& text);

}  // namespace quakerail::study

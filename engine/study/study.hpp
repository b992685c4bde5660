#pragma once
// A study: many runs of one base scene that differ by `--set` overrides
// (lists, ranges, grids, seeded random draws, record files), the metrics
// collected per run, and optionally a bisection search of a critical value
// (e.g. the derailment-limit amplitude per frequency). The study file is read
// with the scene reader's machinery (engine/scene) against its own schema, so
// it has the same units, ranges and file:line diagnostics; `quakerail schema
// --study` prints docs/study-format.md from it.
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "scene/document.hpp"
#include "scene/schema.hpp"

namespace quakerail::study {

/// One axis of the grid: one or more scene paths varied together (a
/// <parameter>, a <zip> of them, or the draws of a <random>).
struct Axis {
  std::vector<std::string> names;                ///< table column per path
  std::vector<std::string> paths;                ///< `--set` path per column
  std::vector<std::vector<std::string>> points;  ///< points[k][p]: override text of path p at point k
  SourceLocation where;
};

/// Bisection of one scene value (e.g. the sine amplitude) between a lower
/// bound that does not derail and an upper bound that does.
struct Search {
  std::string name, path;
  double lower = 0.0, upper = 0.0, tolerance = 0.0;  ///< SI
  std::string unit;                                  ///< SI unit of the value, for columns
  SourceLocation where, lower_where, upper_where;
  int scan = 0;            ///< evenly spaced values tried between the bounds before bisecting
  int max_bisections = 0;  ///< halvings until the bracket is ≤ tolerance
};

struct Study {
  std::string file;         ///< the study file
  std::string name, description;
  std::string scene_file;   ///< the base scene, resolved
  std::vector<scene::Override> fixed;  ///< <set> elements, then the command line's --set
  std::vector<SourceLocation> fixed_where;  ///< where each came from
  std::vector<Axis> axes;   ///< combined as a grid, the first axis outermost
  std::optional<Search> search;
  std::vector<std::string> metrics;  ///< metric names, "derailed" always first
  bool stop_at_first_derailment = false;
  double settle_time = -1.0;  ///< s after the excitation ends at which a run stops; < 0: full duration
};

/// The study schema (root <study>) and its reference page (docs/study-format.md).
const std::vector<scene::ElementSpec>& study_schema();
std::string study_format_markdown();

/// The metrics a study can collect per run, with their unit and meaning.
struct MetricInfo {
  std::string_view name, unit, doc;
};
const std::vector<MetricInfo>& metric_catalogue();

/// Reads a study file; `extra` overrides (command-line --set) apply to the base
/// scene of every run. Throws InputError (file:line) for any bad input.
Study read_study(const std::string& path, const std::vector<scene::Override>& extra = {});

/// Number of grid points (product of the axes' sizes; 1 without axes).
long grid_size(const Study& study);
/// The parameter columns of the table: the axes' names, then the search's.
std::vector<std::string> parameter_columns(const Study& study);
/// The grid point `g`: override text per axis path, in column order.
std::vector<std::string> grid_values(const Study& study, long g);
/// The scene paths in column order (axes, then the search).
std::vector<std::string> parameter_paths(const Study& study);

/// Reads the base scene with every grid point's overrides (and the search's
/// bounds), so that a wrong path or value is reported at its line in the
/// study file before any run starts. Throws InputError.
void validate(const Study& study);

/// Number formatting of every value the study writes (table, overrides).
std::string format_number(double value);

}  // namespace quakerail::study

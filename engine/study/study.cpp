#include "study/study.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/units.hpp"
#include "scene/schema_builders.hpp"
#include "solver/model.hpp"

namespace quakerail::study {
namespace fs = std::filesystem;
using scene::AttributeSpec;
using scene::ElementSpec;
using scene::ValueType;
using scene::spec::boolean;
using scene::spec::choice;
using scene::spec::integer;
using scene::spec::text;
namespace spec = scene::spec;

namespace {

/// A file the study names, relative to the study file.
AttributeSpec file(std::string_view name, std::string_view doc) { return spec::path(name, doc, true); }
/// A time ≥ 0 that may be left out.
AttributeSpec optional_time(std::string_view name, std::string_view doc) {
  return spec::quantity(name, dim::time, "", doc, 0.0);
}

constexpr std::string_view kValueDoc =
    " Values carry the unit of the scene attribute the path names (e.g. `0.3 Hz`, `2.5 m/s^2`).";

std::vector<ElementSpec> build_schema() {
  std::vector<ElementSpec> s;
  s.push_back({"study",
               "Many runs of one base scene. The <parameter>, <zip> and <random> axes combine as a grid (the "
               "first axis outermost); with a <search>, every grid point gets a bisection of the searched "
               "value instead of a single run.",
               {text("name", "", "Name of the study, used in the summary."), text("description", "", "Free text.")},
               {{"scene", 1, 1},
                {"set", 0, -1},
                {"parameter", 0, -1},
                {"zip", 0, -1},
                {"random", 0, -1},
                {"search", 0, 1},
                {"metrics", 0, 1},
                {"stop", 0, 1}}});
  s.push_back({"include",
               "Replaced by the root element of another file (path relative to this file), as in scenes.",
               {file("file", "The file to include.")},
               {}});
  s.push_back({"scene", "The base scene every run starts from.", {file("file", "Scene file (relative to the study file).")}, {}});
  s.push_back({"set",
               "A fixed override of the base scene for every run, like `quakerail run --set PATH=VALUE`.",
               {text("path", "", "Scene path, e.g. `solver.duration`.", true),
                text("value", "", "Value as written in a scene, e.g. `20 s`.", true)},
               {}});
  s.push_back(
      {"parameter",
       "One scene value varied over a list (`values`), a range (`from`, `to` and `count` or `step`) or a list of "
       "files (`files`, relative to the study file, e.g. acceleration records). Exactly one of the three.",
       {text("path", "", "Scene path, e.g. `excitation.lateral.sine.frequency` (see docs/scene-format.md).", true),
        text("name", "", "Column name in the table (default: the path)."),
        text("values", "", "Comma-separated list of values."),
        text("from", "", "First value of a range."),
        text("to", "", "Last value of a range (inclusive)."),
        integer("count", "0", "Number of values from `from` to `to` (0: use `step`).", 0, 1e6),
        text("step", "", "Increment of a range (instead of `count`)."),
        choice("spacing", "linear|log", "linear", "Spacing of a range with `count`: linear or logarithmic."),
        text("files", "", "Comma-separated list of files (relative to the study file).")},
       {}});
  s.push_back({"zip",
               "Parameters varied together (one axis): the k-th run takes the k-th value of each. They must "
               "have the same number of values.",
               {},
               {{"parameter", 2, -1}}});
  s.push_back({"random",
               "`count` seeded random draws (one axis): each draw takes one value of every <uniform> and "
               "<normal> inside. The same seed gives the same draws on every machine (own generator, "
               "SplitMix64).",
               {integer("count", "", "Number of draws.", 1, 1e6), integer("seed", "1", "Seed.", 0, 9.2e18)},
               {{"uniform", 0, -1}, {"normal", 0, -1}}});
  s.push_back({"uniform",
               std::string_view("A value drawn uniformly from [min, max)."),
               {text("path", "", "Scene path.", true), text("name", "", "Column name (default: the path)."),
                text("min", "", "Lower bound.", true), text("max", "", "Upper bound.", true)},
               {}});
  s.push_back({"normal",
               "A value drawn from a normal distribution (Box–Muller).",
               {text("path", "", "Scene path.", true), text("name", "", "Column name (default: the path)."),
                text("mean", "", "Mean.", true), text("deviation", "", "Standard deviation.", true)},
               {}});
  s.push_back(
      {"search",
       "Bisection of one scene value per grid point: the smallest value that derails. Runs `lower` and `upper` "
       "first (every grid point), checks that `upper` derails and `lower` does not (an error at this element's "
       "line otherwise), then halves the bracket until it is no wider than `tolerance`. The critical value "
       "reported is the bracket's midpoint. Bisection alone assumes that derailment is monotonic in the value; "
       "with `scan`, the bisection starts below the smallest scanned value that derails.",
       {text("path", "", "Scene path, e.g. `excitation.lateral.sine.amplitude`.", true),
        text("name", "", "Column name (default: the path)."),
        text("lower", "", "Lower bound: expected not to derail.", true),
        text("upper", "", "Upper bound: expected to derail.", true),
        text("tolerance", "", "Width of the final bracket.", true),
        integer("scan", "0",
                "After the bounds, try this many evenly spaced values between them (in parallel) and bisect "
                "below the smallest that derails: a guard against a limit that is not monotonic in the value.",
                0, 1000)},
       {}});
  s.push_back({"metrics",
               "What to record per run (table columns). `derailed` is always recorded.",
               {text("list", "derailed first-derailment-time peak-derailment-coefficient peak-unloading-ratio peak-d_y",
                     "Space-separated metric names (the table below).")},
               {}});
  s.push_back({"stop",
               "When a run may end before the scene's duration.",
               {boolean("first-derailment", "false",
                        "End a run at its first derailment (when only whether and when matter: bisection)."),
                optional_time("after-excitation",
                              "End a run this long after the excitation ends (none: at the scene's duration).")},
               {}});
  return s;
}

// Scene path → the scene attribute it names (for its type and unit).
const AttributeSpec& target_attribute(const std::string& path, const scene::Node& node, std::string_view attribute) {
  const std::vector<std::string> parts = scene::split_override_path(path);
  if (parts.size() < 2)
    throw node.error(attribute, "path '" + path + "' names no attribute: expected ELEMENT.….ATTRIBUTE, e.g. "
                                "excitation.lateral.sine.amplitude");
  std::string element = parts[parts.size() - 2];
  if (const auto open = element.find('['); open != std::string::npos) element = element.substr(0, open);
  const ElementSpec* spec = scene::find_element(element);
  if (!spec) throw node.error(attribute, "path '" + path + "': the scene format has no element <" + element + ">");
  const AttributeSpec* a = spec->find_attribute(parts.back());
  if (!a) {
    std::string known;
    for (const auto& k : spec->attributes) known += (known.empty() ? "" : ", ") + std::string(k.name);
    throw node.error(attribute, "path '" + path + "': <" + element + "> has no attribute '" + parts.back() +
                                    "'; expected one of: " + known);
  }
  return *a;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view s, char separator) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = s.find(separator, start);
    const std::string item = trim(s.substr(start, end == std::string_view::npos ? s.npos : end - start));
    if (!item.empty()) out.push_back(item);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

/// A numeric value of the target attribute's kind, SI.
double parse_number(const AttributeSpec& target, const std::string& text, const scene::Node& node,
                    std::string_view attribute) {
  if (target.type == ValueType::Quantity) {
    try {
      return parse_quantity(text, target.dimension);
    } catch (const std::invalid_argument& e) {
      throw node.error(attribute, e.what());
    }
  }
  if (target.type == ValueType::Integer) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || trim(text.substr(used)) != "" || v != std::floor(v))
      throw node.error(attribute, "expected a whole number for an integer scene value, found \"" + text + "\"");
    return v;
  }
  throw node.error(attribute, "expected a number, but the scene value is " +
                                  std::string(target.type == ValueType::Path ? "a file path (use 'files')" : "not numeric") +
                                  ", found \"" + text + "\"");
}

std::string number_text(const AttributeSpec& target, double si) {
  if (target.type == ValueType::Integer) return std::to_string(std::llround(si));
  return format_number(si);
}

std::string column_name(const scene::Node& n) { return n.text("name").empty() ? n.text("path") : n.text("name"); }

Axis parameter_axis(const scene::Node& p, const std::string& study_directory) {
  const std::string path = p.text("path");
  const AttributeSpec& target = target_attribute(path, p, "path");
  const bool has_values = !p.text("values").empty(), has_files = !p.text("files").empty();
  const bool has_range = !p.text("from").empty() || !p.text("to").empty();
  if (int(has_values) + int(has_files) + int(has_range) != 1)
    throw p.error("expected exactly one of 'values', 'from'/'to' or 'files', found " +
                  std::to_string(int(has_values) + int(has_files) + int(has_range)));
  Axis axis;
  axis.names = {column_name(p)};
  axis.paths = {path};
  axis.where = p.where();
  if (has_values) {
    for (const std::string& v : split(p.text("values"), ',')) {
      const bool numeric = target.type == ValueType::Quantity || target.type == ValueType::Integer;
      axis.points.push_back({numeric ? number_text(target, parse_number(target, v, p, "values")) : v});
    }
  } else if (has_files) {
    if (target.type != ValueType::Path)
      throw p.error("files", "the scene value '" + path + "' is not a file path: expected 'values' or a range");
    for (const std::string& f : split(p.text("files"), ',')) {
      const std::string resolved = fs::path(f).is_absolute() ? f : (fs::path(study_directory) / f).lexically_normal().string();
      std::error_code ec;
      if (!fs::exists(resolved, ec)) throw p.error("files", "file '" + resolved + "' not found");
      axis.points.push_back({resolved});
    }
  } else {
    if (p.text("from").empty() || p.text("to").empty()) throw p.error("a range needs both 'from' and 'to'");
    const double from = parse_number(target, p.text("from"), p, "from");
    const double to = parse_number(target, p.text("to"), p, "to");
    const int count = p.integer("count");
    const bool has_step = !p.text("step").empty();
    if ((count > 0) == has_step) throw p.error("a range needs exactly one of 'count' and 'step'");
    if (count > 0) {
      if (count > 1 && from == to) throw p.error("count", "empty range: 'from' equals 'to' with count > 1");
      const bool log = p.text("spacing") == "log";
      if (log && (from <= 0 || to <= 0)) throw p.error("spacing", "log spacing needs 'from' and 'to' > 0");
      for (int k = 0; k < count; ++k) {
        const double s = count == 1 ? 0.0 : double(k) / (count - 1);
        const double v = log ? from * std::pow(to / from, s) : from + (to - from) * s;
        axis.points.push_back({number_text(target, k == count - 1 ? to : v)});
      }
    } else {
      const double step = parse_number(target, p.text("step"), p, "step");
      if (step == 0 || (to - from) / step < 0)
        throw p.error("step", "empty range: from " + format_number(from) + " to " + format_number(to) + " by " +
                                  format_number(step) + " gives no values");
      const long n = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
      if (n > 1000000) throw p.error("step", "the range has " + std::to_string(n) + " values: expected at most 1e6");
      for (long k = 0; k < n; ++k) axis.points.push_back({number_text(target, from + k * step)});
    }
  }
  if (axis.points.empty()) throw p.error("empty list: expected at least one value");
  return axis;
}

// SplitMix64: a tiny generator whose output is fixed by its definition, so a
// seed gives the same draws with every compiler and standard library.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

Axis random_axis(const scene::Node& r) {
  Axis axis;
  axis.where = r.where();
  struct Variable {
    const scene::Node* node;
    const AttributeSpec* target;
    bool normal;
    double a, b;
  };
  std::vector<Variable> variables;
  for (const auto& c : r.all_children()) {
    const bool normal = c.name() == "normal";
    const AttributeSpec& target = target_attribute(c.text("path"), c, "path");
    if (target.type != ValueType::Quantity)
      throw c.error("path", "random draws need a quantity (a number with a unit); '" + c.text("path") + "' is not one");
    const double a = parse_number(target, c.text(normal ? "mean" : "min"), c, normal ? "mean" : "min");
    const double b = parse_number(target, c.text(normal ? "deviation" : "max"), c, normal ? "deviation" : "max");
    if (!normal && !(b > a)) throw c.error("max", "empty range: expected max > min");
    if (normal && !(b >= 0)) throw c.error("deviation", "expected a deviation ≥ 0");
    variables.push_back({&c, &target, normal, a, b});
    axis.names.push_back(column_name(c));
    axis.paths.push_back(c.text("path"));
  }
  if (variables.empty()) throw r.error("expected at least one <uniform> or <normal> inside <random>");
  SplitMix64 rng{static_cast<std::uint64_t>(r.number("seed"))};
  for (int k = 0; k < r.integer("count"); ++k) {
    std::vector<std::string> point;
    for (const auto& v : variables) {
      double x;
      if (v.normal) {
        const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();  // u1 in (0, 1]
        x = v.a + v.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      } else {
        x = v.a + (v.b - v.a) * rng.uniform();
      }
      point.push_back(format_number(x));
    }
    axis.points.push_back(point);
  }
  return axis;
}

std::string si_unit(const AttributeSpec& a) {
  if (a.type != ValueType::Quantity || a.dimension == dim::none) return "";
  return a.dimension.to_string();
}

}  // namespace

std::string format_number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

const std::vector<ElementSpec>& study_schema() {
  static const std::vector<ElementSpec> schema = build_schema();
  return schema;
}

const std::vector<MetricInfo>& metric_catalogue() {
  static const std::vector<MetricInfo> metrics = {
      {"derailed", "0/1", "1 when a wheel passed u_F or u_G (the derailment criterion)"},
      {"first-derailment-time", "s", "time of the first derailment (empty when none)"},
      {"first-derailment-wheel", "", "the first derailed wheel and side, e.g. car1.ws4.right.field"},
      {"peak-derailment-coefficient", "1", "largest |Q/P| of any wheel"},
      {"peak-unloading-ratio", "1", "largest |ΔP/P| of any wheel"},
      {"peak-d_y", "m", "largest |d_y| (wheel–rail lateral displacement) of any wheel"},
      {"peak-lift", "m", "largest wheel lift"},
      {"peak-lateral-force", "N", "largest |lateral wheel–rail force| of any wheel"},
      {"peak-censor-force", "N", "largest car body – structure contact force F_C of any censor point (0 without)"},
      {"simulated-time", "s", "time reached (earlier than the duration when stopped or failed)"},
  };
  return metrics;
}

std::string study_format_markdown() {
  std::ostringstream o;
  o << "# Study format\n\n"
       "<!-- Generated by `quakerail schema --study` from engine/study/study.cpp; do not edit by hand. -->\n\n"
       "A study is an XML file whose root element is `<study>`: a base scene, the values to vary by their "
       "`--set` paths (docs/scene-format.md), the metrics to collect per run, and optionally a bisection "
       "search. It is checked like a scene (unknown elements and attributes, required values, units, "
       "ranges: `file:line: error: …`, exit code 2), and before any run starts every grid point is applied "
       "to the base scene, so a wrong path or value is reported at its line in the study file.\n\n"
       "`quakerail study STUDY.xml [--out DIR] [--jobs N] [--set PATH=VALUE]` runs it on N local threads "
       "(default: all cores); `mpirun -n N quakerail study STUDY.xml` runs it on N MPI ranks, rank 0 handing "
       "out runs one at a time (dynamic load balancing) and writing the results. `--set` overrides the base "
       "scene of every run. The output directory (default `runs/<study>`) holds:\n\n"
       "| file | what |\n|---|---|\n"
       "| `table.csv` | one row per run, ordered by run index: `index`, the parameter columns (SI values), "
       "`status` (completed / failed), the metrics, `wall_time_s`, `error` |\n"
       "| `limits.csv` | with a `<search>`: per grid point the bracket `lower`, `upper`, the critical value "
       "(midpoint), the runs it took and its status |\n"
       "| `summary.json` | counts (runs, reused, failed, derailed), workers, wall time, runs per minute, "
       "the limits |\n"
       "| `plan.json` | the settings the table was made with (base scene, fixed overrides, columns, search) |\n\n"
       "Rows are appended to `table.csv` as runs finish (one write per row) and the table is rewritten in "
       "index order at the end. Running the same study again with the same `--out` resumes: runs already "
       "in the table are not run again, provided plan.json matches (other settings are an error). The table's contents do not depend on the number of threads or "
       "ranks, except `wall_time_s`.\n\n"
       "A run whose simulation fails (or whose scene cannot be compiled) is recorded with status `failed` "
       "and its error; the study goes on. In a search, a failed run ends that grid point's bisection "
       "(status `failed` in limits.csv).\n\n"
       "`quakerail plot-study DIR` draws limits.csv (critical value against the first grid column) with "
       "matplotlib.\n\n"
       "## Metrics\n\n| name | unit | what |\n|---|---|---|\n";
  for (const auto& m : metric_catalogue()) o << "| `" << m.name << "` | " << m.unit << " | " << m.doc << " |\n";
  o << "\nPeaks are taken over the recorded time history (the scene's output rate) up to the end of the "
       "run, i.e. up to the first derailment when `<stop first-derailment=\"true\"/>`.\n\n";
  o << scene::elements_markdown(study_schema());
  return o.str();
}

Study read_study(const std::string& path, const std::vector<scene::Override>& extra) {
  const scene::Node root = scene::read_document(path, study_schema(), "study", "study file");
  const std::string directory = fs::path(path).parent_path().string();
  Study s;
  s.file = path;
  s.name = root.text("name").empty() ? fs::path(path).stem().string() : root.text("name");
  s.description = root.text("description");
  s.scene_file = root.child("scene")->path("file");
  {
    std::error_code ec;
    if (!fs::exists(s.scene_file, ec))
      throw root.child("scene")->error("file", "scene file '" + s.scene_file + "' not found");
  }
  for (const scene::Node* set : root.children("set")) {
    target_attribute(set->text("path"), *set, "path");
    s.fixed.push_back({set->text("path"), set->text("value")});
    s.fixed_where.push_back(set->where());
  }
  for (const auto& o : extra) {
    s.fixed.push_back(o);
    s.fixed_where.push_back({"--set " + o.path, 0});
  }
  for (const auto& c : root.all_children()) {
    if (c.name() == "parameter") {
      s.axes.push_back(parameter_axis(c, directory));
    } else if (c.name() == "zip") {
      Axis axis;
      axis.where = c.where();
      for (const auto& p : c.all_children()) {
        Axis a = parameter_axis(p, directory);
        if (!axis.paths.empty() && a.points.size() != axis.points.size())
          throw p.error("a <zip> needs the same number of values in every <parameter>: the first has " +
                        std::to_string(axis.points.size()) + ", this one " + std::to_string(a.points.size()));
        if (axis.points.empty()) axis.points.resize(a.points.size());
        for (size_t k = 0; k < a.points.size(); ++k) axis.points[k].push_back(a.points[k][0]);
        axis.names.push_back(a.names[0]);
        axis.paths.push_back(a.paths[0]);
      }
      s.axes.push_back(axis);
    } else if (c.name() == "random") {
      s.axes.push_back(random_axis(c));
    }
  }
  if (const scene::Node* q = root.child("search")) {
    Search search;
    search.path = q->text("path");
    search.name = column_name(*q);
    const AttributeSpec& target = target_attribute(search.path, *q, "path");
    if (target.type != ValueType::Quantity)
      throw q->error("path", "a search needs a quantity (a number with a unit); '" + search.path + "' is not one");
    search.unit = si_unit(target);
    search.lower = parse_number(target, q->text("lower"), *q, "lower");
    search.upper = parse_number(target, q->text("upper"), *q, "upper");
    search.tolerance = parse_number(target, q->text("tolerance"), *q, "tolerance");
    search.where = q->where();
    search.lower_where = q->where("lower");
    search.upper_where = q->where("upper");
    if (!(search.upper > search.lower))
      throw q->error("upper", "empty bracket: expected upper > lower, found " + format_number(search.upper) +
                                  " ≤ " + format_number(search.lower) + " (SI)");
    if (!(search.tolerance > 0)) throw q->error("tolerance", "expected a tolerance > 0");
    search.scan = q->integer("scan");
    const double width = (search.upper - search.lower) / (search.scan + 1);
    search.max_bisections = std::max(0, static_cast<int>(std::ceil(std::log2(width / search.tolerance) - 1e-12)));
    s.search = search;
  }
  // Column names must be unique (one table).
  const std::vector<std::string> columns = parameter_columns(s);
  for (size_t i = 0; i < columns.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (columns[i] == columns[j])
        throw root.error("two parameters have the column name '" + columns[i] + "': give them different 'name's");
  s.metrics = {"derailed"};
  const std::string list = root.child("metrics") ? root.child("metrics")->text("list")
                                                 : "derailed first-derailment-time peak-derailment-coefficient "
                                                   "peak-unloading-ratio peak-d_y";
  for (const std::string& m : split(list, ' ')) {
    bool known = false;
    for (const auto& k : metric_catalogue()) known = known || k.name == m;
    if (!known) {
      std::string names;
      for (const auto& k : metric_catalogue()) names += (names.empty() ? "" : ", ") + std::string(k.name);
      throw root.child("metrics")->error("list", "unknown metric '" + m + "'; expected some of: " + names);
    }
    bool seen = false;
    for (const auto& have : s.metrics) seen = seen || have == m;
    if (!seen) s.metrics.push_back(m);
  }
  if (const scene::Node* stop = root.child("stop")) {
    s.stop_at_first_derailment = stop->boolean("first-derailment");
    if (stop->has("after-excitation")) s.settle_time = stop->number("after-excitation");
  }
  return s;
}

long grid_size(const Study& s) {
  long n = 1;
  for (const auto& a : s.axes) n *= static_cast<long>(a.points.size());
  return n;
}

std::vector<std::string> parameter_columns(const Study& s) {
  std::vector<std::string> out;
  for (const auto& a : s.axes) out.insert(out.end(), a.names.begin(), a.names.end());
  if (s.search) out.push_back(s.search->name);
  return out;
}

std::vector<std::string> parameter_paths(const Study& s) {
  std::vector<std::string> out;
  for (const auto& a : s.axes) out.insert(out.end(), a.paths.begin(), a.paths.end());
  if (s.search) out.push_back(s.search->path);
  return out;
}

std::vector<std::string> grid_values(const Study& s, long g) {
  // Mixed radix, the last axis fastest.
  std::vector<size_t> index(s.axes.size());
  for (size_t a = s.axes.size(); a-- > 0;) {
    const long n = static_cast<long>(s.axes[a].points.size());
    index[a] = static_cast<size_t>(g % n);
    g /= n;
  }
  std::vector<std::string> out;
  for (size_t a = 0; a < s.axes.size(); ++a)
    out.insert(out.end(), s.axes[a].points[index[a]].begin(), s.axes[a].points[index[a]].end());
  return out;
}

void validate(const Study& s) {
  const std::vector<std::string> paths = parameter_paths(s);
  const std::vector<std::string> columns = parameter_columns(s);
  // Where each column's values come from in the study file.
  std::vector<SourceLocation> where;
  for (const auto& a : s.axes)
    for (size_t p = 0; p < a.paths.size(); ++p) where.push_back(a.where);
  if (s.search) where.push_back(s.search->where);
  auto check = [&](const std::vector<std::string>& values, bool compile) {
    std::vector<scene::Override> overrides = s.fixed;
    for (size_t p = 0; p < values.size(); ++p) overrides.push_back({paths[p], values[p]});
    try {
      const scene::Node scene = scene::read_scene(s.scene_file, overrides);
      if (compile) (void)solver::compile(scene);
    } catch (const InputError& e) {
      // Errors in an override point at the study element that gave it.
      for (size_t p = 0; p < values.size(); ++p)
        if (e.where().file == "--set " + paths[p])
          throw InputError(where[p], "parameter '" + columns[p] + "' = " + values[p] + ": " + e.message());
      for (size_t f = 0; f < s.fixed.size(); ++f)
        if (e.where().file == "--set " + s.fixed[f].path && s.fixed_where[f].line > 0)
          throw InputError(s.fixed_where[f], "<set> " + s.fixed[f].path + " = " + s.fixed[f].value + ": " + e.message());
      throw;
    }
  };
  const long n = grid_size(s);
  for (long g = 0; g < n; ++g) {
    std::vector<std::string> values = grid_values(s, g);
    if (s.search) {
      values.push_back(format_number(s.search->upper));
      check(values, g == 0);
      values.back() = format_number(s.search->lower);
      if (g == 0) check(values, false);
    } else {
      check(values, g == 0);
    }
  }
}

}  // namespace quakerail::study

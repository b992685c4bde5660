#include "study/runner.hpp"

#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

namespace quakerail::study {
namespace fs = std::filesystem;

// ------------------------------------------------------------------- Plan

Plan::Plan(const Study& study) : study_(study), grid_(grid_size(study)) {
  if (study.search) {
    const Search& s = *study.search;
    stride_ = 2 + s.scan + s.max_bisections;
    points_.assign(static_cast<size_t>(grid_), Point{});
    for (auto& p : points_) {
      p.lower = s.lower;
      p.upper = s.upper;
      for (int k = 0; k < s.scan; ++k)
        p.scan_values.push_back(std::stod(format_number(s.lower + (s.upper - s.lower) * (k + 1) / (s.scan + 1))));
      p.scan_derailed.assign(static_cast<size_t>(s.scan), -1);
    }
    brackets_pending_ = grid_;
  }
}

RunSpec Plan::make(long g, int step, double value) const {
  RunSpec s;
  s.index = g * stride_ + step;
  s.values = grid_values(study_, g);
  if (study_.search) s.values.push_back(format_number(value));
  return s;
}

std::optional<RunSpec> Plan::next() {
  if (error_) return std::nullopt;
  if (!study_.search) {
    if (next_sweep_ >= grid_) return std::nullopt;
    ++outstanding_;
    return make(next_sweep_++, 0, 0.0);
  }
  // Both bounds of every grid point first: a bad bracket stops the study before any bisection.
  for (size_t g = 0; g < points_.size(); ++g) {
    Point& p = points_[g];
    if (p.phase == Point::Phase::Bracket && p.started < 2) {
      const int step = p.started++;
      ++outstanding_;
      return make(static_cast<long>(g), step, step == 0 ? p.upper : p.lower);
    }
  }
  if (brackets_pending_ > 0) return std::nullopt;
  const int scan = study_.search->scan;
  for (size_t g = 0; g < points_.size(); ++g) {
    Point& p = points_[g];
    if (p.phase == Point::Phase::Scan && p.scan_started < scan) {
      const int k = p.scan_started++;
      ++outstanding_;
      return make(static_cast<long>(g), 2 + k, p.scan_values[static_cast<size_t>(k)]);
    }
    if (p.phase == Point::Phase::Bisect && !p.waiting) {
      p.waiting = true;
      ++outstanding_;
      return make(static_cast<long>(g), 2 + scan + p.step, 0.5 * (p.lower + p.upper));
    }
  }
  return std::nullopt;
}

void Plan::complete(const RunRecord& r) {
  --outstanding_;
  ++completed_;
  if (!study_.search) return;
  const long g = r.index / stride_;
  const int step = static_cast<int>(r.index % stride_);
  Point& p = points_[static_cast<size_t>(g)];
  ++p.completed;
  const bool failed = r.status != "completed";
  const Search& s = *study_.search;
  auto narrow_enough = [&] { return p.upper - p.lower <= s.tolerance * (1 + 1e-9) || 2 + s.scan + p.step >= stride_; };
  auto start_bisection = [&] {
    p.phase = narrow_enough() ? Point::Phase::Done : Point::Phase::Bisect;
    if (p.phase == Point::Phase::Done) p.status = "found";
  };
  if (p.phase == Point::Phase::Bracket) {
    if (failed) {
      p.status = "failed";
      p.message = "run " + std::to_string(r.index) + " failed: " + r.error;
    }
    (step == 0 ? p.upper_derails : p.lower_derails) = r.derailed();
    if (p.completed < 2) return;
    --brackets_pending_;
    if (!p.status.empty()) {
      p.phase = Point::Phase::Done;
    } else if (!p.upper_derails || p.lower_derails) {
      p.phase = Point::Phase::Done;
      p.status = "not-bracketed";
      p.message = !p.upper_derails ? "no derailment at the upper bound " + format_number(p.upper)
                                   : "derailment already at the lower bound " + format_number(p.lower);
    } else if (s.scan > 0) {
      p.phase = Point::Phase::Scan;
    } else {
      start_bisection();
    }
    if (brackets_pending_ == 0) {
      std::string upper, lower;
      for (size_t k = 0; k < points_.size(); ++k) {
        if (points_[k].status != "not-bracketed") continue;
        std::string point;
        const auto values = grid_values(study_, static_cast<long>(k));
        const auto columns = parameter_columns(study_);
        for (size_t c = 0; c < values.size(); ++c) point += (point.empty() ? "" : ", ") + columns[c] + " = " + values[c];
        if (point.empty()) point = "the base scene";
        std::string& list = points_[k].upper_derails ? lower : upper;
        list += (list.empty() ? "" : "; ") + point;
      }
      if (!upper.empty())
        error_ = InputError(s.upper_where, "<search> attribute 'upper': the bracket does not bracket: no derailment at "
                                           "upper = " + format_number(s.upper) + " for " + upper +
                                               "; expected a derailment at the upper bound (raise 'upper')");
      else if (!lower.empty())
        error_ = InputError(s.lower_where, "<search> attribute 'lower': the bracket does not bracket: derailment "
                                           "already at lower = " + format_number(s.lower) + " for " + lower +
                                               "; expected none at the lower bound (lower 'lower')");
    }
    return;
  }
  if (p.phase == Point::Phase::Scan) {
    const size_t k = static_cast<size_t>(step - 2);
    p.scan_derailed[k] = r.derailed() ? 1 : 0;
    if (failed && p.status.empty()) {
      p.status = "failed";
      p.message = "run " + std::to_string(r.index) + " failed: " + r.error;
    }
    if (++p.scan_completed < s.scan) return;
    if (!p.status.empty()) {
      p.phase = Point::Phase::Done;
      return;
    }
    // Bisect below the smallest scanned value that derails.
    for (size_t j = 0; j < p.scan_values.size(); ++j) {
      if (p.scan_derailed[j] == 1) {
        p.upper = p.scan_values[j];
        break;
      }
      p.lower = p.scan_values[j];
    }
    start_bisection();
    return;
  }
  // Bisection: the value actually run is the one in the row (as formatted).
  p.waiting = false;
  ++p.step;
  if (failed) {
    p.phase = Point::Phase::Done;
    p.status = "failed";
    p.message = "run " + std::to_string(r.index) + " failed: " + r.error;
    return;
  }
  const double value = std::stod(r.values.back());
  (r.derailed() ? p.upper : p.lower) = value;
  if (narrow_enough()) {
    p.phase = Point::Phase::Done;
    p.status = "found";
  }
}

bool Plan::done() const {
  if (error_) return outstanding_ == 0;
  if (!study_.search) return completed_ == grid_;
  if (outstanding_ > 0) return false;
  for (const auto& p : points_)
    if (p.phase != Point::Phase::Done) return false;
  return true;
}

long Plan::planned() const { return study_.search ? grid_ * stride_ : grid_; }

std::vector<Limit> Plan::limits() const {
  std::vector<Limit> out;
  for (size_t g = 0; g < points_.size(); ++g) {
    const Point& p = points_[g];
    out.push_back({grid_values(study_, static_cast<long>(g)), p.lower, p.upper, p.completed,
                   p.status.empty() ? "unfinished" : p.status, p.message});
  }
  return out;
}

// ------------------------------------------------------------ Coordinator

Coordinator::Coordinator(const Study& study, Table& table) : study_(study), table_(table), plan_(study) {}

std::optional<RunSpec> Coordinator::take_locked(bool& over) {
  while (true) {
    if (!stopped_.empty() || resume_error_) {
      over = true;
      return std::nullopt;
    }
    std::optional<RunSpec> spec = plan_.next();
    if (!spec) {
      over = plan_.done();
      return std::nullopt;
    }
    const auto found = table_.previous().find(spec->index);
    if (found == table_.previous().end()) return spec;
    if (found->second.values != spec->values) {
      std::string had, want;
      for (const auto& v : found->second.values) had += (had.empty() ? "" : ", ") + v;
      for (const auto& v : spec->values) want += (want.empty() ? "" : ", ") + v;
      resume_error_ = InputError({table_.path(), 0}, "run " + std::to_string(spec->index) + " in the table has (" + had +
                                                         ") where this study has (" + want +
                                                         "): the table is from another study; remove it or choose "
                                                         "another --out");
      changed_.notify_all();
      over = true;
      return std::nullopt;
    }
    ++reused_;
    record_locked(found->second);
  }
}

void Coordinator::record_locked(const RunRecord& record) {
  records_[record.index] = record;
  plan_.complete(record);
  changed_.notify_all();
  if (on_record) on_record(record, static_cast<long>(records_.size()), plan_.planned());
}

std::optional<RunSpec> Coordinator::acquire() {
  std::unique_lock lock(mutex_);
  while (true) {
    bool over = false;
    std::optional<RunSpec> spec = take_locked(over);
    if (spec || over) return spec;
    changed_.wait(lock);
  }
}

std::optional<RunSpec> Coordinator::try_acquire(bool& over) {
  std::lock_guard lock(mutex_);
  over = false;
  return take_locked(over);
}

void Coordinator::finish(const RunRecord& record) {
  std::lock_guard lock(mutex_);
  table_.append(record);
  ++executed_;
  record_locked(record);
}

void Coordinator::stop(const std::string& reason) {
  std::lock_guard lock(mutex_);
  if (stopped_.empty()) stopped_ = reason.empty() ? "stopped" : reason;
  changed_.notify_all();
}

std::optional<InputError> Coordinator::error() const {
  std::lock_guard lock(mutex_);
  if (resume_error_) return resume_error_;
  return plan_.error();
}

StudyOutcome Coordinator::outcome() const {
  std::lock_guard lock(mutex_);
  StudyOutcome o;
  for (const auto& [index, r] : records_) {
    o.records.push_back(r);
    if (r.status != "completed") ++o.failed;
    if (r.derailed()) ++o.derailed;
  }
  if (study_.search) o.limits = plan_.limits();
  o.executed = executed_;
  o.reused = reused_;
  return o;
}

// ------------------------------------------------------------- results

void write_results(const Study& study, const std::string& directory, Table& table, const StudyOutcome& o,
                   const std::string& mode) {
  table.finish(o.records);
  nlohmann::json limits = nlohmann::json::array();
  if (study.search) {
    std::vector<std::string> header;
    for (const auto& a : study.axes) header.insert(header.end(), a.names.begin(), a.names.end());
    for (const char* c : {"lower", "upper", "critical", "runs", "status", "message"}) header.push_back(c);
    std::string text = csv_line(header);
    for (const Limit& l : o.limits) {
      std::vector<std::string> row = l.values;
      const bool found = l.status == "found";
      row.push_back(found ? format_number(l.lower) : "");
      row.push_back(found ? format_number(l.upper) : "");
      row.push_back(found ? format_number(0.5 * (l.lower + l.upper)) : "");
      row.push_back(std::to_string(l.runs));
      row.push_back(l.status);
      row.push_back(l.message);
      text += csv_line(row);
      nlohmann::json point;
      const auto columns = parameter_columns(study);
      for (size_t c = 0; c < l.values.size(); ++c) point[columns[c]] = l.values[c];
      limits.push_back({{"point", point},
                        {"lower", found ? nlohmann::json(l.lower) : nlohmann::json(nullptr)},
                        {"upper", found ? nlohmann::json(l.upper) : nlohmann::json(nullptr)},
                        {"critical", found ? nlohmann::json(0.5 * (l.lower + l.upper)) : nlohmann::json(nullptr)},
                        {"runs", l.runs},
                        {"status", l.status},
                        {"message", l.message}});
    }
    write_atomically((fs::path(directory) / "limits.csv").string(), text);
  }
  nlohmann::json j;
  j["study"] = {{"name", study.name}, {"file", study.file}, {"scene", study.scene_file}};
  j["mode"] = mode;
  j["workers"] = o.workers;
  j["runs"] = {{"total", o.records.size()}, {"executed", o.executed}, {"reused", o.reused},
               {"failed", o.failed},        {"derailed", o.derailed}};
  j["wall_time_s"] = o.wall_time;
  j["runs_per_minute"] = o.wall_time > 0 ? 60.0 * o.executed / o.wall_time : 0.0;
  if (study.search)
    j["search"] = {{"path", study.search->path}, {"unit", study.search->unit},
                   {"tolerance", study.search->tolerance}, {"limits", limits}};
  write_atomically((fs::path(directory) / "summary.json").string(), j.dump(2) + "\n");
}

void check_plan(const Study& study, const std::string& directory) {
  nlohmann::json fixed = nlohmann::json::array();
  for (const auto& o : study.fixed) fixed.push_back(o.path + "=" + o.value);
  nlohmann::json plan = {{"scene", fs::absolute(study.scene_file).lexically_normal().string()},
                         {"fixed", fixed},
                         {"columns", parameter_columns(study)},
                         {"paths", parameter_paths(study)},
                         {"metrics", study.metrics},
                         {"stop_at_first_derailment", study.stop_at_first_derailment},
                         {"settle_time", study.settle_time},
                         {"grid_points", grid_size(study)}};
  if (study.search)
    plan["search"] = {{"lower", study.search->lower}, {"upper", study.search->upper},
                      {"tolerance", study.search->tolerance}, {"scan", study.search->scan}};
  const fs::path path = fs::path(directory) / "plan.json";
  std::error_code ec;
  if (fs::exists(path, ec)) {
    std::ifstream in(path);
    nlohmann::json before;
    try {
      before = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      throw InputError({path.string(), 0}, "cannot read the plan of the earlier study in this directory");
    }
    if (before != plan) {
      std::string differs;
      for (const auto& [key, value] : plan.items())
        if (!before.contains(key) || before[key] != value) differs += (differs.empty() ? "" : ", ") + key;
      throw InputError({path.string(), 0}, "this directory holds a study made with other settings (" + differs +
                                               "): its table cannot be resumed; remove it or choose another --out");
    }
    return;
  }
  fs::create_directories(directory);
  write_atomically(path.string(), plan.dump(2) + "\n");
}

StudyOutcome run_local(const Study& study, const std::string& directory, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_plan(study, directory);
  Table table((fs::path(directory) / "table.csv").string(), study);
  Coordinator coordinator(study, table);
  coordinator.on_record = options.on_record;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::vector<std::thread> workers;
  const int jobs = std::max(1, options.jobs);
  for (int w = 0; w < jobs; ++w)
    workers.emplace_back([&] {
      try {
        while (std::optional<RunSpec> spec = coordinator.acquire()) coordinator.finish(execute(study, *spec));
      } catch (...) {
        {
          std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
        coordinator.stop("a worker failed");
      }
    });
  for (auto& t : workers) t.join();
  if (failure) std::rethrow_exception(failure);
  StudyOutcome outcome = coordinator.outcome();
  if (const auto error = coordinator.error()) {
    // A bad bracket: keep the runs made so far in order (a corrected study reuses them).
    if (error->where().file != table.path()) table.finish(outcome.records);
    throw *error;
  }
  outcome.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.workers = jobs;
  write_results(study, directory, table, outcome, "threads");
  return outcome;
}

}  // namespace quakerail::study

#include "study/table.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace quakerail::study {
namespace fs = std::filesystem;

std::vector<std::string> table_header(const Study& study) {
  std::vector<std::string> h{"index"};
  for (const auto& c : parameter_columns(study)) h.push_back(c);
  h.push_back("status");
  for (const auto& m : study.metrics) h.push_back(m);
  h.push_back("wall_time_s");
  h.push_back("error");
  return h;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    const std::string& f = fields[i];
    if (f.find_first_of(",\"\n\r") == std::string::npos) {
      line += f;
      continue;
    }
    line += '"';
    for (char c : f) {
      if (c == '"') line += '"';
      // A message's newlines would split the row: keep one row per line.
      line += (c == '\n' || c == '\r') ? ' ' : c;
    }
    line += '"';
  }
  return line + "\n";
}

bool parse_csv_line(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string current;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        current += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        current += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  fields.push_back(current);
  return !quoted;
}

void write_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + temporary);
  }
  fs::rename(temporary, path);
}

namespace {
std::vector<std::string> row_fields(const RunRecord& r) {
  std::vector<std::string> f{std::to_string(r.index)};
  f.insert(f.end(), r.values.begin(), r.values.end());
  f.push_back(r.status);
  f.insert(f.end(), r.metrics.begin(), r.metrics.end());
  f.push_back(format_number(r.wall_time));
  f.push_back(r.error);
  return f;
}
}  // namespace

Table::Table(const std::string& path, const Study& study)
    : path_(path), header_(table_header(study)), parameters_(parameter_columns(study).size()),
      metrics_(study.metrics.size()) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream lines(text);
    std::string line;
    std::vector<std::string> fields;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      // The last line without its newline was cut by a kill: drop it.
      if (lines.eof() && (text.empty() || text.back() != '\n')) break;
      if (!parse_csv_line(line, fields)) continue;
      if (number == 1) {
        if (fields != header_)
          throw InputError({path, 1}, "the table's columns are not this study's: expected \"" +
                                          csv_line(header_).substr(0, csv_line(header_).size() - 1) + "\", found \"" +
                                          line + "\"; remove the table or choose another --out");
        continue;
      }
      if (fields.size() != header_.size())
        throw InputError({path, number}, "expected " + std::to_string(header_.size()) + " fields, found " +
                                             std::to_string(fields.size()));
      RunRecord r;
      try {
        r.index = std::stol(fields[0]);
        r.wall_time = std::stod(fields[fields.size() - 2]);
      } catch (...) {
        throw InputError({path, number}, "expected a run index and a wall time, found \"" + line + "\"");
      }
      r.values.assign(fields.begin() + 1, fields.begin() + 1 + parameters_);
      r.status = fields[1 + parameters_];
      r.metrics.assign(fields.begin() + 2 + parameters_, fields.begin() + 2 + parameters_ + metrics_);
      r.error = fields.back();
      previous_[r.index] = r;
    }
  } else {
    fs::create_directories(fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path());
  }
  std::string text = csv_line(header_);
  for (const auto& [index, r] : previous_) text += csv_line(row_fields(r));
  write_atomically(path, text);
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
}

Table::~Table() {
  if (fd_ >= 0) ::close(fd_);
}

void Table::append(const RunRecord& record) {
  const std::string line = csv_line(row_fields(record));
  // One write per row: a kill leaves whole rows and at most one partial line.
  const ssize_t written = ::write(fd_, line.data(), line.size());
  if (written != static_cast<ssize_t>(line.size()))
    throw std::runtime_error("cannot append to " + path_ + ": " + std::strerror(errno));
}

void Table::finish(const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> sorted;
  for (const auto& r : records) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const RunRecord* a, const RunRecord* b) { return a->index < b->index; });
  std::string text = csv_line(header_);
  for (const RunRecord* r : sorted) text += csv_line(row_fields(*r));
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  write_atomically(path_, text);
}

}  // namespace quakerail::study

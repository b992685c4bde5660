#pragma once
// The results table of a study (table.csv): one row per run. Rows are appended
// as runs finish, each with a single write() on a file opened O_APPEND, so a
// study killed at any moment leaves whole rows and at most one partial last
// line, which reading drops. finish() rewrites the table in index order through
// a temporary file and a rename.
#include <map>
#include <string>
#include <vector>

#include "study/run.hpp"

namespace quakerail::study {

/// The header: index, parameters, status, metrics, wall_time_s, error.
std::vector<std::string> table_header(const Study& study);

/// One CSV line (RFC 4180 quoting), with its newline.
std::string csv_line(const std::vector<std::string>& fields);
/// Splits one CSV line (without newline); false if it is incomplete (an open quote).
bool parse_csv_line(const std::string& line, std::vector<std::string>& fields);

class Table {
 public:
  /// Opens `path` for the study: reads the rows of an earlier, interrupted or
  /// finished run of the same study (InputError if the header differs),
  /// rewrites them without a partial last line, then appends.
  Table(const std::string& path, const Study& study);
  ~Table();
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;

  /// Rows read at opening, by run index.
  const std::map<long, RunRecord>& previous() const { return previous_; }
  void append(const RunRecord& record);
  /// Rewrites the table with exactly these rows, in index order.
  void finish(const std::vector<RunRecord>& records);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> header_;
  size_t parameters_ = 0, metrics_ = 0;
  std::map<long, RunRecord> previous_;
  int fd_ = -1;
};

/// Writes `text` to `path` through a temporary file and a rename.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace quakerail::study

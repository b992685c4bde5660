#pragma once
// The three kinds of failure the program reports (see docs/architecture.md):
//  - InputError: the user's input is wrong (scene, record, profile, mesh, CLI).
//    Message form "file:line: error: ...". Exit code 2.
//  - SimulationError: the run itself failed (NaN, non-convergence). Exit code 1.
//  - PhaseError: the program called something in the wrong phase (a bug).
#include <stdexcept>
#include <string>

namespace quakerail {

/// Where a value came from: a file and a 1-based line (0 = unknown line).
struct SourceLocation {
  std::string file;
  int line = 0;
  std::string to_string() const {
    if (file.empty()) return "<input>";
    return line > 0 ? file + ":" + std::to_string(line) : file;
  }
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message)
      : std::runtime_error(where.to_string() + ": error: " + message),
        where_(std::move(where)),
        message_(message) {}
  const SourceLocation& where() const { return where_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

class SimulationError : public std::runtime_error {
 public:
  SimulationError(double time, std::string place, std::string cause)
      : std::runtime_error("simulation failed at t = " + std::to_string(time) + " s in " + place +
                           ": " + cause),
        time_(time),
        place_(std::move(place)),
        cause_(std::move(cause)) {}
  double time() const { return time_; }
  const std::string& place() const { return place_; }
  const std::string& cause() const { return cause_; }

 private:
  double time_;
  std::string place_;
  std::string cause_;
};

class PhaseError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// Always-on check of an internal invariant (not of user input).
#define QUAKERAIL_CHECK(condition, message)                                              \
  do {                                                                                    \
    if (!(condition))                                                                     \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) +     \
                             ": internal check failed: " #condition ": " + (message));    \
  } while (false)

}  // namespace quakerail

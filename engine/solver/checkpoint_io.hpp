#pragma once
// The byte-level writer and reader of checkpoint files (solver/checkpoint.hpp),
// shared with the solvers that keep state of their own (StepEngine::save).
// Native byte order and doubles: the file is for the build that wrote it.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "common/error.hpp"

namespace quakerail::solver {

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string& out) : out_(out) {}
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void size(std::size_t n) { pod(static_cast<std::uint64_t>(n)); }
  void str(const std::string& s) {
    size(s.size());
    out_.append(s);
  }
  void doubles(const double* v, std::size_t n) {
    size(n);
    out_.append(reinterpret_cast<const char*>(v), n * sizeof(double));
  }
  void vec(const Eigen::VectorXd& v) { doubles(v.data(), static_cast<std::size_t>(v.size())); }

 private:
  std::string& out_;
};

class CheckpointReader {
 public:
  CheckpointReader(const std::string& data, std::size_t at, std::string path)
      : data_(data), at_(at), path_(std::move(path)) {}
  [[noreturn]] void damaged(const std::string& what) const {
    throw InputError({path_, 0}, "checkpoint: expected " + what + " at byte " + std::to_string(at_) +
                                     ", found a damaged or truncated file");
  }
  /// The model differs from the one the checkpoint was written for.
  [[noreturn]] void mismatch(const std::string& what) const {
    throw InputError({path_, 0}, "checkpoint: " + what + ": the scene changed since the checkpoint");
  }
  template <class T>
  T pod(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (data_.size() - at_ < sizeof(T)) damaged(what);
    T v;
    std::memcpy(&v, data_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::size_t size(const char* what, std::size_t element_size) {
    const auto n = pod<std::uint64_t>(what);
    if (element_size > 0 && n > (data_.size() - at_) / element_size) damaged(what);
    return static_cast<std::size_t>(n);
  }
  /// A count that must equal the model's (`what`: "wheels", "bodies", ...).
  void expect_count(const char* what, std::size_t expected) {
    const std::size_t n = size(what, 0);
    if (n != expected)
      mismatch(std::to_string(n) + " " + what + ", the model " + std::to_string(expected));
  }
  std::string str(const char* what) {
    const std::size_t n = size(what, 1);
    std::string s = data_.substr(at_, n);
    at_ += n;
    return s;
  }
  /// A vector of `expected` doubles (its stored size must match: `name` says which).
  void doubles(double* out, std::size_t expected, const std::string& name) {
    const std::size_t n = size(name.c_str(), sizeof(double));
    if (n != expected)
      throw InputError({path_, 0}, "checkpoint: " + name + " has " + std::to_string(n) + " entries, the model " +
                                       std::to_string(expected) +
                                       ": the scene (or the program) changed since the checkpoint was written");
    std::memcpy(out, data_.data() + at_, n * sizeof(double));
    at_ += n * sizeof(double);
  }
  /// The next `bytes` bytes (the caller has checked they are there).
  const char* take(std::size_t bytes) {
    const char* p = data_.data() + at_;
    at_ += bytes;
    return p;
  }
  void vec(Eigen::VectorXd& v, const std::string& name) { doubles(v.data(), static_cast<std::size_t>(v.size()), name); }
  std::size_t at() const { return at_; }
  const std::string& path() const { return path_; }

 private:
  const std::string& data_;
  std::size_t at_;
  std::string path_;
};

}  // namespace quakerail::solver

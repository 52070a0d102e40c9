// softao — error reporting. The library never prints or exits: every fallible call returns a
// Status whose message names the file, flag or value at fault, in one line.
#pragma once
#include <string>
#include <utility>

namespace softao {

class [[nodiscard]] Status {
 public:
  Status() = default;  // success
  static Status error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace softao

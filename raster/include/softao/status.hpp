// softao — error reporting. The library never prints or exits: every fallible call returns a
// Status whose message names the file, flag or value at fault, in one line.
#pragma once
#include <string>
#include <utility>

namespace softao {

class [[nodiscard]] Status {
 public:
  Status() = default;  // success
  // Messages quote names, URIs and paths from the input, which may hold any byte; control
  // characters are written as escapes (\n, \x1b) so the message stays one printable line.
  static Status error(std::string message) { return Status(one_line(std::move(message))); }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}

  static bool is_control(char c) {
    const auto byte = static_cast<unsigned char>(c);
    return byte < 0x20 || byte == 0x7f;
  }
  static std::string one_line(std::string text) {
    bool clean = true;
    for (char c : text) clean = clean && !is_control(c);
    if (clean) return text;
    static constexpr char kHex[] = "0123456789abcdef";
    std::string escaped;
    escaped.reserve(text.size() + 8);
    for (char c : text) {
      if (!is_control(c)) {
        escaped += c;
      } else if (c == '\n') {
        escaped += "\\n";
      } else if (c == '\r') {
        escaped += "\\r";
      } else if (c == '\t') {
        escaped += "\\t";
      } else {
        const auto byte = static_cast<unsigned char>(c);
        escaped += "\\x";
        escaped += kHex[byte >> 4];
        escaped += kHex[byte & 15];
      }
    }
    return escaped;
  }

  bool failed_ = false;
  std::string message_;
};

}  // namespace softao

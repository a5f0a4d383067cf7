// The one error the evaluation raises: a bad input, reported as FILE:LINE: message.
#pragma once

#include <stdexcept>
#include <string>

namespace gpsatt::eval {

class EvalError : public std::runtime_error {
 public:
  // line 0 means "the file as a whole" (missing file, empty file).
  EvalError(const std::string& file, long line, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
        file_(file),
        line_(line),
        message_(message) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  long line_;
  std::string message_;
};

}  // namespace gpsatt::eval

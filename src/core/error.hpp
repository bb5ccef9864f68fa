#pragma once
// Errors for bad input: every one carries where (file, line) and what to do, and the command line
// prints it as a single line on stderr before exiting non-zero (docs/cli.md).
#include <stdexcept>
#include <string>

namespace shearperm {

/// Bad user input (file content, option value). `what()` is the whole one-line message:
/// "FILE:LINE: PROBLEM; HINT" (line omitted when 0).
class InputError : public std::runtime_error {
public:
  InputError(const std::string& file, long line, const std::string& problem, const std::string& hint = "");
  InputError(const std::string& problem, const std::string& hint = "");  // no file involved (an option)
};

/// `text` on one line: a newline becomes \\n and any other control character \\xHH, so that a message
/// quoting a damaged file or a library's own text still prints as one line (docs/cli.md).
std::string one_line(const std::string& text);

/// A failure of the environment (cannot write, external library refused).
class RuntimeError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

}  // namespace shearperm

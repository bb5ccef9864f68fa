#include "core/error.hpp"

#include <fmt/format.h>

namespace shearperm {

// libFuzzer found toml++ messages that quote the newline they stopped at
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return out;
}

namespace {
std::string compose(const std::string& file, long line, const std::string& problem, const std::string& hint) {
  std::string where;
  if (!file.empty()) where = line > 0 ? fmt::format("{}:{}: ", file, line) : file + ": ";
  return one_line(hint.empty() ? where + problem : fmt::format("{}{}; {}", where, problem, hint));
}
}  // namespace

InputError::InputError(const std::string& file, long line, const std::string& problem, const std::string& hint)
    : std::runtime_error(compose(file, line, problem, hint)) {}
InputError::InputError(const std::string& problem, const std::string& hint)
    : std::runtime_error(compose("", 0, problem, hint)) {}

}  // namespace shearperm

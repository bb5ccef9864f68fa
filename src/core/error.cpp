#include "core/error.hpp"

#include <fmt/format.h>

namespace shearperm {
namespace {
std::string compose(const std::string& file, long line, const std::string& problem, const std::string& hint) {
  std::string where;
  if (!file.empty()) where = line > 0 ? fmt::format("{}:{}: ", file, line) : file + ": ";
  return hint.empty() ? where + problem : fmt::format("{}{}; {}", where, problem, hint);
}
}  // namespace

InputError::InputError(const std::string& file, long line, const std::string& problem, const std::string& hint)
    : std::runtime_error(compose(file, line, problem, hint)) {}
InputError::InputError(const std::string& problem, const std::string& hint)
    : std::runtime_error(compose("", 0, problem, hint)) {}

}  // namespace shearperm

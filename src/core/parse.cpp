#include "core/parse.hpp"

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace shearperm {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t pos = s.find(sep, start);
    out.push_back(s.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start));
    if (pos == std::string_view::npos) return out;
    start = pos + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> out;
  for (auto field : split(s, ' '))
    for (auto part : split(field, '\t'))
      if (!trim(part).empty()) out.push_back(trim(part));
  return out;
}

double parse_finite_double(std::string_view text, const SourcePos& where, std::string_view field) {
  const std::string_view t = trim(text);
  double value = 0.0;
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  if (!t.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (t.empty() || ec != std::errc() || ptr != end) {
    throw InputError(where.file, where.line,
                     "field '" + std::string(field) + "' = '" + std::string(t) + "' is not a number",
                     "write a decimal number such as 1.5e-3");
  }
  if (!std::isfinite(value)) {
    throw InputError(where.file, where.line, "field '" + std::string(field) + "' is " + std::string(t),
                     "only finite numbers are accepted");
  }
  return value;
}

long parse_positive_int(std::string_view text, const SourcePos& where, std::string_view field) {
  const std::string_view t = trim(text);
  long value = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size() || value <= 0) {
    throw InputError(where.file, where.line,
                     "field '" + std::string(field) + "' = '" + std::string(t) + "' is not a positive integer");
  }
  return value;
}

template <std::size_t N>
std::array<double, N> parse_double_list(std::string_view text, char sep, const SourcePos& where,
                                        std::string_view field) {
  const auto parts = split(trim(text), sep);
  if (parts.size() != N) {
    throw InputError(where.file, where.line,
                     std::string(field) + " needs " + std::to_string(N) + " numbers, got " +
                         std::to_string(parts.size()) + " in '" + std::string(text) + "'");
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = parse_finite_double(parts[i], where, field);
  return out;
}

template std::array<double, 6> parse_double_list<6>(std::string_view, char, const SourcePos&, std::string_view);

}  // namespace shearperm

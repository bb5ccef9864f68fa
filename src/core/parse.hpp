#pragma once
// Strict text-to-number parsing: the whole field must be a finite number, else InputError naming
// the file, the line and the field.
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace shearperm {

/// Where a field comes from, for error messages.
struct SourcePos {
  std::string file;
  long line = 0;
};

/// Whitespace-trimmed view.
std::string_view trim(std::string_view s);

/// Splits on `sep` (no quoting: the project's CSV files hold numbers and plain names only).
std::vector<std::string_view> split(std::string_view s, char sep);

/// Splits on runs of spaces and tabs, dropping empty fields (MetaImage header values).
std::vector<std::string_view> split_whitespace(std::string_view s);

/// Parses a finite double; throws InputError("… 'field' is not a finite number …").
double parse_finite_double(std::string_view text, const SourcePos& where, std::string_view field);

/// Parses a strictly positive integer.
long parse_positive_int(std::string_view text, const SourcePos& where, std::string_view field);

/// Parses "a,b,c,…" into exactly N finite doubles (used for --box and header vectors).
template <std::size_t N>
std::array<double, N> parse_double_list(std::string_view text, char sep, const SourcePos& where,
                                        std::string_view field);

}  // namespace shearperm

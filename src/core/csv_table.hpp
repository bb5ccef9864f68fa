#pragma once
// A numeric CSV table (the shear run's snapshots and contact lists): one header row of column
// names, rows of finite numbers, leading "# key: value" metadata lines.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace shearperm {

struct CsvTable {
  std::string file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[c][row]
  std::map<std::string, std::string> metadata;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  /// The named column; throws InputError naming the file when it is missing.
  const std::vector<double>& column(const std::string& name) const;
  /// A metadata value as a number; throws InputError when missing or not a number.
  double number(const std::string& key) const;
};

/// Throws InputError (file, line, what) for an unreadable file, no header, a duplicated column, a
/// row of the wrong length or a field that is not a finite number.
CsvTable read_csv_table(const std::filesystem::path& path);

}  // namespace shearperm

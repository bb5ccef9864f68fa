#include "core/csv_table.hpp"

#include <fstream>

#include "core/error.hpp"
#include "core/parse.hpp"

namespace shearperm {

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return columns[c];
  throw InputError(file, 0, "no column '" + name + "'", "was it written by this version of shearperm?");
}

double CsvTable::number(const std::string& key) const {
  const auto it = metadata.find(key);
  if (it == metadata.end()) throw InputError(file, 0, "no '# " + key + ":' metadata line", "was it written by this version of shearperm?");
  return parse_finite_double(it->second, SourcePos{file, 0}, key);
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  CsvTable t;
  t.file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(t.file, 0, "cannot open the table", "check the path");
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view s = trim(line);
    if (s.empty()) continue;
    if (s.front() == '#') {
      const std::string_view body = trim(s.substr(1));
      if (const auto colon = body.find(':'); colon != std::string_view::npos)
        t.metadata[std::string(trim(body.substr(0, colon)))] = std::string(trim(body.substr(colon + 1)));
      continue;
    }
    const auto fields = split(s, ',');
    if (t.names.empty()) {
      for (auto f : fields) {
        const std::string name(trim(f));
        for (const auto& n : t.names)
          if (n == name) throw InputError(t.file, line_no, "column '" + name + "' appears twice");
        t.names.push_back(name);
      }
      t.columns.assign(t.names.size(), {});
      continue;
    }
    if (fields.size() != t.names.size())
      throw InputError(t.file, line_no, std::to_string(fields.size()) + " fields where the header has " + std::to_string(t.names.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) t.columns[c].push_back(parse_finite_double(trim(fields[c]), SourcePos{t.file, line_no}, t.names[c]));
  }
  if (t.names.empty()) throw InputError(t.file, line_no, "no header row", "the first non-# line names the columns");
  return t;
}

}  // namespace shearperm

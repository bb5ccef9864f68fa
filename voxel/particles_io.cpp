#include "voxel/particles_io.hpp"

#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"

namespace shearperm::voxel {
namespace {

void parse_metadata(std::string_view body, const SourcePos& where, Packing& packing) {
  const auto colon = body.find(':');
  if (colon == std::string_view::npos) return;  // a free comment
  const std::string key(trim(body.substr(0, colon)));
  const std::string_view value = trim(body.substr(colon + 1));
  if (key == "box") {
    const auto v = parse_double_list<6>(value, ',', where, "box");
    packing.box = Box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  } else if (key == "periodic") {
    packing.periodic = parse_periodic_axes(std::string(value), fmt::format("{}:{}", where.file, where.line));
  } else if (key == "strain") {
    packing.strain = parse_finite_double(value, where, "strain");
  }
}

}  // namespace

std::array<bool, 3> parse_periodic_axes(const std::string& text, const std::string& where) {
  std::array<bool, 3> flags{false, false, false};
  if (text == "none" || text.empty()) return flags;
  for (char c : text) {
    if (c == ',' || c == ' ') continue;
    if (c < 'x' || c > 'z')
      throw InputError(where + ": periodic axes '" + text + "' contain '" + std::string(1, c) + "'",
                       "use letters x, y, z (e.g. xz) or none");
    flags[c - 'x'] = true;
  }
  return flags;
}

Packing read_particles_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(file, 0, "cannot open the particle file", "check the path and permissions");

  Packing packing;
  std::string line;
  long line_no = 0;
  std::vector<std::string> columns;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty()) continue;
    if (t.front() == '#') {
      parse_metadata(t.substr(1), SourcePos{file, line_no}, packing);
      continue;
    }
    for (auto c : split(t, ',')) columns.emplace_back(trim(c));
    break;
  }
  if (columns.empty()) throw InputError(file, line_no, "no header row", "the first non-# line must name the columns, e.g. x,y,z,r");

  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (!col.emplace(columns[i], i).second)
      throw InputError(file, line_no, "column '" + columns[i] + "' appears twice in the header");
  }
  std::array<std::size_t, 4> need{};
  const char* required[4] = {"x", "y", "z", "r"};
  for (int i = 0; i < 4; ++i) {
    const auto it = col.find(required[i]);
    if (it == col.end())
      throw InputError(file, line_no, std::string("missing column '") + required[i] + "'",
                       "the header must contain x,y,z,r (metres)");
    need[i] = it->second;
  }

  const long header_line = line_no;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto fields = split(t, ',');
    const SourcePos where{file, line_no};
    if (fields.size() != columns.size())
      throw InputError(file, line_no,
                       fmt::format("{} fields where the header (line {}) has {}", fields.size(), header_line, columns.size()));
    // every field must be numeric, not only the four the voxelizer uses
    for (std::size_t i = 0; i < fields.size(); ++i) (void)parse_finite_double(fields[i], where, columns[i]);
    Sphere s{parse_finite_double(fields[need[0]], where, "x"), parse_finite_double(fields[need[1]], where, "y"),
             parse_finite_double(fields[need[2]], where, "z"), parse_finite_double(fields[need[3]], where, "r")};
    if (!(s.r > 0)) throw InputError(file, line_no, fmt::format("radius r = {} is not positive", s.r), "every particle needs r > 0");
    packing.spheres.push_back(s);
  }
  if (in.bad()) throw InputError(file, line_no, "read error");
  return packing;
}

void write_particles_csv(const std::filesystem::path& path, const Packing& packing) {
  write_file_atomic(path, [&](std::ostream& out) {
    if (packing.box) {
      const Box& b = *packing.box;
      out << fmt::format("# box: {:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]);
    }
    std::string axes;
    for (int a = 0; a < 3; ++a)
      if (packing.periodic[a]) axes += static_cast<char>('x' + a);
    if (!axes.empty()) out << "# periodic: " << axes << "\n";
    if (packing.strain) out << fmt::format("# strain: {:.17g}\n", *packing.strain);
    out << "x,y,z,r\n";
    for (const Sphere& s : packing.spheres) out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g}\n", s.x, s.y, s.z, s.r);
  });
}

}  // namespace shearperm::voxel

#include "upscale/cell_field_json.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace shearperm::upscale {
namespace {

/// The line of byte `offset` in `text` (1-based), for JSON syntax errors.
long line_of(const std::string& text, std::size_t offset) {
  long line = 1;
  for (std::size_t i = 0; i < std::min(offset, text.size()); ++i) line += text[i] == '\n';
  return line;
}

double finite_number(const nlohmann::json& v, const std::string& path, const std::string& where) {
  if (!v.is_number()) throw InputError(path, 0, where + " is not a number", "give permeabilities in m² and lengths in m as JSON numbers");
  return v.get<double>();
}

/// One cell's entry: a number (isotropic), [kx, ky, kz], or [xx, yy, zz, yz, xz, xy] (Voigt order).
Eigen::Matrix3d cell_tensor(const nlohmann::json& v, const std::string& path, std::size_t c) {
  const std::string where = fmt::format("k[{}]", c);
  if (v.is_number()) {
    const double k = finite_number(v, path, where);
    if (k < 0) throw InputError(path, 0, fmt::format("{} = {} is negative", where, k), "give k >= 0 in m² (0 for a closed cell)");
    return k * Eigen::Matrix3d::Identity();
  }
  if (!v.is_array() || (v.size() != 3 && v.size() != 6))
    throw InputError(path, 0, where + " is neither a number, [kx, ky, kz] nor six tensor components", "give k, [kx, ky, kz] or [xx, yy, zz, yz, xz, xy] in m²");
  std::vector<double> e;
  for (std::size_t i = 0; i < v.size(); ++i) e.push_back(finite_number(v[i], path, fmt::format("{}[{}]", where, i)));
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  k(0, 0) = e[0], k(1, 1) = e[1], k(2, 2) = e[2];
  if (e.size() == 6) k(1, 2) = k(2, 1) = e[3], k(0, 2) = k(2, 0) = e[4], k(0, 1) = k(1, 0) = e[5];
  return k;
}

}  // namespace

CellField read_cell_field_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the field file", "give FIELD.json with cells, cell_size and k");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, line_of(text, e.byte), "not valid JSON", "check the brackets and commas near this line");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number beyond double (libFuzzer)
    throw InputError(path, 0, std::string("not usable JSON: ") + e.what(), "write numbers as plain decimals within double range");
  }
  for (const char* key : {"cells", "cell_size", "k"})
    if (!j.is_object() || !j.contains(key)) throw InputError(path, 0, fmt::format("no '{}' entry", key), "give cells [nx, ny, nz], cell_size [m, m, m] and k (one entry per cell, x fastest)");
  for (const char* key : {"cells", "cell_size"})
    if (!j[key].is_array() || j[key].size() != 3) throw InputError(path, 0, fmt::format("'{}' is not a list of three numbers", key), "give [x, y, z]");
  if (!j["k"].is_array()) throw InputError(path, 0, "'k' is not a list", "give one entry per cell, x fastest");
  CellField f;
  for (int a = 0; a < 3; ++a) {
    const double n = finite_number(j["cells"][a], path, fmt::format("cells[{}]", a));
    if (n != std::floor(n) || n < 1 || n > 1e6) throw InputError(path, 0, fmt::format("cells[{}] = {} is not a positive whole count", a, n), "give [nx, ny, nz] >= 1");
    f.cells[a] = static_cast<int>(n);
    f.cell_size[a] = finite_number(j["cell_size"][a], path, fmt::format("cell_size[{}]", a));
  }
  for (std::size_t c = 0; c < j["k"].size(); ++c) f.k.push_back(cell_tensor(j["k"][c], path, c));
  validate(f, path);
  return f;
}


}  // namespace shearperm::upscale

#pragma once
// Shared pieces of the DEM scene readers (scene.cpp: `dem` verification scenes; shear_scene.cpp:
// the shear test): typed TOML access that fails with "FILE:LINE: problem; hint", the material table,
// the integrator settings of [run], and --set overrides. Internal to shearperm_dem (toml++ stays
// behind these two .cpp files).
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"
#include "dem/world.hpp"

namespace shearperm::dem::scene_toml {

struct Reader {
  std::string file;

  long line_of(const toml::node& n) const { return static_cast<long>(n.source().begin.line); }

  [[noreturn]] void fail(const toml::node& n, const std::string& problem, const std::string& hint = "") const {
    throw InputError(file, line_of(n), problem, hint);
  }

  void only_keys(const toml::table& t, const std::string& section, const std::set<std::string>& allowed) const {
    for (auto&& [key, value] : t)
      if (!allowed.count(std::string(key.str()))) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(value, "unknown key '" + std::string(key.str()) + "' in [" + section + "]", "allowed: " + list);
      }
  }

  std::optional<double> number(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) fail(*n, "'" + key + "' must be a finite number");
    return v;
  }

  double required(const toml::table& t, const std::string& key, const std::string& section) const {
    const auto v = number(t, key);
    if (!v) fail(t, "[" + section + "] needs '" + key + "'");
    return *v;
  }

  std::optional<Vec3> vector(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) fail(*n, "'" + key + "' must be an array of 3 numbers");
    Vec3 v;
    for (int c = 0; c < 3; ++c) {
      const auto x = (*a)[static_cast<std::size_t>(c)].value<double>();
      if (!x || !std::isfinite(*x)) fail(*n, "'" + key + "' must be an array of 3 finite numbers");
      v[c] = *x;
    }
    return v;
  }

  std::optional<std::string> text(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto s = n->value<std::string>();
    if (!s) fail(*n, "'" + key + "' must be a string");
    return s;
  }

  std::optional<bool> flag(const toml::table& t, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const auto b = n->value<bool>();
    if (!b) fail(*n, "'" + key + "' must be true or false");
    return b;
  }

  /// The tables of an array of tables `[[name]]` (none when absent).
  std::vector<const toml::table*> tables(const toml::table& root, const std::string& name) const {
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(name);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) fail(*n, "'" + name + "' must be written [[" + name + "]] (an array of tables)");
    for (const toml::node& e : *a) {
      if (!e.as_table()) fail(e, "each [[" + name + "]] entry must be a table");
      out.push_back(e.as_table());
    }
    return out;
  }
};

/// [[material]] / [material]: name, young | shear_modulus, poisson, density, friction, restitution | damping.
Material read_material(const Reader& rd, const toml::table& t);

/// The integrator keys of [run] (dt, safety, tangential, mass_damping, gravity, skin,
/// damping_components, damping_mass, record_contacts, contact_kernel); the caller checks the
/// table's other keys.
void read_settings(const Reader& rd, const toml::table& t, Settings& s);
extern const std::set<std::string> kSettingsKeys;

/// Parses the file and applies the overrides ("section.key=value", "section[N].key=value").
toml::table parse_with_overrides(const std::filesystem::path& path, const std::vector<std::string>& overrides);

}  // namespace shearperm::dem::scene_toml

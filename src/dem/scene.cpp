#include "dem/scene.hpp"

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "dem/scene_toml.hpp"
#include "core/error.hpp"
#include "dem/restitution.hpp"

namespace shearperm::dem {
namespace scene_toml {

Material read_material(const Reader& rd, const toml::table& t) {
  rd.only_keys(t, "material", {"name", "young", "shear_modulus", "poisson", "density", "friction", "restitution", "damping"});
  Material m;
  const auto name = rd.text(t, "name");
  if (!name) rd.fail(t, "[[material]] needs 'name'");
  m.name = *name;
  m.poisson = rd.required(t, "poisson", "material");
  const auto young = rd.number(t, "young"), shear = rd.number(t, "shear_modulus");
  if (young && shear) rd.fail(t, "material '" + m.name + "': give young or shear_modulus, not both");
  if (!young && !shear) rd.fail(t, "material '" + m.name + "' needs young or shear_modulus");
  m.shear_modulus = shear ? *shear : *young / (2 * (1 + m.poisson));
  m.density = rd.required(t, "density", "material");
  m.friction = rd.number(t, "friction").value_or(0.0);
  const auto e = rd.number(t, "restitution"), damping = rd.number(t, "damping");
  if (e && damping) rd.fail(t, "material '" + m.name + "': give restitution or damping, not both");
  if (e && !(*e > 0 && *e <= 1)) rd.fail(*t.get("restitution"), "restitution must be in (0, 1]");
  m.damping = e ? damping_from_restitution(*e) : damping.value_or(0.0);
  if (!(m.shear_modulus > 0)) rd.fail(t, "material '" + m.name + "': the modulus must be positive");
  if (!(m.density > 0)) rd.fail(t, "material '" + m.name + "': density must be positive");
  if (!(m.poisson > -1 && m.poisson < 0.5)) rd.fail(t, "material '" + m.name + "': poisson must be in (-1, 0.5)");
  if (m.friction < 0 || m.damping < 0) rd.fail(t, "material '" + m.name + "': friction and damping must be >= 0");
  return m;
}

const std::set<std::string> kSettingsKeys = {"dt", "safety", "tangential", "mass_damping", "gravity", "skin", "damping_components",
                                            "damping_mass", "record_contacts", "contact_kernel"};

void read_settings(const Reader& rd, const toml::table& t, Settings& s) {
  s.dt = rd.number(t, "dt").value_or(0.0);
  if (t.get("dt") && !(s.dt > 0)) rd.fail(*t.get("dt"), "dt must be positive (leave it out for the automatic step)");
  s.safety = rd.number(t, "safety").value_or(s.safety);
  s.mass_damping = rd.number(t, "mass_damping").value_or(0.0);
  s.skin = rd.number(t, "skin").value_or(0.0);
  s.gravity = rd.vector(t, "gravity").value_or(Vec3::Zero());
  s.record_contacts = rd.flag(t, "record_contacts").value_or(s.record_contacts);
  if (const auto law = rd.text(t, "tangential")) {
    if (*law == "thornton-randall") s.tangential = TangentialModel::thornton_randall;
    else if (*law == "mindlin") s.tangential = TangentialModel::mindlin;
    else rd.fail(*t.get("tangential"), "tangential must be \"thornton-randall\" or \"mindlin\"");
  }
  if (const auto c = rd.text(t, "damping_components")) {
    if (*c == "normal+tangential") s.damping = {true, true};
    else if (*c == "normal") s.damping = {true, false};
    else if (*c == "tangential") s.damping = {false, true};
    else if (*c == "none") s.damping = {false, false};
    else rd.fail(*t.get("damping_components"), "damping_components must be normal+tangential, normal, tangential or none");
  }
  if (const auto k = rd.text(t, "contact_kernel")) {
    if (*k == "scalar") s.contact_kernel = ContactKernel::scalar;
    else if (*k == "vector") s.contact_kernel = ContactKernel::vector;
    else rd.fail(*t.get("contact_kernel"), "contact_kernel must be \"scalar\" (one pair at a time) or \"vector\" (2-8 pairs at a time, by the CPU)");
  }
  if (const auto m = rd.text(t, "damping_mass")) {
    if (*m == "reduced") s.damping_mass = DampingMass::reduced;
    else if (*m == "lighter") s.damping_mass = DampingMass::lighter;
    else rd.fail(*t.get("damping_mass"), "damping_mass must be \"reduced\" (m1 m2/(m1+m2)) or \"lighter\" (the smaller mass)");
  }
}

namespace {

void apply_override(toml::table& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw InputError("--set " + text + ": expected section.key=value", "e.g. --set run.duration=1e-3");
  const std::string path = text.substr(0, eq), value = text.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    try {
      parsed = toml::parse("v = \"" + value + "\"");  // a bare word is taken as a string
    } catch (const toml::parse_error& e) {
      throw InputError("--set " + text + ": the value is not TOML", std::string(e.description()));
    }
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.size() < 2) throw InputError("--set " + text + ": expected section.key=value", "e.g. --set run.duration=1e-3");
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    std::string name = parts[k];
    long index = -1;
    if (const auto b = name.find('['); b != std::string::npos) {
      index = std::stol(name.substr(b + 1));
      name = name.substr(0, b);
    }
    toml::node* n = t->get(name);
    if (index >= 0) {
      toml::array* a = n ? n->as_array() : nullptr;
      if (!a || index >= static_cast<long>(a->size()) || !a->get(static_cast<std::size_t>(index))->as_table())
        throw InputError("--set " + text + ": the scene has no [[" + name + "]] number " + std::to_string(index), "count from 0");
      t = a->get(static_cast<std::size_t>(index))->as_table();
    } else {
      if (!n) n = &t->insert_or_assign(name, toml::table{}).first->second;
      if (!n->as_table()) throw InputError("--set " + text + ": '" + name + "' is not a section", "use section[N].key for [[" + name + "]] entries");
      t = n->as_table();
    }
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

}  // namespace

toml::table parse_with_overrides(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(path.string(), static_cast<long>(e.source().begin.line), std::string(e.description()), "fix the TOML syntax");
  }
  for (const std::string& o : overrides) apply_override(root, o);
  return root;
}

}  // namespace scene_toml

namespace {

using scene_toml::Reader;
using scene_toml::read_material;

int material_index(const Reader& rd, const toml::table& t, const std::map<std::string, int>& names, const std::string& section) {
  const auto name = rd.text(t, "material");
  if (!name) rd.fail(t, "[" + section + "] needs 'material'");
  const auto it = names.find(*name);
  if (it == names.end()) rd.fail(*t.get("material"), "unknown material '" + *name + "'", "define it in a [[material]] table");
  return it->second;
}

void read_run(const Reader& rd, const toml::table& t, Scene& s) {
  std::set<std::string> keys = scene_toml::kSettingsKeys;
  keys.insert({"duration", "history_every", "checkpoint_every"});
  rd.only_keys(t, "run", keys);
  s.duration = rd.required(t, "duration", "run");
  if (!(s.duration > 0)) rd.fail(*t.get("duration"), "duration must be positive");
  scene_toml::read_settings(rd, t, s.settings);
  s.history_every = static_cast<long>(rd.number(t, "history_every").value_or(0.0));
  s.checkpoint_every = static_cast<long>(rd.number(t, "checkpoint_every").value_or(0.0));
}

void read_particle(const Reader& rd, const toml::table& t, const std::map<std::string, int>& names, Scene& s) {
  rd.only_keys(t, "particle", {"material", "position", "radius", "velocity", "angular_velocity", "motion", "body"});
  const int mat = material_index(rd, t, names, "particle");
  const auto x = rd.vector(t, "position");
  if (!x) rd.fail(t, "[[particle]] needs 'position'");
  const double r = rd.required(t, "radius", "particle");
  if (!(r > 0)) rd.fail(*t.get("radius"), "radius must be positive");
  s.particles.add(*x, r, mat, s.materials[static_cast<std::size_t>(mat)].density);
  s.particles.velocity.back() = rd.vector(t, "velocity").value_or(Vec3::Zero());
  s.particles.angular_velocity.back() = rd.vector(t, "angular_velocity").value_or(Vec3::Zero());
  if (const auto motion = rd.text(t, "motion")) {
    if (*motion == "fixed") s.particles.motion.back() = Motion::fixed;
    else if (*motion == "driven") {
      s.particles.motion.back() = Motion::driven;
      s.particles.driven_velocity.back() = s.particles.velocity.back();
      s.particles.driven_angular_velocity.back() = s.particles.angular_velocity.back();
    } else if (*motion != "free") rd.fail(*t.get("motion"), "motion must be free, fixed or driven");
  }
  if (const auto b = rd.number(t, "body")) {
    if (*b < 0 || *b != std::floor(*b) || static_cast<std::size_t>(*b) >= s.bodies.size())
      rd.fail(*t.get("body"), "body must be the index (from 0) of a [[body]] table");
    s.bodies[static_cast<std::size_t>(*b)].members.push_back(static_cast<int>(s.particles.size() - 1));
  }
}

}  // namespace

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides, const PackingReader& read_packing) {
  Reader rd{path.string()};
  toml::table root = scene_toml::parse_with_overrides(path, overrides);
  rd.only_keys(root, "top level", {"material", "particle", "packing", "plane", "box", "run", "body"});

  Scene s;
  s.source = path.string();
  std::map<std::string, int> names;
  for (const toml::table* t : rd.tables(root, "material")) {
    Material m = read_material(rd, *t);
    if (names.count(m.name)) rd.fail(*t, "material '" + m.name + "' is defined twice");
    names[m.name] = static_cast<int>(s.materials.size());
    s.materials.push_back(m);
  }
  if (s.materials.empty()) throw InputError(path.string(), 0, "no [[material]]", "define at least one material");

  const toml::table* run = root.get_as<toml::table>("run");
  if (!run) throw InputError(path.string(), 0, "no [run] section", "give at least [run] duration");
  read_run(rd, *run, s);

  for (const toml::table* t : rd.tables(root, "body")) {
    rd.only_keys(*t, "body", {"driven", "velocity", "force"});
    RigidBody b;
    const std::string axes = rd.text(*t, "driven").value_or("xyz");
    b.driven = {false, false, false};
    if (axes != "none")
      for (char c : axes) {
        if (c < 'x' || c > 'z') rd.fail(*t->get("driven"), "driven must name axes among x, y, z (or \"none\")");
        b.driven[static_cast<std::size_t>(c - 'x')] = true;
      }
    b.velocity = rd.vector(*t, "velocity").value_or(Vec3::Zero());
    b.external_force = rd.vector(*t, "force").value_or(Vec3::Zero());
    s.bodies.push_back(b);
  }
  for (const toml::table* t : rd.tables(root, "particle")) read_particle(rd, *t, names, s);
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    if (s.bodies[k].members.empty()) throw InputError(path.string(), 0, "[[body]] " + std::to_string(k) + " has no particles", "give particles body = " + std::to_string(k));
  if (const toml::table* pk = root.get_as<toml::table>("packing")) {
    rd.only_keys(*pk, "packing", {"file", "material", "velocity"});
    const int mat = material_index(rd, *pk, names, "packing");
    const auto file = rd.text(*pk, "file");
    if (!file) rd.fail(*pk, "[packing] needs 'file'");
    const std::filesystem::path csv = std::filesystem::path(*file).is_absolute() ? std::filesystem::path(*file) : path.parent_path() / *file;
    const Vec3 v = rd.vector(*pk, "velocity").value_or(Vec3::Zero());
    for (const auto& row : read_packing(csv)) {
      s.particles.add(Vec3(row[0], row[1], row[2]), row[3], mat, s.materials[static_cast<std::size_t>(mat)].density);
      s.particles.velocity.back() = v;
    }
  }
  for (const toml::table* t : rd.tables(root, "plane")) {
    rd.only_keys(*t, "plane", {"material", "point", "normal"});
    Plane pl;
    pl.material = material_index(rd, *t, names, "plane");
    pl.point = rd.vector(*t, "point").value_or(Vec3::Zero());
    const auto normal = rd.vector(*t, "normal");
    if (!normal || !(normal->norm() > 0)) rd.fail(*t, "[[plane]] needs a non-zero 'normal'");
    pl.normal = normal->normalized();
    s.planes.push_back(pl);
  }
  if (const toml::table* b = root.get_as<toml::table>("box")) {
    rd.only_keys(*b, "box", {"lo", "hi", "periodic"});
    const auto lo = rd.vector(*b, "lo"), hi = rd.vector(*b, "hi");
    if (!lo || !hi) rd.fail(*b, "[box] needs 'lo' and 'hi'");
    s.box.lo = *lo, s.box.hi = *hi;
    const std::string axes = rd.text(*b, "periodic").value_or("none");
    if (axes != "none")
      for (char c : axes) {
        if (c < 'x' || c > 'z') rd.fail(*b->get("periodic"), "periodic must name axes among x, y, z (or \"none\")");
        s.box.periodic[static_cast<std::size_t>(c - 'x')] = true;
      }
    for (int a = 0; a < 3; ++a)
      if (s.box.periodic[a] && !(s.box.hi[a] > s.box.lo[a])) rd.fail(*b, "[box] hi must exceed lo along periodic axes");
  }
  if (s.particles.size() == 0) throw InputError(path.string(), 0, "the scene has no particles", "add [[particle]] tables or a [packing]");
  return s;
}

}  // namespace shearperm::dem

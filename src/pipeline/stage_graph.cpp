#include "pipeline/stage_graph.hpp"

#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "core/code_version.hpp"
#include "core/hash.hpp"

namespace shearperm::pipeline {

namespace {

nlohmann::json map_json(const std::map<std::string, std::string>& m) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

std::map<std::string, std::string> json_map(const nlohmann::json& j, const char* key) {
  std::map<std::string, std::string> m;
  if (j.is_object() && j.contains(key) && j[key].is_object())
    for (const auto& [k, v] : j[key].items())
      if (v.is_string()) m[k] = v.get<std::string>();
  return m;
}

/// A value for a message: short values whole, long ones (the shear scene's text) by a hash.
std::string shown(const std::string& value) {
  if (value.size() <= 40 && value.find('\n') == std::string::npos) return value.empty() ? "(none)" : value;
  return "#" + fnv1a_hex(value);
}

void compare(const char* what, const std::map<std::string, std::string>& before, const std::map<std::string, std::string>& now,
             bool show_values, std::vector<std::string>& out) {
  std::set<std::string> keys;
  for (const auto& [k, v] : before) keys.insert(k);
  for (const auto& [k, v] : now) keys.insert(k);
  for (const std::string& k : keys) {
    const auto b = before.find(k), n = now.find(k);
    if (b == before.end())
      out.push_back(fmt::format("{} {} is new", what, k));
    else if (n == now.end())
      out.push_back(fmt::format("{} {} is no longer read", what, k));
    else if (b->second != n->second)
      out.push_back(show_values ? fmt::format("{} {} changed: {} -> {}", what, k, shown(b->second), shown(n->second)) : fmt::format("{} {} changed", what, k));
  }
}

}  // namespace

nlohmann::json StageBasis::to_json() const { return {{"inputs", map_json(inputs)}, {"parameters", map_json(parameters)}, {"code", map_json(code)}}; }

StageBasis StageBasis::from_json(const nlohmann::json& j) { return {json_map(j, "inputs"), json_map(j, "parameters"), json_map(j, "code")}; }

StageGraph::StageGraph(std::vector<StageDecl> stages) : stages_(std::move(stages)) {
  std::set<std::string> seen;
  std::set<std::string> all;
  for (const StageDecl& s : stages_)
    if (!all.insert(s.name).second) throw std::logic_error("stage graph: stage '" + s.name + "' is declared twice");
  for (const StageDecl& s : stages_) {
    for (const std::string& in : s.inputs) {
      if (!all.count(in)) throw std::logic_error("stage graph: stage '" + s.name + "' reads '" + in + "', which no stage declares");
      if (!seen.count(in)) throw std::logic_error("stage graph: stage '" + s.name + "' reads '" + in + "', which is declared after it (a cycle or a wrong order)");
    }
    seen.insert(s.name);
  }
}

bool StageGraph::has(const std::string& name) const {
  for (const StageDecl& s : stages_)
    if (s.name == name) return true;
  return false;
}

std::size_t StageGraph::index(const std::string& name) const {
  for (std::size_t i = 0; i < stages_.size(); ++i)
    if (stages_[i].name == name) return i;
  throw std::logic_error("stage graph: no stage '" + name + "'");
}

const StageDecl& StageGraph::stage(const std::string& name) const { return stages_[index(name)]; }

std::vector<std::string> StageGraph::downstream(const std::string& name) const {
  std::set<std::string> reached{name};
  std::vector<std::string> out{name};
  for (std::size_t i = index(name) + 1; i < stages_.size(); ++i)  // run order is a topological order
    for (const std::string& in : stages_[i].inputs)
      if (reached.count(in)) {
        reached.insert(stages_[i].name), out.push_back(stages_[i].name);
        break;
      }
  return out;
}

std::map<std::string, StageBasis> StageGraph::bases(const std::map<std::string, std::string>& parameters,
                                                    const std::map<std::string, std::string>& code) const {
  std::map<std::string, StageBasis> out;
  std::map<std::string, std::string> fingerprint;
  for (const StageDecl& s : stages_) {
    StageBasis b;
    for (const std::string& in : s.inputs) b.inputs[in] = fingerprint.at(in);
    for (const std::string& p : s.parameters) {
      const auto it = parameters.find(p);
      b.parameters[p] = it == parameters.end() ? "" : it->second;
    }
    for (const std::string& unit : s.code) b.code[unit] = unit_hash(code, unit);
    fingerprint[s.name] = fingerprint_of(s.name, b);
    out[s.name] = std::move(b);
  }
  return out;
}

nlohmann::json StageGraph::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const StageDecl& s : stages_)
    list.push_back({{"name", s.name}, {"inputs", s.inputs}, {"parameters", s.parameters}, {"code", s.code}, {"outputs", s.outputs}});
  return list;
}

std::string fingerprint_of(const std::string& stage, const StageBasis& basis) {
  std::string text = "stage " + stage + "\n";
  for (const auto& [k, v] : basis.inputs) text += "input " + k + " " + v + "\n";
  for (const auto& [k, v] : basis.parameters) text += "parameter " + k + "=" + v + "\n";
  for (const auto& [k, v] : basis.code) text += "code " + k + " " + v + "\n";
  return fnv1a_hex(text);
}

std::vector<std::string> basis_changes(const StageBasis& recorded, const StageBasis& now) {
  std::vector<std::string> out;
  compare("input", recorded.inputs, now.inputs, false, out);
  compare("parameter", recorded.parameters, now.parameters, true, out);
  compare("code of", recorded.code, now.code, false, out);
  return out;
}

}  // namespace shearperm::pipeline

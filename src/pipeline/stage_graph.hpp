#pragma once
// The campaign as a declared stage graph: each stage names its inputs (the stages whose outputs
// it reads), its parameters (the scene and [campaign] keys it reads), the code units it calls
// (core/code_version.hpp) and its outputs. Its fingerprint is made from those declarations alone:
// the inputs' fingerprints, the parameters' values and the code units' hashes. A change to any of
// them therefore reruns that stage and, through the inputs' fingerprints, exactly the stages
// downstream of it, and nothing else.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearperm::pipeline {

struct StageDecl {
  std::string name;
  std::vector<std::string> inputs;      // stages whose outputs this one reads
  std::vector<std::string> parameters;  // keys it reads ("scene": the whole shear scene)
  std::vector<std::string> code;        // code units it calls
  std::vector<std::string> outputs;     // files it writes, relative to OUT/ (checked to exist)
};

/// What a stage's fingerprint is made of, resolved: the values its declarations name.
struct StageBasis {
  std::map<std::string, std::string> inputs, parameters, code;
  nlohmann::json to_json() const;
  static StageBasis from_json(const nlohmann::json& j);  // a missing part reads as empty
};

/// The declared stages in run order. Throws std::logic_error (a programming error, not bad input)
/// for a duplicate stage, an input that names no stage, or one declared after the stage that
/// reads it (a cycle, or an order that would run a stage before its input).
class StageGraph {
public:
  explicit StageGraph(std::vector<StageDecl> stages);

  const std::vector<StageDecl>& stages() const { return stages_; }
  const StageDecl& stage(const std::string& name) const;  // throws std::logic_error when absent
  std::size_t index(const std::string& name) const;       // throws std::logic_error when absent
  bool has(const std::string& name) const;

  /// Every stage that reads `name`'s outputs directly or through others, `name` included.
  std::vector<std::string> downstream(const std::string& name) const;

  /// Each stage's basis and fingerprint, from the parameter values and code hashes given (a key
  /// absent from `parameters` reads as "", a unit absent from `code` as "absent").
  std::map<std::string, StageBasis> bases(const std::map<std::string, std::string>& parameters,
                                          const std::map<std::string, std::string>& code) const;

  /// The graph as stages.json lists it: [{name, inputs, parameters, code, outputs}, ...].
  nlohmann::json to_json() const;

private:
  std::vector<StageDecl> stages_;
};

/// The fingerprint of a stage from its basis (16 hex digits).
std::string fingerprint_of(const std::string& stage, const StageBasis& basis);

/// Why a stage whose basis was `recorded` must rerun under `now`: one phrase per difference
/// ("code of lbm changed", "parameter campaign.tau changed: 1 -> 0.8", "input perm changed");
/// empty when they are the same.
std::vector<std::string> basis_changes(const StageBasis& recorded, const StageBasis& now);

}  // namespace shearperm::pipeline

// The campaign's stage graph (src/pipeline/stage_graph.hpp, stages/): a graph with a cycle, a
// missing input or a duplicate is refused; and on the campaign's own graph, changing any one code
// unit, parameter or stage changes the fingerprints of exactly the stages downstream of what
// changed and of no other. The expected sets are written out by hand from the data flow of the
// campaign (docs/campaign.md), not derived from the graph under test.
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/code_version.hpp"
#include "pipeline/campaign.hpp"
#include "pipeline/stage_graph.hpp"

namespace shearperm::pipeline {
namespace {

using Names = std::set<std::string>;

const Names kAll = {"shear", "band", "voxelize", "morph", "spheres", "perm", "cells", "upscale", "kc", "rev", "block", "specimen_cells", "specimen",
                    "crosschecks", "calibrate", "results", "report"};

/// What reruns when a stage's own result changes: the stage and everything that reads it,
/// directly or not (by hand, from what each stage's body reads).
const std::map<std::string, Names>& expected_downstream() {
  static const std::map<std::string, Names> d = {
      {"shear", kAll},
      {"band", {"band", "voxelize", "morph", "spheres", "perm", "cells", "upscale", "kc", "rev", "block", "specimen_cells", "specimen", "crosschecks",
                "calibrate", "results", "report"}},
      {"voxelize", {"voxelize", "morph", "perm", "cells", "upscale", "kc", "rev", "block", "crosschecks", "results", "report"}},
      {"morph", {"morph", "cells", "kc", "crosschecks", "results", "report"}},
      {"spheres", {"spheres", "cells", "results", "report"}},
      {"perm", {"perm", "cells", "upscale", "kc", "block", "crosschecks", "results", "report"}},
      {"cells", {"cells", "report"}},
      {"upscale", {"upscale", "results", "report"}},
      {"kc", {"kc", "results", "report"}},
      {"rev", {"rev", "report"}},
      {"block", {"block", "results", "report"}},
      {"specimen_cells", {"specimen_cells", "specimen", "report"}},
      {"specimen", {"specimen", "report"}},
      {"crosschecks", {"crosschecks", "report"}},
      {"calibrate", {"calibrate", "report"}},
      {"results", {"results", "report"}},
      {"report", {"report"}},
  };
  return d;
}

std::map<std::string, std::string> fingerprints(const StageGraph& g, const std::map<std::string, std::string>& params, const std::map<std::string, std::string>& code) {
  std::map<std::string, std::string> fp;
  for (const auto& [name, basis] : g.bases(params, code)) fp[name] = fingerprint_of(name, basis);
  return fp;
}

Names changed(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b) {
  Names out;
  for (const auto& [name, fp] : a)
    if (b.at(name) != fp) out.insert(name);
  return out;
}

std::map<std::string, std::string> some_parameters(const StageGraph& g) {
  std::map<std::string, std::string> p;
  for (const StageDecl& s : g.stages())
    for (const std::string& key : s.parameters) p[key] = "value of " + key;
  return p;
}

TEST(StageGraph, RefusesACycleAMissingInputAndADuplicate) {
  EXPECT_THROW(StageGraph({{"a", {"b"}, {}, {}, {}}, {"b", {"a"}, {}, {}, {}}}), std::logic_error);  // a cycle
  EXPECT_THROW(StageGraph({{"a", {}, {}, {}, {}}, {"b", {"c"}, {}, {}, {}}}), std::logic_error);      // no such stage
  EXPECT_THROW(StageGraph({{"a", {}, {}, {}, {}}, {"a", {}, {}, {}, {}}}), std::logic_error);        // twice
  EXPECT_THROW(StageGraph({{"a", {"a"}, {}, {}, {}}}), std::logic_error);                            // reads itself
  EXPECT_NO_THROW(StageGraph({{"a", {}, {}, {}, {}}, {"b", {"a"}, {}, {}, {}}}));
}

TEST(StageGraph, TheCampaignHasEveryStageOnce) {
  const StageGraph g = campaign_graph();
  Names names;
  for (const StageDecl& s : g.stages()) names.insert(s.name);
  EXPECT_EQ(names, kAll);
  EXPECT_EQ(g.stages().size(), kAll.size());
}

TEST(StageGraph, AStageChangeReachesExactlyItsDownstream) {
  // a stage's own code file stands for "its result changed": every stage has one
  const StageGraph g = campaign_graph();
  const auto params = some_parameters(g);
  const auto base = fingerprints(g, params, source_hashes());
  for (const auto& [stage, expected] : expected_downstream()) {
    const std::string unit = stage == "report" ? "report" : "stages/" + stage;
    std::map<std::string, std::string> code = source_hashes();
    code[unit] = "changed";
    EXPECT_EQ(changed(base, fingerprints(g, params, code)), expected) << "code of " << unit;
    const std::vector<std::string> reach = g.downstream(stage);
    EXPECT_EQ(Names(reach.begin(), reach.end()), expected) << "StageGraph::downstream(" << stage << ")";
  }
}

TEST(StageGraph, ACodeModuleChangeRerunsTheStagesThatCallItAndTheirDownstream) {
  // by hand: which stages call each module (the shear is not rerun by the voxelizers, the LBM or
  // the upscaling; the pore measures not by the LBM)
  const std::map<std::string, Names> callers = {
      {"lbm", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"voxel", {"voxelize", "morph", "spheres", "perm", "rev", "block", "specimen_cells", "specimen", "crosschecks", "calibrate"}},
      {"upscale", {"upscale", "kc", "block", "specimen"}},
      {"dem", {"shear", "calibrate"}},
      {"foam", {"crosschecks"}},
      {"pipeline/headline", {"upscale", "block", "results"}},
      {"pipeline/rev", {"rev"}},
      {"pipeline/calibrate", {"calibrate"}},
      {"stages/specimen_grid", {"specimen_cells", "specimen"}},
  };
  const StageGraph g = campaign_graph();
  const auto params = some_parameters(g);
  const auto base = fingerprints(g, params, source_hashes());
  for (const auto& [unit, direct] : callers) {
    Names expected;
    for (const std::string& s : direct) expected.insert(expected_downstream().at(s).begin(), expected_downstream().at(s).end());
    std::map<std::string, std::string> code = source_hashes();
    code[unit] = "upgraded";
    EXPECT_EQ(changed(base, fingerprints(g, params, code)), expected) << "code of " << unit;
  }
  // the LBM upgraded: the shear, the cells' images and their pore measures stay
  std::map<std::string, std::string> code = source_hashes();
  code["lbm"] = "upgraded";
  const Names lbm = changed(base, fingerprints(g, params, code));
  for (const char* kept : {"shear", "band", "voxelize", "morph"}) EXPECT_FALSE(lbm.count(kept)) << kept;
}

TEST(StageGraph, AParameterChangeRerunsTheStagesThatReadItAndTheirDownstream) {
  // by hand: which stages read each [campaign] key (campaign.jobs: none, it changes no result)
  const std::map<std::string, Names> readers = {
      {"scene", {"shear", "calibrate"}},
      {"campaign.voxel", {"voxelize", "block", "crosschecks", "calibrate"}},
      {"campaign.strains", {"voxelize", "morph", "spheres", "perm", "cells", "upscale", "kc", "specimen_cells", "specimen", "crosschecks", "calibrate", "results"}},
      {"campaign.axes", {"perm", "cells", "upscale", "kc", "rev", "crosschecks", "calibrate", "results"}},
      {"campaign.tau", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"campaign.collision", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"campaign.boundary", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"campaign.tolerance", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"campaign.max_steps", {"perm", "rev", "block", "specimen_cells", "specimen", "calibrate"}},
      {"campaign.refine", {"upscale", "block"}},
      {"campaign.kc_space", {"kc"}},
      {"campaign.rev_strains", {"rev"}},
      {"campaign.rev_points", {"rev"}},
      {"campaign.block", {"block"}},
      {"campaign.block_strains", {"block"}},
      {"campaign.block_axes", {"block"}},
      {"campaign.crosschecks", {"crosschecks"}},
      {"campaign.specimen", {"specimen_cells", "specimen"}},
      {"campaign.specimen_voxel", {"specimen_cells", "specimen"}},
      {"campaign.specimen_tau", {"specimen_cells", "specimen"}},
      {"campaign.specimen_max_steps", {"specimen_cells", "specimen"}},
      {"campaign.cell_offset", {"band"}},
      {"campaign.calibrate", {"calibrate"}},
      {"campaign.calibrate_voxels", {"calibrate"}},
      {"campaign.calibrate_lbm_size", {"calibrate"}},
      {"campaign.calibrate_taus", {"calibrate"}},
      {"campaign.calibrate_gradients", {"calibrate"}},
      {"campaign.calibrate_stability_steps", {"calibrate"}},
      {"campaign.calibrate_safeties", {"calibrate"}},
      {"campaign.calibrate_inertial_numbers", {"calibrate"}},
      {"campaign.calibrate_dem_seeds", {"calibrate"}},
      {"campaign.calibrate_dem_size", {"calibrate"}},
      {"campaign.calibrate_dem_strain", {"calibrate"}},
      {"campaign.jobs", {}},
  };
  const StageGraph g = campaign_graph();
  const auto params = some_parameters(g);
  const auto base = fingerprints(g, params, source_hashes());
  for (const auto& [key, direct] : readers) {
    Names expected;
    for (const std::string& s : direct) expected.insert(expected_downstream().at(s).begin(), expected_downstream().at(s).end());
    auto p = params;
    p[key] = "changed";
    EXPECT_EQ(changed(base, fingerprints(g, p, source_hashes())), expected) << key;
  }
  // every parameter a stage declares is in the table above: none is read unseen
  for (const auto& [key, value] : params) EXPECT_TRUE(readers.count(key)) << key << " is declared but not in the test's table";
}

TEST(StageGraph, BasisChangesNameWhatChanged) {
  StageBasis a, b;
  a.inputs = {{"voxelize", "1"}}, a.parameters = {{"campaign.tau", "1"}}, a.code = {{"lbm", "x"}, {"voxel", "y"}};
  b = a;
  EXPECT_TRUE(basis_changes(a, b).empty());
  b.parameters["campaign.tau"] = "0.8", b.code["lbm"] = "z", b.inputs["voxelize"] = "2";
  const std::vector<std::string> why = basis_changes(a, b);
  EXPECT_EQ(why, (std::vector<std::string>{"input voxelize changed", "parameter campaign.tau changed: 1 -> 0.8", "code of lbm changed"}));
  EXPECT_EQ(StageBasis::from_json(b.to_json()).code, b.code);  // the ledger's record round-trips
}

}  // namespace
}  // namespace shearperm::pipeline

#pragma once
// `shearperm reproduce`: the paper's campaign on a shear run, as a declared stage graph
// (stage_graph.hpp; one file per stage in stages/, the graph in stages/registry.cpp), each stage
// cached under a fingerprint of its inputs, parameters and code (stage_ledger.hpp):
//   shear → band → voxelize → morph → perm → cells → upscale → kc → rev → block → specimen_cells → specimen → crosschecks → calibrate → results → report
// shear: the simple shear test; band: the 12 unit cells of
// RUN/band.json (the paper's Table 1); voxelize: each cell at each campaign strain, seed fill at
// the campaign voxel; morph: porosity, percolating porosity, Euler 6/26, surface / pore volume;
// perm: the D3Q19 LBM along each campaign axis; cells: cells.csv, every cell's measures and k; upscale: FEM Darcy over the 3 x 3 x 1 band block
// beside its averages; kc: Kozeny-Carman over all cells and strains; rev: the normalized dissipation
// of growing sub-cubes of a band and a host cell (Fig. 11); block: a direct LBM solve of the whole
// band block against its FEM upscaling and the means; specimen_cells, specimen (with [campaign]
// specimen = true): the whole specimen solved directly beside the FEM of its grid of cells and the
// layer models (stages/specimen.cpp); crosschecks: OpenVDB, CGAL and OpenFOAM on a
// subset of the cells; calibrate: speed against accuracy and stability on the campaign's own grains
// (calibrate.hpp); results: the headline numbers
// beside the paper's, each with its tolerance; report: OUT/report/index.html (run by the caller).
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lbm/communicator.hpp"
#include "pipeline/stage_graph.hpp"

namespace shearperm::pipeline {

/// The stages in order.
const std::vector<std::string>& campaign_stages();
/// Their names as "shear, band, ..." (for messages).
std::string stage_list();
/// The declared graph (stages/registry.cpp): what each stage reads, its parameters, code, outputs.
StageGraph campaign_graph();

struct CampaignRequest {
  std::filesystem::path scene, out;
  std::vector<std::string> overrides;
  std::string from;  // rerun this stage and every later one ("" none)
  std::string only;  // run this stage alone; the earlier ones must be up to date ("" all)
  bool quiet = false;
  bool dry_run = false;  // print what would rerun and why; run nothing, write nothing
  /// The code's unit hashes (core/code_version.hpp); empty: this binary's own. A test stands in
  /// for an upgraded binary by changing one.
  std::map<std::string, std::string> code;
  /// Makes OUT/report/ from OUT/'s files (the app runs report/generate.py); none: no report stage.
  std::function<void(const std::filesystem::path& out)> run_report;
  std::string report_fingerprint;  // of the report generator: a changed one remakes the report
  nlohmann::json provenance;       // written to OUT/provenance.json once the request is valid (null: not)
  /// The ranks of an mpirun launch (null or one rank: this process alone). Over several, rank 0
  /// runs the campaign and owns OUT/'s ledger; the stages' independent jobs are farmed over every
  /// rank (pipeline/job_farm.hpp) and the block's LBM solves split over all of them; the other
  /// ranks run nothing else and return an empty object. OUT/ must be on a file system every rank sees.
  lbm::Communicator* ranks = nullptr;
  int cores = 0;  // the cores this rank may use (0: the machine's)
  /// `cores`, or the machine's when 0.
  int usable_cores() const;
};

/// Each stage's basis (its inputs' fingerprints, parameter values and code hashes) for `request`.
std::map<std::string, StageBasis> campaign_bases(const CampaignRequest& request);

/// Runs the campaign (collective over request.ranks); returns results.json's object with "stages" (run or skipped, per stage) added;
/// with `dry_run`, {"dry_run": true, "stages": [{stage, fingerprint, action, why}]} instead. Throws
/// InputError for an unknown stage, bad [campaign] settings, a campaign directory of an older
/// layout, a shear run without the snapshots or cells the campaign needs.
nlohmann::json run_campaign(const CampaignRequest& request);

}  // namespace shearperm::pipeline

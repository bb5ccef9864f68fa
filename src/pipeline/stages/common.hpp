#pragma once
// What the campaign's stages share: the unit cells, the context a stage body runs in, the cached
// job runner, and the readers of the shear run's files. One stage per file beside this one, each
// declaring itself (StageDecl: inputs, parameters, code, outputs) with its body; registry.cpp
// lists them in run order.
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "lbm/permeability.hpp"
#include "pipeline/campaign.hpp"
#include "pipeline/campaign_progress.hpp"
#include "pipeline/campaign_settings.hpp"
#include "pipeline/job_farm.hpp"
#include "pipeline/job_queue.hpp"
#include "pipeline/stage_graph.hpp"
#include "pipeline/stage_ledger.hpp"
#include "upscale/darcy_fem.hpp"
#include "voxel/geometry.hpp"
#include "voxel/image.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::pipeline {

inline const char* const kAxisName[3] = {"x", "y", "z"};

struct Cell {
  int id = 0;
  std::string zone;
  std::array<double, 3> centre{};
  double size = 0;
  int block_i = -1, block_j = -1;  // place in the 3 x 3 x 1 band block (j: 0 lower, 1 band, 2 upper); -1 outside it
};

struct JobCounts {
  long run = 0, reused = 0;
  std::vector<long> by_rank;  // farmed over ranks: the jobs each rank ran (stages.json "jobs_by_rank")
};

struct Context {
  Context(const CampaignRequest& r, CampaignSettings s, StageLedger l, std::filesystem::path run_dir, bool show_progress)
      : request(r), settings(std::move(s)), ledger(std::move(l)), run(std::move(run_dir)), progress(show_progress) {}

  const CampaignRequest& request;
  CampaignSettings settings;
  StageLedger ledger;
  std::filesystem::path run;                       // OUT/shear/
  std::map<std::string, std::string> fingerprint;  // of every stage, from the graph's declarations
  CampaignProgress progress;
  struct WorkModel {
    double voxelize = 0, morph = 0, spheres = 0, lbm_cell = 0, block = 0;
    double specimen_cell = 0, specimen = 0;  // a grid cell's solve at the specimen voxel; one direct solve of the specimen
  } work;  // the progress plan's estimate of one job of each kind (plan_progress)
  bool stopped_before = false;  // the running stage was started under this fingerprint and stopped (a kill)
  nlohmann::json order;         // on a follower rank: the leader's message that started the running stage's jobs

  /// Several ranks share the campaign (CampaignRequest::ranks).
  bool over_ranks() const { return request.ranks != nullptr && request.ranks->distributed(); }
  /// A rank other than 0 of several: it runs its share of the stages' jobs and nothing else.
  bool follower() const { return over_ranks() && request.ranks->rank() != 0; }
  /// The cores this rank's jobs may use.
  int cores() const;

  /// OUT/cells.json's unit cells (the band stage's output), read once it exists.
  const std::vector<Cell>& cells() const;
  void forget_cells() { cells_loaded_ = false; }  // the band stage has rewritten cells.json

private:
  mutable std::vector<Cell> cells_;  // a cache of cells.json, not state
  mutable bool cells_loaded_ = false;
};

/// How a stage's jobs use the machine (and the ranks).
enum class Spread {
  one_core_each,  // single-threaded jobs, one per core at once (farmed over the ranks)
  share_cores,    // results free of the thread count: idle cores go to the running jobs (farmed over the ranks)
  all_ranks,      // each job solved by every rank together (the LBM over slabs), one after another; share_cores in one process
};

/// Thrown by cached_jobs on a follower rank once its share of a stage's jobs is done: what the
/// stage's body does after its jobs (tables, files) is the leader's alone. Caught by the follower's
/// loop (campaign.cpp), which waits for the leader's next stage.
struct FollowerShareDone {};

/// A stage: its declaration and the body that makes its outputs (returns the jobs it ran and reused).
struct Stage {
  StageDecl decl;
  std::function<JobCounts(Context&)> body;
};

// ---- names ----
std::string strain_label(double strain);
std::string cell_key(const Cell& cell, double strain);
std::string perm_key(const Cell& cell, double strain, int axis);
std::filesystem::path image_path(const Context& c, const Cell& cell, double strain);

// ---- files ----
/// Throws InputError naming the file and the stage to rerun when it is missing or not JSON.
nlohmann::json read_json(const std::filesystem::path& path);
/// The cached result of `key` in `stage` under its current fingerprint; throws InputError when absent.
nlohmann::json job_result(const Context& c, const std::string& stage, const std::string& key);

struct Snapshot {
  std::vector<voxel::Sphere> spheres;
  voxel::Box box;
  double bottom_face = 0, top_face = 0;  // m: the platens' inner faces (the box's y extent when the file has none)
  double d50 = 0;                        // m (0 when the file does not say)
};
/// The shear run's snapshot at `strain`; throws InputError when the run has none there.
Snapshot read_snapshot(const std::filesystem::path& run, double strain);

// ---- geometry ----
voxel::Box cell_box(const Cell& cell);
/// The band block as one box: the union of its nine cells.
voxel::Box block_box(const std::vector<Cell>& cells);
/// The image of `box` from a snapshot: seed fill, periodic in x and z as the shear assembly is.
voxel::VoxelizeSpec snapshot_spec(const voxel::Box& box, const Snapshot& snap, double dx);
/// The REV cells: the middle cell of the band row and of the host row (the paper's Fig. 11 pair).
std::vector<Cell> rev_cells(const std::vector<Cell>& cells);

// ---- solves ----
/// The LBM request for `image` along `axis` with the campaign's settings (collision, τ, boundary,
/// tolerance, step limit).
lbm::PermeabilityRequest permeability_request(const voxel::Image& image, int axis, const CampaignSettings& s);
/// The LBM solve of `image` along `axis` with the campaign's settings; over every rank of `ranks`
/// (collective, each holding the whole image) when given.
lbm::PermeabilityResult solve_permeability(const voxel::Image& image, int axis, const CampaignSettings& s, lbm::Communicator* ranks = nullptr);
/// Its JSON record (the perm stage's job result).
nlohmann::json permeability_of(const voxel::Image& image, int axis, const CampaignSettings& s, lbm::Communicator* ranks = nullptr);
/// k of each cell along `axis` at `strain` (perm job results).
std::vector<double> cell_permeabilities(const Context& c, double strain, int axis);
/// FEM over the 3 x 3 x 1 band block at `strain` along `axis`: cells in x (i) and y (j: lower
/// transition, band, upper transition), each isotropic with its k along the solved axis.
upscale::DarcyResult band_block_fem(const Context& c, double strain, int axis);

bool wants(const CampaignSettings& s, const std::string& code);

/// The jobs `todo` of `stage_name` over the ranks (Context::over_ranks), on the leader: the
/// followers are told the stage, then the jobs are farmed (job_farm.hpp) or, for Spread::all_ranks,
/// solved by every rank together one after another; store(i, result) for each (common.cpp).
/// Returns the jobs each rank ran when farmed (empty when solved together).
std::vector<long> lead_jobs(Context& c, const std::string& stage_name, const std::vector<std::size_t>& todo, Spread spread,
                            const std::function<nlohmann::json(std::size_t)>& job, const std::function<void(std::size_t, const nlohmann::json&)>& store);
/// A follower's share of the running stage's jobs (the leader's c.order); throws FollowerShareDone.
[[noreturn]] void serve_jobs(Context& c, Spread spread, const std::function<nlohmann::json(std::size_t)>& job);

/// Runs `count` jobs through the ledger's cache: job(i) computes, key(i) names its result file;
/// each is `work` of the progress plan (one number, or work(i) per job). Over several ranks the
/// leader alone consults and writes the ledger and the followers compute (lead_jobs, serve_jobs).
template <class Work, class Key, class Job>
JobCounts cached_jobs(Context& c, const std::string& stage_name, std::size_t count, Work&& work_spec, Key&& key, Job&& job,
                      Spread spread = Spread::one_core_each) {
  if (c.follower()) serve_jobs(c, spread, [&](std::size_t i) { return nlohmann::json(job(i)); });
  const auto work = [&](std::size_t i) {
    if constexpr (std::is_arithmetic_v<std::decay_t<Work>>)
      return static_cast<double>(work_spec);
    else
      return static_cast<double>(work_spec(i));
  };
  const std::string& fp = c.fingerprint.at(stage_name);
  std::vector<std::size_t> todo;
  JobCounts n;
  double reused_work = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (c.ledger.job(stage_name, key(i), fp))
      ++n.reused, reused_work += work(i);
    else
      todo.push_back(i);
  }
  c.progress.begin_stage(stage_name, todo.size());
  c.progress.reused(reused_work);
  std::mutex progress_lock;  // the bar is not thread-safe; each finished job counts its own work
  const auto store = [&](std::size_t i, const nlohmann::json& result) {
    c.ledger.store_job(stage_name, key(i), fp, result);
    std::lock_guard<std::mutex> g(progress_lock);
    c.progress.job_done(work(i));
  };
  if (c.over_ranks() && !todo.empty())
    n.by_rank = lead_jobs(c, stage_name, todo, spread, [&](std::size_t i) { return nlohmann::json(job(i)); }, store);
  else
    run_jobs(todo.size(), c.settings.jobs, [&](std::size_t t) { store(todo[t], job(todo[t])); }, {}, spread != Spread::one_core_each, c.cores());
  n.run = static_cast<long>(todo.size());
  return n;
}

// ---- the stages (one file each) ----
Stage shear_stage();
Stage band_stage();
Stage voxelize_stage();
Stage morph_stage();
Stage spheres_stage();
Stage perm_stage();
Stage cells_stage();
Stage upscale_stage();
Stage kc_stage();
Stage rev_stage();
Stage block_stage();
Stage specimen_cells_stage();
Stage specimen_stage();
Stage crosschecks_stage();
Stage calibrate_stage();
Stage results_stage();
Stage report_stage();

/// The --set overrides that are the shear's (the campaign.* ones left out).
std::vector<std::string> shear_overrides(const std::vector<std::string>& overrides);
/// The LBM settings every solve of the campaign reads (perm, rev, block, calibrate).
const std::vector<std::string>& lbm_parameters();
/// True when OUT/shear/ holds a finished run of this scene and shear code that the ledger does not
/// record yet: a `shearperm shear` run copied in is adopted, not run again (shear.cpp).
bool adoptable_shear_run(const Context& c, const StageBasis& basis);
/// The calibrate stage's estimated work (calibrate.cpp).
double calibrate_work(const Context& c);

/// Every stage in run order (registry.cpp).
const std::vector<Stage>& campaign_stage_list();
/// The values of every parameter a stage may declare: "scene" (the shear scene's canonical text)
/// and "campaign.KEY" for each [campaign] key (parameters.cpp).
std::map<std::string, std::string> campaign_parameters(const CampaignSettings& s, const std::string& scene_text);
/// The progress bar's plan, made once the cells are known (plan.cpp).
void plan_progress(Context& c);

}  // namespace shearperm::pipeline

// The calibrate stage: speed against accuracy and stability on the campaign's own grains
// (pipeline/calibrate.hpp): voxel and LBM studies on the middle band cell at the last strain, and
// short shears of the scene's grains, one packing per seed, at several time-step safeties and
// inertial numbers.
#include "core/atomic_file.hpp"
#include "dem/shear_scene.hpp"
#include "pipeline/calibrate.hpp"
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

namespace {

/// The studies' inputs: the middle band cell at the last strain, the campaign's LBM settings, the
/// shear run's step; `with_grains` reads the snapshot (the progress plan does not).
CalibrateInputs calibrate_inputs(const Context& c, bool with_grains) {
  const CampaignSettings& s = c.settings;
  CalibrateInputs in;
  in.settings = s.calibrate;
  in.lbm.collision = s.collision, in.lbm.boundary = s.boundary, in.lbm.tau = s.tau, in.lbm.tolerance = s.tolerance, in.lbm.voxel = s.voxel;
  in.lbm.max_steps = s.max_steps, in.lbm.axis = s.axes.front();
  const std::vector<Cell> pair = rev_cells(c.cells());
  if (!pair.empty()) in.cell_box = cell_box(pair.front());
  in.dem_dir = c.request.out / "jobs" / "calibrate" / "dem_runs";
  in.scene = c.request.scene;
  in.overrides = shear_overrides(c.request.overrides);
  const dem::ShearScene scene = dem::load_shear_scene(in.scene, in.overrides);
  in.scene_safety = scene.settings.safety, in.scene_inertial_number = scene.inertial_number;
  if (with_grains) {
    Snapshot snap = read_snapshot(c.run, s.strains.back());
    in.spheres = std::move(snap.spheres), in.periodic_cell = snap.box;
  }
  return in;
}

}  // namespace

double calibrate_work(const Context& c) {
  double w = 0;
  for (const CalibrateJob& j : calibrate_jobs(calibrate_inputs(c, false))) w += j.work;
  return w;
}

Stage calibrate_stage() {
  StageDecl d{"calibrate", {"shear", "band"}, lbm_parameters(),
              {"core", "voxel", "lbm", "dem", "micro", "shear", "particles_io", "pipeline/calibrate", "stages/calibrate"}, {"calibrate.json"}};
  d.parameters.insert(d.parameters.end(), {"scene", "campaign.voxel", "campaign.axes", "campaign.strains", "campaign.calibrate", "campaign.calibrate_voxels",
                                           "campaign.calibrate_lbm_size", "campaign.calibrate_taus", "campaign.calibrate_gradients",
                                           "campaign.calibrate_stability_steps", "campaign.calibrate_safeties", "campaign.calibrate_inertial_numbers",
                                           "campaign.calibrate_dem_seeds", "campaign.calibrate_dem_size",
                                           "campaign.calibrate_dem_strain"});
  return {d, [](Context& c) {
            const CalibrateInputs plan = calibrate_inputs(c, false);
            const CalibrateInputs in = plan.settings.on && !c.cells().empty() ? calibrate_inputs(c, true) : plan;
            const std::vector<CalibrateJob> jobs = calibrate_jobs(in);
            const JobCounts counts = cached_jobs(
                c, "calibrate", jobs.size(), [&](std::size_t i) { return jobs[i].work; }, [&](std::size_t i) { return jobs[i].key; },
                [&](std::size_t i) { return jobs[i].run(); });
            const nlohmann::json out = calibrate_summary(in, [&](const std::string& key) { return job_result(c, "calibrate", key); });
            write_file_atomic(c.request.out / "calibrate.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
            return counts;
          }};
}

}  // namespace shearperm::pipeline

#include "pipeline/campaign.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>

#include <unistd.h>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv_table.hpp"
#include "core/error.hpp"
#include "core/parse.hpp"
#include "core/seconds_since.hpp"
#include "lbm/permeability.hpp"
#include "lbm/vti_writer.hpp"
#include "openfoam_case/foam_permeability.hpp"
#include "pipeline/calibrate.hpp"
#include "pipeline/campaign_progress.hpp"
#include "shear/run_dir.hpp"
#include "pipeline/campaign_settings.hpp"
#include "pipeline/headline.hpp"
#include "pipeline/job_queue.hpp"
#include "pipeline/rev.hpp"
#include "pipeline/stage_ledger.hpp"
#include "upscale/darcy_fem.hpp"
#include "upscale/kozeny_carman.hpp"
#include "voxel/metaimage_io.hpp"
#include "voxel/morphology.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* kAxisName[3] = {"x", "y", "z"};

struct Cell {
  int id = 0;
  std::string zone;
  std::array<double, 3> centre{};
  double size = 0;
  int block_i = -1, block_j = -1;  // place in the 3 x 3 x 1 band block (j: 0 lower, 1 band, 2 upper); -1 outside it
};

std::string strain_label(double s) { return fmt::format("{:.3f}", s); }
std::string cell_key(const Cell& c, double strain) { return fmt::format("c{:02d}_s{}", c.id, strain_label(strain)); }

struct Context {
  const CampaignRequest& request;
  CampaignSettings settings;
  StageLedger ledger;
  fs::path run;
  std::map<std::string, std::string> fingerprint;
  std::size_t from_index = static_cast<std::size_t>(-1);
  CampaignProgress progress;
  nlohmann::json stage_report = nlohmann::json::object();
  struct WorkModel {
    double voxelize = 0, morph = 0, lbm_cell = 0, block = 0, upscale = 0, crosschecks = 0;
  } work;  // the progress plan's estimate of one job of each kind (plan_progress)
};

std::size_t stage_index(const std::string& name) {
  const auto& s = campaign_stages();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == name) return i;
  std::string list;
  for (const auto& n : s) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown stage '" + name + "'", "give one of " + list);
}

struct JobCounts {
  long run = 0, reused = 0;
};

/// Runs or skips one stage: skipped when its fingerprint is recorded as done and its outputs
/// exist (and neither --from nor --only names it or an earlier stage).
template <class Body>
void stage(Context& c, const std::string& name, const std::string& fingerprint, const std::vector<fs::path>& outputs, Body&& body) {
  c.fingerprint[name] = fingerprint;
  const std::size_t index = stage_index(name);
  const bool outputs_exist = std::all_of(outputs.begin(), outputs.end(), [](const fs::path& p) { return fs::exists(p); });
  const bool current = c.ledger.up_to_date(name, fingerprint) && outputs_exist;
  if (!c.request.only.empty() && c.request.only != name) {
    if (index < stage_index(c.request.only) && !current)
      throw InputError(c.request.out.string(), 0, "stage '" + name + "' is not up to date, so --only " + c.request.only + " has no input",
                       "run `shearperm reproduce` without --only first");
    return;
  }
  const bool forced = !c.request.only.empty() || index >= c.from_index;
  if (current && !forced) {
    c.ledger.record(name, fingerprint, false, 0.0);
    c.stage_report[name] = "skipped";
    c.progress.end_stage(name, false);
    return;
  }
  c.ledger.invalidate(name);
  std::error_code ec;
  if (forced) fs::remove_all(c.request.out / "jobs" / name, ec);  // --from / --only: recompute, not reuse
  const auto start = Clock::now();
  const JobCounts n = body();
  c.ledger.record(name, fingerprint, true, seconds_since(start), n.run, n.reused);
  c.stage_report[name] = "run";
  c.progress.end_stage(name, true);
}

/// Runs `count` jobs through the ledger's cache: job(i) computes, key(i) names its result file;
/// each is `work` of the progress plan.
/// `work` is one number for every job, or work(i) per job.
/// `share_cores`: the jobs' results do not depend on the thread count (job_queue.hpp).
template <class Work, class Key, class Job>
JobCounts cached_jobs(Context& c, const std::string& stage_name, std::size_t count, Work&& work_spec, Key&& key, Job&& job, bool share_cores = false) {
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
  run_jobs(
      todo.size(), c.settings.jobs,
      [&](std::size_t t) {
        c.ledger.store_job(stage_name, key(todo[t]), fp, job(todo[t]));
        std::lock_guard<std::mutex> g(progress_lock);
        c.progress.job_done(work(todo[t]));
      },
      {}, share_cores);
  n.run = static_cast<long>(todo.size());
  return n;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "missing", "rerun the stage that writes it (shearperm reproduce --from shear)");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path.string(), 0, "not valid JSON", "rerun the stage that writes it");
  return j;
}

nlohmann::json job_result(const Context& c, const std::string& stage_name, const std::string& key) {
  auto r = c.ledger.job(stage_name, key, c.fingerprint.at(stage_name));
  if (!r) throw InputError((c.request.out / "jobs" / stage_name / (key + ".json")).string(), 0, "missing or from other settings",
                           "run `shearperm reproduce --from " + stage_name + "`");
  return *r;
}

// ---- stages ----------------------------------------------------------------------------------

void shear_stage(Context& c) {
  // the scene as the shear run reads it; not the thread count (another count gives another, equally
  // valid band: a rerun with other threads keeps the run it has)
  const std::string fp = fingerprint_of(shear_scene_text(c.request.scene, c.request.overrides));
  // a finished `shearperm shear` run of this very scene placed in OUT/shear/ is adopted
  if (!c.ledger.up_to_date("shear", fp) && fs::exists(shear::RunDir(c.run).band()) && fs::exists(shear::RunDir(c.run).summary()) &&
      read_json(shear::RunDir(c.run).summary()).value("scene_fingerprint", "") == fp)
    c.ledger.record("shear", fp, false, 0.0);
  stage(c, "shear", fp, {shear::RunDir(c.run).summary(), shear::RunDir(c.run).band()}, [&] {
    // a checkpoint of this very run is continued; one of another scene is not
    const bool same_run = c.ledger.stages().contains("shear") && c.ledger.stages()["shear"].value("fingerprint", "") == fp;
    std::error_code ec;
    const shear::RunDir run(c.run);
    if (!same_run) fs::remove(run.checkpoint(), ec), fs::remove(run.compaction_checkpoint(), ec);
    c.request.run_shear(c.run, same_run && (fs::exists(run.checkpoint()) || fs::exists(run.compaction_checkpoint())));
    return JobCounts{1, 0};
  });
}

std::vector<Cell> read_cells(const fs::path& path) {
  const nlohmann::json j = read_json(path);
  std::vector<Cell> cells;
  for (const auto& e : j.at("cells")) {
    Cell cell;
    cell.id = e.at("id"), cell.zone = e.at("zone"), cell.size = e.at("size");
    for (int a = 0; a < 3; ++a) cell.centre[a] = e.at("centre")[a];
    cell.block_i = e.at("block")[0], cell.block_j = e.at("block")[1];
    cells.push_back(cell);
  }
  return cells;
}

void band_stage(Context& c) {
  stage(c, "band", fingerprint_of(c.fingerprint.at("shear") + "\ntable 1 cells v1"), {c.request.out / "cells.json"}, [&] {
    const fs::path band_path = shear::RunDir(c.run).band();
    const nlohmann::json band = read_json(band_path);
    if (!band.contains("unit_cells") || band["unit_cells"].empty())
      throw InputError(band_path.string(), 0, "no unit cells: " + band.value("unit_cells_error", std::string("the band was not located")),
                       "use a taller sample (the band block and the host row need 4 cells of height between the platens)");
    nlohmann::json out = nlohmann::json::array();
    std::map<std::string, int> seen;
    const std::map<std::string, int> block_row = {{"lower transition", 0}, {"shear band", 1}, {"upper transition", 2}};
    int id = 0;
    for (const auto& u : band["unit_cells"]) {
      const std::string zone = u.at("zone");
      const auto row = block_row.find(zone);
      const int i = seen[zone]++;
      out.push_back({{"id", id++}, {"zone", zone}, {"centre", u.at("centre")}, {"size", u.at("size")},
                     {"block", {row == block_row.end() ? -1 : i, row == block_row.end() ? -1 : row->second}}});
    }
    write_file_atomic(c.request.out / "cells.json", [&](std::ostream& os) { os << nlohmann::json{{"cells", out}, {"band", band_path.string()}}.dump(1) << "\n"; });
    return JobCounts{1, 0};
  });
}

struct Snapshot {
  std::vector<voxel::Sphere> spheres;
  voxel::Box box;
};

Snapshot read_snapshot(const fs::path& run, double strain) {
  const fs::path path = shear::RunDir(run).snapshot(strain);
  if (!fs::exists(path)) throw InputError(path.string(), 0, "no snapshot at this campaign strain", "shear further or choose [campaign] strains among the snapshots");
  const CsvTable t = read_csv_table(path);
  Snapshot s;
  const auto &x = t.column("x"), &y = t.column("y"), &z = t.column("z"), &r = t.column("r");
  for (std::size_t g = 0; g < t.rows(); ++g) s.spheres.push_back({x[g], y[g], z[g], r[g]});
  const auto b = parse_double_list<6>(t.metadata.at("box"), ',', SourcePos{path.string(), 0}, "box");
  s.box.lo = {b[0], b[1], b[2]}, s.box.hi = {b[3], b[4], b[5]};
  return s;
}

fs::path image_path(const Context& c, const Cell& cell, double strain) { return c.request.out / "images" / (cell_key(cell, strain) + ".mhd"); }

/// The image of `box` from a snapshot: seed fill, periodic in x and z as the shear assembly is.
voxel::VoxelizeSpec snapshot_spec(const voxel::Box& box, const Snapshot& snap, double dx) {
  voxel::VoxelizeSpec spec;
  spec.box = box, spec.dx = dx, spec.periodic = {true, false, true}, spec.cell = snap.box;
  return spec;
}

voxel::Box cell_box(const Cell& cell) {
  voxel::Box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = cell.centre[a] - 0.5 * cell.size, b.hi[a] = cell.centre[a] + 0.5 * cell.size;
  return b;
}

void voxelize_stage(Context& c, const std::vector<Cell>& cells) {
  std::string text = c.fingerprint.at("band") + fmt::format("\nvoxel {:.17g}", c.settings.voxel);
  for (double s : c.settings.strains) text += fmt::format(" {:.6f}", s);
  const std::size_t n = cells.size() * c.settings.strains.size();
  stage(c, "voxelize", fingerprint_of(text), {}, [&] {
    std::map<double, Snapshot> snapshots;  // read once per strain, before the jobs (read-only inside them)
    for (double s : c.settings.strains) snapshots.emplace(s, read_snapshot(c.run, s));
    fs::create_directories(c.request.out / "images");
    return cached_jobs(c, "voxelize", n, c.work.voxelize, [&](std::size_t i) { return cell_key(cells[i % cells.size()], c.settings.strains[i / cells.size()]); },
                       [&](std::size_t i) {
                         const Cell& cell = cells[i % cells.size()];
                         const double strain = c.settings.strains[i / cells.size()];
                         const Snapshot& snap = snapshots.at(strain);
                         const voxel::Image image = voxel::voxelize(snap.spheres, snapshot_spec(cell_box(cell), snap, c.settings.voxel));
                         voxel::write_metaimage(image_path(c, cell, strain), image);
                         std::size_t solid = 0;
                         for (auto v : image.data) solid += v != voxel::kPore;
                         return nlohmann::json{{"voxels", image.data.size()}, {"solid_fraction", static_cast<double>(solid) / static_cast<double>(image.data.size())}};
                       });
  });
}

void morph_stage(Context& c, const std::vector<Cell>& cells) {
  const std::size_t n = cells.size() * c.settings.strains.size();
  stage(c, "morph", fingerprint_of(c.fingerprint.at("voxelize") + "\nmorph v1"), {}, [&] {
    return cached_jobs(c, "morph", n, c.work.morph, [&](std::size_t i) { return cell_key(cells[i % cells.size()], c.settings.strains[i / cells.size()]); },
                       [&](std::size_t i) {
                         const voxel::Image image = voxel::read_metaimage(image_path(c, cells[i % cells.size()], c.settings.strains[i / cells.size()]));
                         return voxel::to_json(voxel::measure_pore_space(image));
                       });
  });
}

std::string perm_key(const Cell& cell, double strain, int axis) { return cell_key(cell, strain) + "_" + kAxisName[axis]; }

/// The LBM solve of `image` along `axis` with the campaign's settings.
lbm::PermeabilityResult solve_permeability(const voxel::Image& image, int axis, const CampaignSettings& s) {
  lbm::PermeabilityRequest r;
  r.n = image.grid.n, r.solid = image.data, r.dx = image.grid.dx, r.axis = axis;
  r.collision = s.collision == "bgk" ? lbm::Collision::bgk : lbm::Collision::trt, r.tau = s.tau;
  r.boundary = s.boundary == "periodic" ? lbm::Boundary::periodic : lbm::Boundary::pressure;
  r.tolerance = s.tolerance, r.max_steps = s.max_steps;
  return lbm::compute_permeability(r);
}

nlohmann::json permeability_of(const voxel::Image& image, int axis, const CampaignSettings& s) {
  const lbm::PermeabilityResult p = solve_permeability(image, axis, s);
  return {{"k", p.k}, {"k_darcy", p.k / lbm::kDarcy}, {"k_dissipation", p.k_dissipation}, {"percolating", p.percolating}, {"converged", p.converged},
          {"flux_mismatch", p.flux_mismatch}, {"max_mach", p.max_mach}, {"reynolds", p.reynolds}, {"steps", p.steps}, {"wall_s", p.wall_s}};
}

void perm_stage(Context& c, const std::vector<Cell>& cells) {
  const CampaignSettings& s = c.settings;
  std::string text = c.fingerprint.at("voxelize") + fmt::format("\nperm {} {:.17g} {} {:.17g} {}", s.collision, s.tau, s.boundary, s.tolerance, s.max_steps);
  for (int a : s.axes) text += kAxisName[a];
  const std::size_t per_axis = cells.size() * s.strains.size();
  const std::size_t n = per_axis * s.axes.size();
  stage(c, "perm", fingerprint_of(text), {c.request.out / "cells.csv"}, [&] {
    // job i: axis i / per_axis, strain (i % per_axis) / cells, cell i % cells
    const auto cell_of = [&](std::size_t i) -> const Cell& { return cells[(i % per_axis) % cells.size()]; };
    const auto strain_of = [&](std::size_t i) { return s.strains[(i % per_axis) / cells.size()]; };
    const auto axis_of = [&](std::size_t i) { return s.axes[i / per_axis]; };
    const JobCounts counts = cached_jobs(
        c, "perm", n, c.work.lbm_cell, [&](std::size_t i) { return perm_key(cell_of(i), strain_of(i), axis_of(i)); },
        [&](std::size_t i) { return permeability_of(voxel::read_metaimage(image_path(c, cell_of(i), strain_of(i))), axis_of(i), s); });
    // OUT/cells.csv: one row per cell, strain and axis with every measure
    std::string csv =
        "cell,zone,strain,axis,centre_x,centre_y,centre_z,size,porosity,percolating_porosity,euler_6,euler_26,surface_area,surface_to_pore_volume,"
        "k,k_darcy,k_dissipation,percolating,converged,flux_mismatch,max_mach,reynolds,steps,lbm_wall_s\n";
    for (double strain : s.strains)
      for (const Cell& cell : cells) {
        const nlohmann::json m = job_result(c, "morph", cell_key(cell, strain));
        for (int a : s.axes) {
          const nlohmann::json p = job_result(c, "perm", perm_key(cell, strain, a));
          csv += fmt::format("{},{},{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{},{:.3g},{:.3g},{:.3g},{},{:.3f}\n",
                             cell.id, cell.zone, strain, kAxisName[a], cell.centre[0], cell.centre[1], cell.centre[2], cell.size, m.at("porosity").get<double>(),
                             m.at(std::string("percolating_porosity_") + kAxisName[a]).get<double>(), m.at("euler_6").get<long>(), m.at("euler_26").get<long>(),
                             m.at("surface_area").get<double>(), m.at("surface_to_pore_volume").get<double>(), p.at("k").get<double>(),
                             p.at("k_darcy").get<double>(), p.at("k_dissipation").get<double>(), p.at("percolating").get<bool>() ? 1 : 0,
                             p.at("converged").get<bool>() ? 1 : 0, p.at("flux_mismatch").get<double>(), p.at("max_mach").get<double>(),
                             p.at("reynolds").get<double>(), p.at("steps").get<long>(), p.at("wall_s").get<double>());
        }
      }
    write_file_atomic(c.request.out / "cells.csv", [&](std::ostream& os) { os << csv; });
    return counts;
  });
}

/// k of each cell along `axis` at `strain` (perm job results).
std::vector<double> cell_permeabilities(const Context& c, const std::vector<Cell>& cells, double strain, int axis) {
  std::vector<double> k;
  for (const Cell& cell : cells) k.push_back(job_result(c, "perm", perm_key(cell, strain, axis)).at("k").get<double>());
  return k;
}

/// FEM over the 3 x 3 x 1 band block at `strain` along `axis`: cells in x (i) and y (j: lower
/// transition, band, upper transition), each isotropic with its k along the solved axis.
upscale::DarcyResult band_block_fem(const Context& c, const std::vector<Cell>& cells, double strain, int axis) {
  upscale::CellField field = upscale::uniform_field({3, 3, 1}, Eigen::Vector3d::Constant(cells.front().size), Eigen::Matrix3d::Zero());
  const std::vector<double> k = cell_permeabilities(c, cells, strain, axis);
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i].block_i >= 0) field.k[field.index(cells[i].block_i, cells[i].block_j, 0)] = k[i] * Eigen::Matrix3d::Identity();
  upscale::validate(field, (c.request.out / "cells.csv").string());
  upscale::DarcyOptions o;
  o.refine = {c.settings.refine, c.settings.refine, 1};
  return upscale::solve_darcy(field, axis, o);
}

void upscale_stage(Context& c, const std::vector<Cell>& cells) {
  stage(c, "upscale", fingerprint_of(c.fingerprint.at("perm") + fmt::format("\nrefine {}", c.settings.refine)),
        {c.request.out / "upscale.csv", c.request.out / "anisotropy.csv"}, [&] {
    std::string csv = "strain,axis,k_fem,k_arithmetic,k_geometric,k_harmonic,closest_average,flux_mismatch,open_path\n";
    for (double strain : c.settings.strains)
      for (int axis : c.settings.axes) {
        const upscale::DarcyResult r = band_block_fem(c, cells, strain, axis);
        csv += fmt::format("{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.3g},{}\n", strain, kAxisName[axis], r.k_eff, r.averages.arithmetic, r.averages.geometric,
                           r.averages.harmonic, closest_average(r.k_eff, r.averages), r.flux_mismatch, r.open_path ? 1 : 0);
      }
    write_file_atomic(c.request.out / "upscale.csv", [&](std::ostream& os) { os << csv; });
    // anisotropy k_y / k_x per zone (mean over its cells with both k > 0), when both axes were solved
    std::string an = "strain,zone,anisotropy_mean,cells\n";
    const bool both = std::count(c.settings.axes.begin(), c.settings.axes.end(), 0) && std::count(c.settings.axes.begin(), c.settings.axes.end(), 1);
    if (both)
      for (double strain : c.settings.strains) {
        const std::vector<double> kx = cell_permeabilities(c, cells, strain, 0), ky = cell_permeabilities(c, cells, strain, 1);
        for (const char* zone : {"shear band", "upper transition", "lower transition", "host matrix"}) {
          double sum = 0;
          int count = 0;
          for (std::size_t i = 0; i < cells.size(); ++i)
            if (cells[i].zone == zone && kx[i] > 0 && ky[i] > 0) sum += upscale::band_anisotropy(kx[i], ky[i]), ++count;
          an += fmt::format("{:.3f},{},{:.6g},{}\n", strain, zone, count ? sum / count : 0.0, count);
        }
      }
    write_file_atomic(c.request.out / "anisotropy.csv", [&](std::ostream& os) { os << an; });
    return JobCounts{1, 0};
  });
}

void kc_stage(Context& c, const std::vector<Cell>& cells) {
  stage(c, "kc", fingerprint_of(c.fingerprint.at("perm") + c.fingerprint.at("morph") + "\nkc " + c.settings.kc_space), {c.request.out / "kc.json"}, [&] {
    nlohmann::json out = nlohmann::json::object();
    for (int axis : c.settings.axes) {
      std::vector<double> porosity, k;
      for (double strain : c.settings.strains) {
        const std::vector<double> ks = cell_permeabilities(c, cells, strain, axis);
        for (std::size_t i = 0; i < cells.size(); ++i)
          if (ks[i] > 0) porosity.push_back(job_result(c, "morph", cell_key(cells[i], strain)).at("porosity").get<double>()), k.push_back(ks[i]);
      }
      if (porosity.size() < 2) {
        out[kAxisName[axis]] = {{"error", "fewer than 2 cells with flow"}};
        continue;
      }
      const upscale::KozenyCarmanFit f = upscale::fit_kozeny_carman(porosity, k, c.settings.kc_space == "log" ? upscale::FitSpace::log : upscale::FitSpace::linear);
      out[kAxisName[axis]] = {{"k0", f.k0}, {"k0_darcy", f.k0 / lbm::kDarcy}, {"ci95", {f.ci95_low, f.ci95_high}}, {"ci95_darcy", {f.ci95_low / lbm::kDarcy, f.ci95_high / lbm::kDarcy}},
                              {"standard_error", f.standard_error}, {"r2", f.r2}, {"r2_uncentred", f.r2_uncentred}, {"d", f.diameter}, {"n", f.n},
                              {"space", c.settings.kc_space}};
    }
    write_file_atomic(c.request.out / "kc.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
    return JobCounts{1, 0};
  });
}

/// The REV cells: the middle cell of the band row and of the host row (the paper's Fig. 11 pair).
std::vector<Cell> rev_cells(const std::vector<Cell>& cells) {
  std::vector<Cell> out;
  for (const char* zone : {"shear band", "host matrix"}) {
    std::vector<Cell> row;
    for (const Cell& c : cells)
      if (c.zone == zone) row.push_back(c);
    if (!row.empty()) out.push_back(row[row.size() / 2]);
  }
  return out;
}

void rev_stage(Context& c, const std::vector<Cell>& cells) {
  const CampaignSettings& s = c.settings;
  std::string text = c.fingerprint.at("voxelize") + fmt::format("\nrev {} {:.17g} {} {:.17g} {} {} {}", s.collision, s.tau, s.boundary, s.tolerance, s.max_steps,
                                                               kAxisName[s.axes.front()], s.rev_points);
  text += " fields v1";
  for (double r : s.rev_strains) text += fmt::format(" {:.6f}", r);
  const std::vector<Cell> pair = rev_cells(cells);
  const std::size_t n = pair.size() * s.rev_strains.size();
  stage(c, "rev", fingerprint_of(text), {c.request.out / "rev.csv"}, [&] {
    const int axis = s.axes.front();
    fs::create_directories(c.request.out / "fields");
    const auto cell_of = [&](std::size_t i) -> const Cell& { return pair[i % pair.size()]; };
    const auto strain_of = [&](std::size_t i) { return s.rev_strains[i / pair.size()]; };
    const JobCounts counts = cached_jobs(c, "rev", n, c.work.lbm_cell, [&](std::size_t i) { return perm_key(cell_of(i), strain_of(i), axis); }, [&](std::size_t i) {
      // the solve of the perm stage again, keeping its dissipation field
      const voxel::Image image = voxel::read_metaimage(image_path(c, cell_of(i), strain_of(i)));
      const lbm::PermeabilityResult p = solve_permeability(image, axis, s);
      if (p.percolating && strain_of(i) == s.rev_strains.back())  // the velocity field of the paper's Fig. 13, for ParaView and the report
        lbm::write_velocity_vti(c.request.out / "fields" / (perm_key(cell_of(i), strain_of(i), axis) + ".vti"), p.n, image.grid.dx, image.grid.origin,
                                p.voxel_of_node, p.flow.ux, p.flow.uy, p.flow.uz, p.velocity_scale);
      nlohmann::json curve = nlohmann::json::array();
      if (p.percolating)
        for (const RevPoint& q : rev_curve(p, s.rev_points))
          curve.push_back({{"edge_voxels", q.edge_voxels}, {"edge_m", static_cast<double>(q.edge_voxels) * image.grid.dx}, {"edge_fraction", q.edge_fraction},
                           {"normalized_dissipation", q.normalized_dissipation}});
      return nlohmann::json{{"curve", curve}, {"k", p.k}, {"converged", p.converged}};
    });
    std::string csv = "cell,zone,strain,axis,edge_voxels,edge_m,edge_fraction,normalized_dissipation\n";
    for (std::size_t i = 0; i < n; ++i) {
      const nlohmann::json result = job_result(c, "rev", perm_key(cell_of(i), strain_of(i), axis));  // kept alive over the loop
      for (const auto& q : result.at("curve"))
        csv += fmt::format("{},{},{:.3f},{},{},{:.9g},{:.6g},{:.6g}\n", cell_of(i).id, cell_of(i).zone, strain_of(i), kAxisName[axis], q.at("edge_voxels").get<long>(),
                           q.at("edge_m").get<double>(), q.at("edge_fraction").get<double>(), q.at("normalized_dissipation").get<double>());
    }
    write_file_atomic(c.request.out / "rev.csv", [&](std::ostream& os) { os << csv; });
    return counts;
  });
}

/// The band block as one image: the union of its nine cells.
voxel::Box block_box(const std::vector<Cell>& cells) {
  voxel::Box b;
  b.lo = {1e300, 1e300, 1e300}, b.hi = {-1e300, -1e300, -1e300};
  for (const Cell& cell : cells)
    if (cell.block_i >= 0)
      for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], cell.centre[a] - 0.5 * cell.size), b.hi[a] = std::max(b.hi[a], cell.centre[a] + 0.5 * cell.size);
  return b;
}

void block_stage(Context& c, const std::vector<Cell>& cells) {
  const CampaignSettings& s = c.settings;
  std::string text = c.fingerprint.at("perm") + c.fingerprint.at("upscale") + fmt::format("\nblock {}", s.block);
  for (double b : s.block_strains) text += fmt::format(" {:.6f}", b);
  for (int a : s.block_axes) text += kAxisName[a];
  const std::size_t n = s.block ? s.block_strains.size() * s.block_axes.size() : 0;
  const auto strain_of = [&](std::size_t i) { return s.block_strains[i / s.block_axes.size()]; };
  const auto axis_of = [&](std::size_t i) { return s.block_axes[i % s.block_axes.size()]; };
  const auto key = [&](std::size_t i) { return fmt::format("s{}_{}", strain_label(strain_of(i)), kAxisName[axis_of(i)]); };
  stage(c, "block", fingerprint_of(text), {c.request.out / "block.csv"}, [&] {
    std::map<double, Snapshot> snapshots;
    for (std::size_t i = 0; i < n; ++i)
      if (!c.ledger.job("block", key(i), c.fingerprint.at("block")) && !snapshots.count(strain_of(i))) snapshots.emplace(strain_of(i), read_snapshot(c.run, strain_of(i)));
    const JobCounts counts = cached_jobs(c, "block", n, c.work.block, key, [&](std::size_t i) {
      // a direct LBM solve of the whole 3 x 3 x 1 block (beyond the paper): the ground truth of its upscaling
      const Snapshot& snap = snapshots.at(strain_of(i));
      const voxel::Image image = voxel::voxelize(snap.spheres, snapshot_spec(block_box(cells), snap, s.voxel));
      return permeability_of(image, axis_of(i), s);
    }, /*share_cores=*/true);  // the LBM's k does not depend on the thread count
    std::string csv = "strain,axis,k_block,k_fem,k_arithmetic,k_geometric,k_harmonic,fem_over_block,closest_to_block,converged,steps\n";
    for (std::size_t i = 0; i < n; ++i) {
      const nlohmann::json b = job_result(c, "block", key(i));
      const upscale::DarcyResult r = band_block_fem(c, cells, strain_of(i), axis_of(i));
      const double kb = b.at("k").get<double>();
      csv += fmt::format("{:.3f},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{},{},{}\n", strain_of(i), kAxisName[axis_of(i)], kb, r.k_eff, r.averages.arithmetic,
                         r.averages.geometric, r.averages.harmonic, kb > 0 ? r.k_eff / kb : 0.0, closest_average(kb, r.averages),
                         b.at("converged").get<bool>() ? 1 : 0, b.at("steps").get<long>());
    }
    write_file_atomic(c.request.out / "block.csv", [&](std::ostream& os) { os << csv; });
    return counts;
  });
}

bool wants(const CampaignSettings& s, const std::string& code) { return std::find(s.crosschecks.begin(), s.crosschecks.end(), code) != s.crosschecks.end(); }


/// External codes on a subset of the cells (docs/formats.md): OpenVDB's voxelizer on the first band
/// cell at every strain (voxels that differ from the seed fill), CGAL's surface area of the middle
/// band and host cells at the last strain against the Crofton estimate, OpenFOAM's permeability of
/// the same two cells along the first axis against the LBM's (and the band/host ratio by both).
/// A code this build or machine lacks is reported as skipped with the reason.
void crosschecks_stage(Context& c, const std::vector<Cell>& cells) {
  const CampaignSettings& s = c.settings;
  std::string text = c.fingerprint.at("perm") + "\ncrosschecks";
  for (const std::string& code : s.crosschecks) text += " " + code;
  stage(c, "crosschecks", fingerprint_of(text), {c.request.out / "crosschecks.json"}, [&] {
    nlohmann::json out = nlohmann::json::object();
    const double last = s.strains.back();
    const std::vector<Cell> pair = rev_cells(cells);
    const int axis = s.axes.front();
    if (wants(s, "openvdb")) {
      if (!voxel::openvdb_available()) {
        out["openvdb"] = {{"skipped", "this build has no OpenVDB"}};
      } else {
        nlohmann::json rows = nlohmann::json::array();
        for (double strain : s.strains) {
          const Snapshot snap = read_snapshot(c.run, strain);
          voxel::VoxelizeSpec spec = snapshot_spec(cell_box(cells.front()), snap, s.voxel);
          spec.method = voxel::VoxelMethod::openvdb;
          const voxel::Image ours = voxel::read_metaimage(image_path(c, cells.front(), strain));
          rows.push_back({{"cell", cells.front().id}, {"strain", strain}, {"voxels", ours.data.size()},
                          {"voxels_differing", voxel::count_differences(ours, voxel::voxelize(snap.spheres, spec))}});
        }
        out["openvdb"] = rows;
      }
    }
    if (wants(s, "cgal")) {
      if (!voxel::cgal_available()) {
        out["cgal"] = {{"skipped", "this build has no CGAL"}};
      } else {
        const Snapshot snap = read_snapshot(c.run, last);
        nlohmann::json rows = nlohmann::json::array();
        for (const Cell& cell : pair) {
          const voxel::VoxelizeSpec spec = snapshot_spec(cell_box(cell), snap, s.voxel);
          const voxel::Box clip = voxel::voxel_centre_hull(spec.box, s.voxel);  // where the Crofton estimate measures
          const std::vector<voxel::Sphere> visible = voxel::spheres_meeting_box(snap.spheres, clip, spec.periodic, *spec.cell);
          const voxel::SurfaceEstimate ref = voxel::union_surface_area_cgal(visible, clip, 2);
          const double crofton = job_result(c, "morph", cell_key(cell, last)).at("surface_area").get<double>();
          rows.push_back({{"cell", cell.id}, {"zone", cell.zone}, {"strain", last}, {"area_cgal", ref.area}, {"area_crofton", crofton},
                          {"crofton_over_cgal", ref.area > 0 ? crofton / ref.area : 0.0}});
        }
        out["cgal"] = rows;
      }
    }
    if (wants(s, "openfoam")) {
      if (foam::openfoam_bashrc().empty()) {
        out["openfoam"] = {{"skipped", "OpenFOAM not found (install Debian's openfoam: scripts/install-deps.sh)"}};
      } else {
        nlohmann::json rows = nlohmann::json::array();
        std::vector<double> k_foam, k_lbm;
        for (const Cell& cell : pair) {
          const voxel::Image image = voxel::read_metaimage(image_path(c, cell, last));
          foam::FoamRequest r;
          r.n = image.grid.n, r.solid = image.data, r.dx = image.grid.dx, r.corner = image.grid.origin, r.axis = axis;
          r.case_dir = c.request.out / "foam" / perm_key(cell, last, axis);
          const foam::FoamResult f = foam::foam_permeability(r);
          const double lbm_k = job_result(c, "perm", perm_key(cell, last, axis)).at("k").get<double>();
          k_foam.push_back(f.k), k_lbm.push_back(lbm_k);
          rows.push_back({{"cell", cell.id}, {"zone", cell.zone}, {"strain", last}, {"axis", kAxisName[axis]}, {"k_openfoam", f.k}, {"k_lbm", lbm_k},
                          {"lbm_over_openfoam", f.k > 0 ? lbm_k / f.k : 0.0}, {"converged", f.converged}, {"wall_s", f.wall_s}});
        }
        nlohmann::json result = {{"cells", rows}};
        if (k_foam.size() == 2 && k_foam[1] > 0 && k_lbm[1] > 0)
          result["band_over_host"] = {{"openfoam", k_foam[0] / k_foam[1]}, {"lbm", k_lbm[0] / k_lbm[1]}};
        out["openfoam"] = result;
      }
    }
    write_file_atomic(c.request.out / "crosschecks.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
    return JobCounts{1, 0};
  });
}

/// The calibrate studies' inputs: the middle band cell at the last strain, the campaign's LBM
/// settings, the shear run's step; `with_grains` reads the snapshot (the progress plan does not).
CalibrateInputs calibrate_inputs(const Context& c, const std::vector<Cell>& cells, bool with_grains) {
  const CampaignSettings& s = c.settings;
  CalibrateInputs in;
  in.settings = s.calibrate;
  in.lbm.collision = s.collision, in.lbm.boundary = s.boundary, in.lbm.tau = s.tau, in.lbm.tolerance = s.tolerance, in.lbm.voxel = s.voxel;
  in.lbm.max_steps = s.max_steps, in.lbm.axis = s.axes.front();
  const std::vector<Cell> pair = rev_cells(cells);
  if (!pair.empty()) in.cell_box = cell_box(pair.front());
  if (!c.request.run_short_shear) in.settings.safeties.clear();
  in.dem_dir = c.request.out / "jobs" / "calibrate" / "dem_runs";
  in.run_shear = c.request.run_short_shear;
  in.scene = c.request.scene;
  for (const std::string& o : c.request.overrides)
    if (o.rfind("campaign.", 0) != 0) in.overrides.push_back(o);
  if (with_grains) {
    Snapshot snap = read_snapshot(c.run, s.strains.back());
    in.spheres = std::move(snap.spheres), in.periodic_cell = snap.box;
    const nlohmann::json summary = read_json(shear::RunDir(c.run).summary());
    in.scene_safety = summary.at("dt").get<double>() / summary.at("critical_step").get<double>();
  }
  return in;
}

std::string calibrate_text(const CalibrateInputs& in) {
  const CalibrateSettings& k = in.settings;
  std::string text = fmt::format("\ncalibrate v2 {} {:.17g} {} {} {:.17g} {:.17g} {} {:.17g} {:.17g} {:.17g} {:.17g} {}", k.on, k.lbm_size, in.lbm.collision,
                                 in.lbm.boundary, in.lbm.tau, in.lbm.tolerance, in.lbm.max_steps, in.lbm.voxel, k.dem_size[0], k.dem_size[1], k.dem_size[2],
                                 k.stability_steps);
  text += fmt::format(" axis {} strain {:.17g}", in.lbm.axis, k.dem_strain);
  for (const auto* list : {&k.voxels, &k.taus, &k.gradients, &k.safeties}) {
    text += " |";
    for (double v : *list) text += fmt::format(" {:.17g}", v);
  }
  return text;
}

void calibrate_stage(Context& c, const std::vector<Cell>& cells) {
  const CalibrateInputs plan = calibrate_inputs(c, cells, false);
  stage(c, "calibrate", fingerprint_of(c.fingerprint.at("band") + calibrate_text(plan)), {c.request.out / "calibrate.json"}, [&] {
    const CalibrateInputs in = plan.settings.on && !cells.empty() ? calibrate_inputs(c, cells, true) : plan;
    const std::vector<CalibrateJob> jobs = calibrate_jobs(in);
    const JobCounts counts = cached_jobs(
        c, "calibrate", jobs.size(), [&](std::size_t i) { return jobs[i].work; }, [&](std::size_t i) { return jobs[i].key; }, [&](std::size_t i) { return jobs[i].run(); });
    const nlohmann::json out = calibrate_summary(in, [&](const std::string& key) { return job_result(c, "calibrate", key); });
    write_file_atomic(c.request.out / "calibrate.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
    return counts;
  });
}

void results_stage(Context& c, const std::vector<Cell>& cells) {
  std::string text;
  for (const auto& [name, fp] : c.fingerprint) text += name + " " + fp + "\n";
  stage(c, "results", fingerprint_of(text + "results v3"), {c.request.out / "results.json"}, [&] {
    CampaignData d;
    d.summary = read_json(shear::RunDir(c.run).summary());
    d.band = read_json(shear::RunDir(c.run).band());
    d.kc = read_json(c.request.out / "kc.json");
    d.strains = c.settings.strains;
    for (const Cell& cell : cells) d.zones.push_back(cell.zone);
    for (double strain : c.settings.strains) {
      std::vector<nlohmann::json> m;
      for (const Cell& cell : cells) m.push_back(job_result(c, "morph", cell_key(cell, strain)));
      d.morph.push_back(m);
      for (int axis : c.settings.axes) d.k[{strain, axis}] = cell_permeabilities(c, cells, strain, axis);
    }
    d.upscale_csv = c.request.out / "upscale.csv";
    d.block_csv = c.request.out / "block.csv";
    const nlohmann::json results = headline_results(d);
    write_file_atomic(c.request.out / "results.json", [&](std::ostream& os) { os << results.dump(1) << "\n"; });
    return JobCounts{1, 0};
  });
}

double calibrate_work(const CalibrateInputs& in) {
  double w = 0;
  for (const CalibrateJob& j : calibrate_jobs(in)) w += j.work;
  return w;
}

/// The progress bar's plan: each stage's work in estimated seconds of one core, from the cells'
/// voxel count and per-voxel costs measured on the default campaign (docs/cli.md, `reproduce`).
/// Only the bar and its ETA use it.
void plan_progress(Context& c, const std::vector<Cell>& cells) {
  if (cells.empty()) return;
  const CampaignSettings& s = c.settings;
  const double edge = cells.front().size / s.voxel, voxels = edge * edge * edge;  // of one cell
  // seconds per voxel at one thread (LBM: a whole converged solve; the block's ~5x a cell's, its
  // flow path being three cells long), measured on scenes/default.toml at 0.1 and 0.05 mm
  constexpr double kVoxelize = 2e-8, kMorph = 1e-8, kLbm = 6.5e-5, kBlockLbm = 3.2e-4, kOpenVdb = 1e-7, kOpenFoam = 2.5e-4, kFem = 0.05;
  c.work.voxelize = kVoxelize * voxels, c.work.morph = kMorph * voxels, c.work.lbm_cell = kLbm * voxels;
  c.work.block = kBlockLbm * 9 * voxels + kVoxelize * 9 * voxels;
  const double n_cells = static_cast<double>(cells.size()), n_strains = static_cast<double>(s.strains.size()), n_axes = static_cast<double>(s.axes.size());
  const double n_rev = static_cast<double>(rev_cells(cells).size() * s.rev_strains.size());
  double crosschecks = 0;
  if (wants(s, "openvdb")) crosschecks += n_strains * (kOpenVdb + kVoxelize) * voxels;
  if (wants(s, "openfoam")) crosschecks += 2 * kOpenFoam * voxels;
  c.progress.plan({{"voxelize", n_cells * n_strains * c.work.voxelize},
                   {"morph", n_cells * n_strains * c.work.morph},
                   {"perm", n_cells * n_strains * n_axes * c.work.lbm_cell},
                   {"upscale", n_strains * n_axes * kFem},
                   {"kc", 0.01},
                   {"rev", n_rev * c.work.lbm_cell},
                   {"block", s.block ? static_cast<double>(s.block_strains.size() * s.block_axes.size()) * c.work.block : 0.0},
                   {"crosschecks", crosschecks},
                   {"calibrate", calibrate_work(calibrate_inputs(c, cells, false))},
                   {"results", 0.01},
                   {"report", c.request.run_report ? 15.0 : 0.0}});
}

void report_stage(Context& c) {
  if (!c.request.run_report) return;
  stage(c, "report", fingerprint_of(c.fingerprint.at("results") + "\nreport " + c.request.report_fingerprint), {c.request.out / "report" / "index.html"}, [&] {
    c.request.run_report(c.request.out);
    return JobCounts{1, 0};
  });
}

}  // namespace

const std::vector<std::string>& campaign_stages() {
  static const std::vector<std::string> s = {"shear", "band", "voxelize", "morph", "perm", "upscale", "kc", "rev", "block", "crosschecks", "calibrate", "results", "report"};
  return s;
}

nlohmann::json run_campaign(const CampaignRequest& request) {
  Context c{request, load_campaign_settings(request.scene, request.overrides), StageLedger(request.out), request.out / "shear", {}, static_cast<std::size_t>(-1),
            CampaignProgress(!request.quiet), {}, {}};
  if (!request.from.empty()) c.from_index = stage_index(request.from);
  if (!request.only.empty()) stage_index(request.only);
  fs::create_directories(request.out);
  if (!request.provenance.is_null())
    write_file_atomic(request.out / "provenance.json", [&](std::ostream& os) { os << request.provenance.dump(1) << "\n"; });
  const auto start = Clock::now();
  // the campaign's phases, in order; each reads what the earlier ones wrote
  shear_stage(c);
  band_stage(c);
  const std::vector<Cell> cells = fs::exists(request.out / "cells.json") ? read_cells(request.out / "cells.json") : std::vector<Cell>{};
  plan_progress(c, cells);
  voxelize_stage(c, cells);
  morph_stage(c, cells);
  perm_stage(c, cells);
  upscale_stage(c, cells);
  kc_stage(c, cells);
  rev_stage(c, cells);
  block_stage(c, cells);
  crosschecks_stage(c, cells);
  calibrate_stage(c, cells);
  results_stage(c, cells);
  report_stage(c);
  nlohmann::json out = fs::exists(request.out / "results.json") ? read_json(request.out / "results.json") : nlohmann::json::object();
  out["stages"] = c.stage_report;
  out["wall_s"] = seconds_since(start);
  out["out"] = request.out.string();
  return out;
}

}  // namespace shearperm::pipeline

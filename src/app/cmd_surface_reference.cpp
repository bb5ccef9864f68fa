// shearperm surface-reference PACKING.csv --box … [--voxel DX] [--subdivisions K] [--samples N]
#include <chrono>

#include "common.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"

namespace shearperm::app {
namespace {
struct SurfaceReferenceOptions {
  std::string packing, box, cell, periodic, method = "both", output;
  double voxel = 0;
  int subdivisions = 2;
  std::int64_t samples = 20000;
  std::uint64_t seed = 1;
};
}  // namespace

Subcommand add_surface_reference(CLI::App& root, const GlobalOptions&) {
  auto opt = std::make_shared<SurfaceReferenceOptions>();
  CLI::App* cmd = root.add_subcommand("surface-reference", "exact-geometry surface area of the union of the spheres in a box (CGAL mesh and Monte Carlo)");
  cmd->add_option("packing", opt->packing, "particle CSV")->required();
  cmd->add_option("--box", opt->box, "box x0,y0,z0,x1,y1,z1 [m] (default: the file's '# box:')");
  cmd->add_option("--voxel", opt->voxel, "clip to the hull of the voxel centres of this voxel size, as Crofton sees it [m]");
  cmd->add_option("--periodic", opt->periodic, "periodic axes, e.g. xz, or none (default: the file's)");
  cmd->add_option("--cell", opt->cell, "periodic cell (default: the file's '# box:')");
  cmd->add_option("--method", opt->method, "cgal, montecarlo or both")->capture_default_str()->check(CLI::IsMember({"cgal", "montecarlo", "both"}));
  cmd->add_option("--subdivisions", opt->subdivisions, "CGAL mesh subdivision steps")->capture_default_str()->check(CLI::Range(1, 5));
  cmd->add_option("--samples", opt->samples, "Monte-Carlo points per sphere")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->seed, "Monte-Carlo seed")->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "also write the JSON here");
  return {cmd, [opt] {
    const voxel::Packing packing = voxel::read_particles_csv(opt->packing);
    const PackingFrame frame = resolve_frame(packing, opt->packing, opt->box, opt->periodic, opt->cell);
    const voxel::Box& box = frame.box;
    const auto& periodic = frame.periodic;
    const voxel::Box cell = frame.cell.value_or(box);
    const voxel::Box clip = opt->voxel > 0 ? voxel::voxel_centre_hull(box, opt->voxel) : box;
    const auto spheres = voxel::spheres_meeting_box(packing.spheres, clip, periodic, cell);

    nlohmann::json result{{"spheres", spheres.size()},
                          {"clip_box", {clip.lo[0], clip.lo[1], clip.lo[2], clip.hi[0], clip.hi[1], clip.hi[2]}}};
    if (opt->method != "montecarlo") {
      const auto t = std::chrono::steady_clock::now();
      const auto mesh = voxel::union_surface_area_cgal(spheres, clip, opt->subdivisions);
      result["cgal"] = {{"surface_area", mesh.area}, {"surface_area_mesh", mesh.area_mesh}, {"surface_area_coarser", mesh.area_coarse},
                        {"extrapolation_error", mesh.std_error}, {"triangles", mesh.elements}, {"subdivisions", opt->subdivisions},
                        {"wall_s", seconds_since(t)}};
    }
    if (opt->method != "cgal") {
      const auto t = std::chrono::steady_clock::now();
      const auto mc = voxel::union_surface_area_monte_carlo(spheres, clip, opt->samples, opt->seed);
      result["monte_carlo"] = {{"surface_area", mc.area}, {"std_error", mc.std_error}, {"samples", mc.elements},
                               {"seed", opt->seed}, {"wall_s", seconds_since(t)}};
    }
    emit_json(result, opt->output);
  }};
}

}  // namespace shearperm::app

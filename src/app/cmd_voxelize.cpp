// shearperm voxelize PACKING.csv --box x0,y0,z0,x1,y1,z1 --voxel DX [--method …] [--periodic AXES] -o IMG.mhd
#include <chrono>

#include "common.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "voxel/metaimage_io.hpp"
#include "voxel/pore_clusters.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::app {
namespace {
struct VoxelizeOptions {
  std::string packing, box, cell, periodic, method = "seedfill", output;
  double voxel = 0;
};
}  // namespace

Subcommand add_voxelize(CLI::App& root, const GlobalOptions&) {
  auto opt = std::make_shared<VoxelizeOptions>();
  CLI::App* cmd = root.add_subcommand("voxelize", "binary image (0 pore, 255 solid) of a box of a sphere packing");
  cmd->add_option("packing", opt->packing, "particle CSV (x,y,z,r in metres)")->required();
  cmd->add_option("--box", opt->box, "image box x0,y0,z0,x1,y1,z1 [m] (default: the file's '# box:')");
  cmd->add_option("--voxel", opt->voxel, "voxel edge [m]")->required();
  cmd->add_option("--method", opt->method, "seedfill (paper's Algorithm 1), raster, or openvdb")->capture_default_str();
  cmd->add_option("--periodic", opt->periodic, "periodic axes of the DEM cell, e.g. xz, or none (default: the file's '# periodic:')");
  cmd->add_option("--cell", opt->cell, "periodic DEM cell x0,y0,z0,x1,y1,z1 [m] (default: the file's '# box:')");
  cmd->add_option("-o,--output", opt->output, "output image IMG.mhd (+ IMG.raw)")->required();

  return {cmd, [opt] {
    const auto start = std::chrono::steady_clock::now();
    const voxel::Packing packing = voxel::read_particles_csv(opt->packing);
    const PackingFrame frame = resolve_frame(packing, opt->packing, opt->box, opt->periodic, opt->cell);
    voxel::VoxelizeSpec spec;
    spec.method = voxel::parse_voxel_method(opt->method);
    spec.dx = opt->voxel;
    spec.box = frame.box;
    spec.periodic = frame.periodic;
    spec.cell = frame.cell;
    if (!opt->output.ends_with(".mhd")) throw InputError("-o " + opt->output + " does not end in .mhd", "name the output IMG.mhd");

    const std::uint64_t memory_estimate = voxel::voxelize_memory_bytes(spec);
    require_memory(opt->output, "the image", memory_estimate, "use a coarser --voxel or a smaller --box");
    const auto t_voxelize = std::chrono::steady_clock::now();
    const voxel::Image image = voxel::voxelize(packing.spheres, spec);
    const double voxelize_s = seconds_since(t_voxelize);
    voxel::write_metaimage(opt->output, image);
    const auto& g = image.grid;
    emit_json({{"voxels", static_cast<std::int64_t>(image.data.size())},
               {"dims", {g.n[0], g.n[1], g.n[2]}},
               {"voxel_size", g.dx},
               {"origin", {g.origin[0], g.origin[1], g.origin[2]}},
               {"solid_fraction", 1.0 - voxel::porosity(image)},
               {"method", voxel::to_string(spec.method)},
               {"spheres", packing.spheres.size()},
               {"voxelize_s", voxelize_s},
               {"memory_estimate_bytes", memory_estimate},
               {"mvoxel_per_s", static_cast<double>(image.data.size()) / voxelize_s / 1e6},
               {"wall_s", seconds_since(start)},
               {"image", opt->output}},
              "");
  }};
}

}  // namespace shearperm::app

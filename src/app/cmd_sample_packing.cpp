// shearperm sample-packing --cell x0,y0,z0,x1,y1,z1 [--porosity P] [--d50 D] [--seed S] -o PACKING.csv
// A dense random periodic packing standing in for a DEM assembly (test and benchmark input).
#include "common.hpp"
#include "voxel/generators.hpp"
#include "voxel/particles_io.hpp"

namespace shearperm::app {
namespace {
struct SamplePackingOptions {
  std::string cell, output;
  voxel::DenseRandomSpec spec;
};
}  // namespace

Subcommand add_sample_packing(CLI::App& root, const GlobalOptions&) {
  auto opt = std::make_shared<SamplePackingOptions>();
  CLI::App* cmd = root.add_subcommand("sample-packing", "dense random periodic sphere packing with the paper's PSD (overlap relaxation, not DEM)");
  cmd->add_option("--cell", opt->cell, "periodic cell x0,y0,z0,x1,y1,z1 [m]")->required();
  cmd->add_option("--porosity", opt->spec.porosity, "target porosity")->capture_default_str()->check(CLI::Range(0.3, 0.99));
  cmd->add_option("--d50", opt->spec.d50, "median grain diameter by volume [m]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--sigma-ln", opt->spec.sigma_ln, "log-standard deviation of the diameters")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", opt->spec.seed, "random seed")->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "particle CSV to write")->required();
  return {cmd, [opt] {
    opt->spec.cell = parse_box(opt->cell, "--cell");
    const auto packing = voxel::dense_random_packing(opt->spec);
    voxel::Packing out;
    out.spheres = packing.spheres;
    out.box = opt->spec.cell;
    out.periodic = {true, true, true};
    voxel::write_particles_csv(opt->output, out);
    emit_json({{"spheres", packing.spheres.size()}, {"max_overlap_ratio", packing.max_overlap_ratio},
               {"sweeps", packing.sweeps}, {"seed", opt->spec.seed}, {"packing", opt->output}}, "");
  }};
}

}  // namespace shearperm::app

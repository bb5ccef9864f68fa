// shearperm perm IMG.mhd --axis x|y|z [--collision bgk|trt] [--tau T] [--bc pressure|periodic] [--mirror] [--tol E] [--vti F]
//                [--checkpoint FILE [--resume]]
#include <cstdio>
#include <memory>
#include <unistd.h>

#include "common.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "lbm/permeability.hpp"
#include "lbm/vti_writer.hpp"
#include "voxel/metaimage_io.hpp"

namespace shearperm::app {
namespace {
struct PermOptions {
  std::string image, axis = "x", collision = "trt", bc = "pressure", precision = "double", vti, output;
  lbm::PermeabilityRequest request;
};

int axis_index(const std::string& axis) { return axis == "x" ? 0 : axis == "y" ? 1 : 2; }
}  // namespace

Subcommand add_perm(CLI::App& root, const GlobalOptions& global) {
  auto opt = std::make_shared<PermOptions>();
  auto& r = opt->request;
  CLI::App* cmd = root.add_subcommand("perm", "lattice Boltzmann (D3Q19) permeability of a binary image along one axis");
  cmd->add_option("image", opt->image, "binary image IMG.mhd (0 pore, 255 solid)")->required();
  cmd->add_option("--axis", opt->axis, "flow axis")->capture_default_str()->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--collision", opt->collision, "bgk (the paper's) or trt (tau-independent k)")->capture_default_str()->check(CLI::IsMember({"bgk", "trt"}));
  cmd->add_option("--tau", r.tau, "relaxation time (viscosity (tau - 1/2)/3)")->capture_default_str();
  cmd->add_option("--magic", r.magic, "TRT magic parameter Λ")->capture_default_str();
  cmd->add_option("--bc", opt->bc, "pressure: fixed pressure on the two faces normal to the axis, no-slip on the others (the paper's); periodic: body force, fully periodic")->capture_default_str()->check(CLI::IsMember({"pressure", "periodic"}));
  cmd->add_option("--precision", opt->precision, "population storage: double, or float (half the memory traffic, double arithmetic)")
      ->capture_default_str()->check(CLI::IsMember({"float", "double"}));
  cmd->add_flag("--mirror", r.mirror, "with --bc periodic: append the image mirrored along the axis");
  cmd->add_option("--gradient", r.gradient, "driving pressure gradient (= body force density), lattice units")->capture_default_str();
  cmd->add_option("--tol", r.tolerance, "converged when k changes by less than this between checks")->capture_default_str();
  cmd->add_option("--check-every", r.check_every, "steps between convergence checks")->capture_default_str();
  cmd->add_option("--max-steps", r.max_steps, "step limit")->capture_default_str();
  cmd->add_flag("!--no-extrapolation", r.extrapolate, "do not jump along the slowest mode of the approach to steady state");
  cmd->add_option("--checkpoint", r.checkpoint, "write the solver state here (atomically) during the run, for --resume");
  cmd->add_option("--checkpoint-every", r.checkpoint_interval_s, "seconds of wall time between checkpoints")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--resume", r.resume, "continue from --checkpoint if it exists (same image and options); the result equals an uninterrupted run's");
  cmd->add_option("--vti", opt->vti, "write the velocity field (VTK ImageData) here");
  cmd->add_option("-o,--output", opt->output, "also write the JSON here");
  return {cmd, [opt, &global] {
    auto r = opt->request;
    if (r.resume && r.checkpoint.empty()) throw InputError("--resume needs --checkpoint FILE", "name the checkpoint to continue from");
    // progress on stderr for long runs: a terminal only, and not with --quiet
    auto progress_shown = std::make_shared<bool>(false);
    if (!global.quiet && ::isatty(STDERR_FILENO) == 1)
      r.on_check = [max = r.max_steps, tol = r.tolerance, progress_shown](long step, double change) {
        *progress_shown = true;
        std::fprintf(stderr, "\rperm: step %ld of at most %ld, relative change %.2e (converged below %.0e)   ", step, max, change, tol);
        std::fflush(stderr);
      };
    const voxel::Image image = voxel::read_metaimage(opt->image);
    r.n = image.grid.n;
    r.solid = image.data;
    r.dx = image.grid.dx;
    r.axis = axis_index(opt->axis);
    r.collision = opt->collision == "bgk" ? lbm::Collision::bgk : lbm::Collision::trt;
    r.boundary = opt->bc == "pressure" ? lbm::Boundary::pressure : lbm::Boundary::periodic;
    r.precision = opt->precision == "float" ? lbm::Precision::single : lbm::Precision::double_;
    // before anything large is allocated: refuse an image the machine cannot hold
    const std::uint64_t memory_estimate = lbm::permeability_memory_bytes(r);
    require_memory(opt->image, "the lattice Boltzmann solve", memory_estimate, "use a coarser voxel, a smaller box or --precision float");
    if (!global.quiet && ::isatty(STDERR_FILENO) == 1)
      std::fprintf(stderr, "perm: memory estimate %s (%s available)\n", format_bytes(memory_estimate).c_str(),
                   format_bytes(available_memory_bytes()).c_str());
    lbm::PermeabilityResult res;
    {
      // ends the progress line however the solve ends, so an error message starts on its own line
      const std::unique_ptr<bool, void (*)(bool*)> end_line(progress_shown.get(), [](bool* shown) {
        if (*shown) std::fputc('\n', stderr);
      });
      try {
        res = lbm::compute_permeability(r);
      } catch (const std::invalid_argument& e) {
        throw InputError(opt->image, 0, e.what());
      }
    }
    if (!opt->vti.empty() && res.percolating)
      lbm::write_velocity_vti(opt->vti, res.n, r.dx, image.grid.origin, res.voxel_of_node, res.flow.ux, res.flow.uy, res.flow.uz,
                              res.velocity_scale);
    emit_json({{"k", res.k},
               {"k_darcy", res.k / lbm::kDarcy},
               {"k_dissipation", res.k_dissipation},
               {"dissipation", res.k_dissipation},
               {"percolating", res.percolating},
               {"converged", res.converged},
               {"steps", res.steps},
               {"resumed_from", res.flow.resumed_from},
               {"extrapolations", res.flow.extrapolations},
               {"relative_change", res.relative_change},
               {"porosity", res.porosity},
               {"percolating_porosity", res.percolating_porosity},
               {"max_mach", res.max_mach},
               {"reynolds", res.reynolds},
               {"flux_mismatch", res.flux_mismatch},
               {"length", res.length},
               {"area", res.area},
               {"axis", opt->axis},
               {"collision", opt->collision},
               {"tau", r.tau},
               {"bc", opt->bc},
               {"mirror", r.mirror},
               {"precision", opt->precision},
               {"fluid_nodes", res.fluid_nodes},
               {"memory_estimate_bytes", memory_estimate},
               {"mflups", res.mflups},
               {"wall_s", res.wall_s},
               {"image", opt->image}},
              opt->output);
  }};
}

}  // namespace shearperm::app

// The crosschecks stage: external codes on a subset of the cells (docs/formats.md), each against
// the in-house result of the same input: OpenVDB's voxelizer on the first band cell at every
// strain (voxels that differ from the seed fill), CGAL's surface area of the middle band and host
// cells at the last strain against the Crofton estimate, OpenFOAM's permeability of the same two
// cells along the first axis against the LBM's (and the band/host ratio by both). A code this
// build or machine lacks is reported as skipped with the reason.
#include "core/atomic_file.hpp"
#include "openfoam_case/foam_permeability.hpp"
#include "pipeline/stages/common.hpp"
#include "voxel/metaimage_io.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"

namespace shearperm::pipeline {

namespace {

nlohmann::json openvdb_rows(const Context& c) {
  if (!voxel::openvdb_available()) return {{"skipped", "this build has no OpenVDB"}};
  const Cell& first = c.cells().front();
  nlohmann::json rows = nlohmann::json::array();
  for (double strain : c.settings.strains) {
    const Snapshot snap = read_snapshot(c.run, strain);
    voxel::VoxelizeSpec spec = snapshot_spec(cell_box(first), snap, c.settings.voxel);
    spec.method = voxel::VoxelMethod::openvdb;
    const voxel::Image ours = voxel::read_metaimage(image_path(c, first, strain));
    rows.push_back({{"cell", first.id}, {"strain", strain}, {"voxels", ours.data.size()},
                    {"voxels_differing", voxel::count_differences(ours, voxel::voxelize(snap.spheres, spec))}});
  }
  return rows;
}

nlohmann::json cgal_rows(const Context& c) {
  if (!voxel::cgal_available()) return {{"skipped", "this build has no CGAL"}};
  const double last = c.settings.strains.back();
  const Snapshot snap = read_snapshot(c.run, last);
  nlohmann::json rows = nlohmann::json::array();
  for (const Cell& cell : rev_cells(c.cells())) {
    const voxel::VoxelizeSpec spec = snapshot_spec(cell_box(cell), snap, c.settings.voxel);
    const voxel::Box clip = voxel::voxel_centre_hull(spec.box, c.settings.voxel);  // where the Crofton estimate measures
    const std::vector<voxel::Sphere> visible = voxel::spheres_meeting_box(snap.spheres, clip, spec.periodic, *spec.cell);
    const voxel::SurfaceEstimate ref = voxel::union_surface_area_cgal(visible, clip, 2);
    const double crofton = job_result(c, "morph", cell_key(cell, last)).at("surface_area").get<double>();
    rows.push_back({{"cell", cell.id}, {"zone", cell.zone}, {"strain", last}, {"area_cgal", ref.area}, {"area_crofton", crofton},
                    {"crofton_over_cgal", ref.area > 0 ? crofton / ref.area : 0.0}});
  }
  return rows;
}

nlohmann::json openfoam_rows(const Context& c) {
  if (foam::openfoam_bashrc().empty()) return {{"skipped", "OpenFOAM not found (install Debian's openfoam: scripts/install-deps.sh)"}};
  const double last = c.settings.strains.back();
  const int axis = c.settings.axes.front();
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> k_foam, k_lbm;
  for (const Cell& cell : rev_cells(c.cells())) {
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
  if (k_foam.size() == 2 && k_foam[1] > 0 && k_lbm[1] > 0) result["band_over_host"] = {{"openfoam", k_foam[0] / k_foam[1]}, {"lbm", k_lbm[0] / k_lbm[1]}};
  return result;
}

}  // namespace

Stage crosschecks_stage() {
  StageDecl d{"crosschecks", {"shear", "band", "voxelize", "morph", "perm"}, {"campaign.crosschecks", "campaign.voxel", "campaign.strains", "campaign.axes"},
              {"core", "voxel", "foam", "stages/crosschecks"}, {"crosschecks.json"}};
  return {d, [](Context& c) {
            nlohmann::json out = nlohmann::json::object();
            if (wants(c.settings, "openvdb")) out["openvdb"] = openvdb_rows(c);
            if (wants(c.settings, "cgal")) out["cgal"] = cgal_rows(c);
            if (wants(c.settings, "openfoam")) out["openfoam"] = openfoam_rows(c);
            write_file_atomic(c.request.out / "crosschecks.json", [&](std::ostream& os) { os << out.dump(1) << "\n"; });
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline

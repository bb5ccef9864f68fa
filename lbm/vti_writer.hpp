#pragma once
// Velocity field output as VTK XML ImageData (.vti) for ParaView streamlines (paper Fig. 13).
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace shearperm::lbm {

/// Writes cell data on the voxels: `velocity` = u / (∇p/μ) in m² (multiply by the pressure gradient
/// over the dynamic viscosity for m/s; zero in solid and removed pores) and `fluid` (1 where simulated).
/// `scale` converts lattice velocity to that unit (ν dx² / G). Atomic; throws RuntimeError.
void write_velocity_vti(const std::filesystem::path& path, const std::array<std::int64_t, 3>& n, double dx,
                        const std::array<double, 3>& origin, const std::vector<std::int64_t>& voxel_of_node,
                        const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& uz,
                        double scale);

}  // namespace shearperm::lbm

#include "lbm/vti_writer.hpp"

#include <fmt/format.h>

#include "core/atomic_file.hpp"

namespace shearperm::lbm {

void write_velocity_vti(const std::filesystem::path& path, const std::array<std::int64_t, 3>& n, double dx,
                        const std::array<double, 3>& origin, const std::vector<std::int64_t>& voxel_of_node,
                        const std::vector<double>& ux, const std::vector<double>& uy, const std::vector<double>& uz,
                        double scale) {
  const std::size_t voxels = static_cast<std::size_t>(n[0] * n[1] * n[2]);
  std::vector<float> velocity(3 * voxels, 0.0f);
  std::vector<std::uint8_t> fluid(voxels, 0);
  for (std::size_t node = 0; node < voxel_of_node.size(); ++node) {
    const auto v = static_cast<std::size_t>(voxel_of_node[node]);
    velocity[3 * v] = static_cast<float>(ux[node] * scale);
    velocity[3 * v + 1] = static_cast<float>(uy[node] * scale);
    velocity[3 * v + 2] = static_cast<float>(uz[node] * scale);
    fluid[v] = 1;
  }
  write_file_atomic(path, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << fmt::format("<ImageData WholeExtent=\"0 {} 0 {} 0 {}\" Origin=\"{:.17g} {:.17g} {:.17g}\" Spacing=\"{:.17g} {:.17g} {:.17g}\">\n",
                       n[0], n[1], n[2], origin[0], origin[1], origin[2], dx, dx, dx)
        << fmt::format("<Piece Extent=\"0 {} 0 {} 0 {}\">\n<CellData Vectors=\"velocity\">\n", n[0], n[1], n[2])
        << "<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t v = 0; v < voxels; ++v)
      out << fmt::format("{:.7g} {:.7g} {:.7g}\n", velocity[3 * v], velocity[3 * v + 1], velocity[3 * v + 2]);
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"fluid\" format=\"ascii\">\n";
    for (std::size_t v = 0; v < voxels; ++v) out << static_cast<int>(fluid[v]) << (v % 40 == 39 ? '\n' : ' ');
    out << "\n</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  });
}

}  // namespace shearperm::lbm

#include "voxel/euler_number.hpp"

#include <stdexcept>
#include <vector>

namespace shearperm::voxel {
namespace {

/// The 12 face-adjacent pairs of a 2x2x2 window, as pairs of bit indices.
std::vector<std::array<int, 2>> window_pairs() {
  std::vector<std::array<int, 2>> pairs;
  for (int b = 0; b < 8; ++b)
    for (int axis = 0; axis < 3; ++axis)
      if (!((b >> axis) & 1)) pairs.push_back({b, b | (1 << axis)});
  return pairs;
}

/// The 6 half-windows (4 voxels sharing one coordinate value), as bit masks.
std::vector<int> window_halves() {
  std::vector<int> halves;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int mask = 0;
      for (int b = 0; b < 8; ++b)
        if (((b >> axis) & 1) == side) mask |= 1 << b;
      halves.push_back(mask);
    }
  return halves;
}

}  // namespace

std::array<int, 256> euler_lut_times8(int connectivity) {
  if (connectivity != 6 && connectivity != 26) throw std::invalid_argument("Euler connectivity must be 6 or 26");
  const auto pairs = window_pairs();
  const auto halves = window_halves();
  std::array<int, 256> lut{};
  for (int c = 0; c < 256; ++c) {
    const int n_vox = __builtin_popcount(static_cast<unsigned>(c));
    int pairs_all = 0, pairs_any = 0;
    for (const auto& p : pairs) {
      const bool a = (c >> p[0]) & 1, b = (c >> p[1]) & 1;
      pairs_all += a && b;
      pairs_any += a || b;
    }
    int halves_all = 0, halves_any = 0;
    for (int mask : halves) {
      halves_all += (c & mask) == mask;
      halves_any += (c & mask) != 0;
    }
    if (connectivity == 6)
      lut[c] = n_vox - 2 * pairs_all + 4 * halves_all - 8 * (c == 255);
    else
      lut[c] = 8 * (c != 0) - 4 * halves_any + 2 * pairs_any - n_vox;
  }
  return lut;
}

std::array<std::int64_t, 256> pore_configuration_histogram(const Image& image) {
  const VoxelGrid& g = image.grid;
  const std::int64_t nx = g.n[0], ny = g.n[1], nz = g.n[2];
  // padded foreground mask: one background layer on every side
  const std::int64_t px = nx + 2, py = ny + 2, pz = nz + 2;
  std::vector<std::uint8_t> fg(static_cast<std::size_t>(px * py * pz), 0);
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        fg[static_cast<std::size_t>((i + 1) + px * ((j + 1) + py * (k + 1)))] = image.data[g.index(i, j, k)] == kPore;

  std::array<std::int64_t, 256> histogram{};
  const std::int64_t sy = px, sz = px * py;
  for (std::int64_t k = 0; k + 1 < pz; ++k)
    for (std::int64_t j = 0; j + 1 < py; ++j) {
      // the four rows of the window's column; a column's bits (dy, dz) sit at 2dy + 4dz, shifted by dx
      const std::uint8_t* r00 = &fg[static_cast<std::size_t>(px * (j + py * k))];
      const std::uint8_t *r10 = r00 + sy, *r01 = r00 + sz, *r11 = r00 + sy + sz;
      int previous = r00[0] | r10[0] << 2 | r01[0] << 4 | r11[0] << 6;
      for (std::int64_t i = 1; i < px; ++i) {
        const int column = r00[i] | r10[i] << 2 | r01[i] << 4 | r11[i] << 6;
        ++histogram[static_cast<std::size_t>(previous | column << 1)];
        previous = column;
      }
    }
  return histogram;
}

std::int64_t euler_number(const std::array<std::int64_t, 256>& histogram, int connectivity) {
  static const std::array<int, 256> lut6 = euler_lut_times8(6), lut26 = euler_lut_times8(26);
  if (connectivity != 6 && connectivity != 26) throw std::invalid_argument("Euler connectivity must be 6 or 26");
  const auto& lut = connectivity == 6 ? lut6 : lut26;
  std::int64_t sum8 = 0;
  for (int c = 0; c < 256; ++c) sum8 += histogram[static_cast<std::size_t>(c)] * lut[static_cast<std::size_t>(c)];
  if (sum8 % 8 != 0) throw std::logic_error("Euler number: window sum not a multiple of 8");
  return sum8 / 8;
}

std::int64_t euler_number(const Image& image, int connectivity) {
  return euler_number(pore_configuration_histogram(image), connectivity);
}

}  // namespace shearperm::voxel

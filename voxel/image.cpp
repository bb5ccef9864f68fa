#include "voxel/image.hpp"

#include <stdexcept>

namespace shearperm::voxel {

std::size_t count_differences(const Image& a, const Image& b) {
  if (a.data.size() != b.data.size()) throw std::invalid_argument("count_differences: images of different size");
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) n += a.data[i] != b.data[i];
  return n;
}

}  // namespace shearperm::voxel

#include "dem/spatial_sort.hpp"

#include <algorithm>

#include "dem/settings.hpp"

namespace shearperm::dem {
namespace {

/// Applies `order` (new position k holds old element order[k]) to one array.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::size_t k : order) out.push_back(v[k]);
  v.swap(out);
}

}  // namespace

std::array<int, 3> sort_axes(const shearperm::PeriodicBox& box) {
  if (box.periodic[2] && !box.periodic[1]) return {1, 2, 0};
  if (box.periodic[2] && !box.periodic[0]) return {0, 2, 1};
  return {2, 1, 0};
}

std::vector<std::int32_t> sort_spatially(Particles& p, std::vector<RigidBody>& bodies, const shearperm::PeriodicBox& box) {
  const std::size_t n = p.size();
  std::vector<std::int32_t> original(n);
  for (std::size_t i = 0; i < n; ++i) original[i] = static_cast<std::int32_t>(i);
  if (n < kSpatialSortMin) return original;
  // cells of the interaction range, slowest axis first (sort_axes)
  // (the cell is that of the default skin, 0.2 r_min, whatever the skin: the skin is a speed knob
  // that leaves the results' bits alone, and the grains' order would change them)
  double r_max = 0, r_min = 1e300;
  for (double r : p.radius) r_max = std::max(r_max, r), r_min = std::min(r_min, r);
  Vec3 lo = p.position[0];
  for (const Vec3& x : p.position) lo = lo.cwiseMin(x);
  const double cell = 2 * r_max + kDefaultSkin * r_min;
  const std::array<int, 3> axis = sort_axes(box);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = (p.position[i] - lo) / cell;
    const auto slow = static_cast<std::uint64_t>(c[axis[0]]), middle = static_cast<std::uint64_t>(c[axis[1]]), fast = static_cast<std::uint64_t>(c[axis[2]]);
    key[i] = (slow << 42) | (middle << 21) | fast;  // 21 bits per axis
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&key](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  permute(p.position, order), permute(p.velocity, order), permute(p.angular_velocity, order), permute(p.force, order);
  permute(p.torque, order), permute(p.rotation, order), permute(p.radius, order), permute(p.mass, order);
  permute(p.inertia, order), permute(p.material, order), permute(p.motion, order), permute(p.driven_velocity, order);
  permute(p.driven_angular_velocity, order), permute(p.body, order);
  std::vector<std::int32_t> internal(n);
  for (std::size_t k = 0; k < n; ++k) original[k] = static_cast<std::int32_t>(order[k]), internal[order[k]] = static_cast<std::int32_t>(k);
  for (RigidBody& b : bodies)
    for (int& m : b.members) m = internal[static_cast<std::size_t>(m)];
  return original;
}

}  // namespace shearperm::dem

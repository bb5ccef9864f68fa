#include "micro/profiles.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace shearperm::micro {
namespace {

void check(const Slabs& s) {
  if (s.count < 1 || !(s.hi > s.lo)) throw std::invalid_argument("profiles: need at least one slab and hi > lo");
}

}  // namespace

int Slabs::of(double y) const {
  if (!(y >= lo && y < hi)) return -1;
  return std::min(count - 1, static_cast<int>((y - lo) / width()));
}

std::vector<double> slab_mean(const Slabs& slabs, const std::vector<double>& coord, const std::vector<double>& value) {
  check(slabs);
  if (coord.size() != value.size()) throw std::invalid_argument("slab_mean: coordinates and values differ in number");
  std::vector<double> sum(static_cast<std::size_t>(slabs.count), 0.0), n(sum.size(), 0.0);
  for (std::size_t g = 0; g < coord.size(); ++g)
    if (const int k = slabs.of(coord[g]); k >= 0) sum[static_cast<std::size_t>(k)] += value[g], n[static_cast<std::size_t>(k)] += 1;
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] = n[k] > 0 ? sum[k] / n[k] : std::numeric_limits<double>::quiet_NaN();
  return sum;
}

std::vector<double> strain_increment(const Slabs& slabs, const std::vector<double>& mean_displacement) {
  check(slabs);
  const int n = slabs.count;
  if (static_cast<int>(mean_displacement.size()) != n) throw std::invalid_argument("strain_increment: one value per slab");
  // bridge empty slabs linearly between their filled neighbours
  std::vector<double> u = mean_displacement;
  for (int k = 0; k < n; ++k) {
    if (!std::isnan(u[static_cast<std::size_t>(k)])) continue;
    int a = k - 1, b = k + 1;
    while (a >= 0 && std::isnan(mean_displacement[static_cast<std::size_t>(a)])) --a;
    while (b < n && std::isnan(mean_displacement[static_cast<std::size_t>(b)])) ++b;
    if (a >= 0 && b < n)
      u[static_cast<std::size_t>(k)] = mean_displacement[static_cast<std::size_t>(a)] +
                                        (mean_displacement[static_cast<std::size_t>(b)] - mean_displacement[static_cast<std::size_t>(a)]) * (k - a) / (b - a);
  }
  std::vector<double> out(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
  if (n < 2) return out;
  const double h = slabs.width();
  for (int k = 0; k < n; ++k) {
    const int a = k == 0 ? 0 : k - 1, b = k == n - 1 ? n - 1 : k + 1;
    out[static_cast<std::size_t>(k)] = (u[static_cast<std::size_t>(b)] - u[static_cast<std::size_t>(a)]) / ((b - a) * h);
  }
  return out;
}

std::vector<Eigen::Matrix3d> slab_stress(const Slabs& slabs, const std::vector<SlabContact>& contacts, double area) {
  check(slabs);
  if (!(area > 0)) throw std::invalid_argument("slab_stress: area must be positive");
  std::vector<std::vector<ContactForce>> by_slab(static_cast<std::size_t>(slabs.count));
  for (const SlabContact& c : contacts)
    if (const int k = slabs.of(c.midpoint); k >= 0) by_slab[static_cast<std::size_t>(k)].push_back(c.contact);
  std::vector<Eigen::Matrix3d> out;
  for (const auto& list : by_slab) out.push_back(contact_stress(list, slabs.width() * area));
  return out;
}

}  // namespace shearperm::micro

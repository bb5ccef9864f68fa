#include "dem/equilibrium.hpp"

#include <limits>
#include <stdexcept>

namespace shearperm::dem {

double unbalanced_force_ratio(const std::vector<Vec3>& grain_resultants, const std::vector<Vec3>& contact_forces) {
  double resultant = 0, contact = 0;
  for (const Vec3& f : grain_resultants) resultant += f.norm();
  for (const Vec3& f : contact_forces) contact += f.norm();
  return unbalanced_force_ratio(resultant, grain_resultants.size(), contact, contact_forces.size());
}

double unbalanced_force_ratio(double resultant_sum, std::size_t grains, double contact_sum, std::size_t contacts) {
  if (grains == 0) throw std::invalid_argument("unbalanced force: no grains");
  const double resultant = resultant_sum / static_cast<double>(grains);
  if (contacts == 0 || contact_sum == 0) return resultant == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return resultant / (contact_sum / static_cast<double>(contacts));
}

ContactNetwork contact_network(std::size_t grains, const std::vector<std::pair<int, int>>& pairs, int min_contacts) {
  if (grains == 0) throw std::invalid_argument("contact network: no grains");
  std::vector<std::vector<int>> neighbours(grains);
  for (const auto& [i, j] : pairs) {
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= grains || static_cast<std::size_t>(j) >= grains || i == j)
      throw std::invalid_argument("contact network: contact (" + std::to_string(i) + ", " + std::to_string(j) + ") is not a pair of grains");
    neighbours[static_cast<std::size_t>(i)].push_back(j), neighbours[static_cast<std::size_t>(j)].push_back(i);
  }
  std::vector<int> degree(grains);
  for (std::size_t g = 0; g < grains; ++g) degree[g] = static_cast<int>(neighbours[g].size());
  // peel: a removed grain takes its contacts with it, which may leave a neighbour below the minimum
  std::vector<char> removed(grains, 0);
  std::vector<int> stack;
  for (std::size_t g = 0; g < grains; ++g)
    if (degree[g] < min_contacts) removed[g] = 1, stack.push_back(static_cast<int>(g));
  while (!stack.empty()) {
    const auto g = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    for (int k : neighbours[g]) {
      const auto kk = static_cast<std::size_t>(k);
      if (removed[kk]) continue;
      if (--degree[kk] < min_contacts) removed[kk] = 1, stack.push_back(k);
    }
  }
  ContactNetwork out;
  out.coordination = 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(grains);
  std::size_t kept = 0, kept_ends = 0;
  for (std::size_t g = 0; g < grains; ++g)
    if (!removed[g]) ++kept, kept_ends += static_cast<std::size_t>(degree[g]);
  out.rattlers = grains - kept;
  out.is_rattler = std::move(removed);
  out.rattler_fraction = static_cast<double>(out.rattlers) / static_cast<double>(grains);
  out.mechanical_coordination = kept > 0 ? static_cast<double>(kept_ends) / static_cast<double>(kept) : 0.0;
  return out;
}

}  // namespace shearperm::dem

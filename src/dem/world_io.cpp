// World::save / World::load: a plain binary dump of the dynamic state (native byte order; a
// checkpoint is read back by the same build on the same machine).
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/binary_io.hpp"
#include "dem/world.hpp"

namespace shearperm::dem {
namespace {

struct Out {
  std::ostream& os;
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    os.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void vec(const Vec3& v) { pod(v[0]), pod(v[1]), pod(v[2]); }
  template <class T>
  void list(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) item(x);
  }
  template <class T>
  void item(const T& x) {
    if constexpr (std::is_same_v<T, Vec3>) vec(x);
    else pod(x);
  }
  void item(const ContactState& c) { vec(c.tangential_force), pod(c.tangential_energy), pod(c.normal_force), pod(c.touching), pod(c.sliding); }
  void item(const ThorntonRandallState& t) { pod(t.branch), vec(t.axis), pod(t.turning_load), pod(t.turning_unload), pod(t.previous_normal); }
};

struct In {
  std::istream& is;
  template <class T>
  void pod(T& v) {
    if (!is.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error("checkpoint truncated");
  }
  void vec(Vec3& v) { pod(v[0]), pod(v[1]), pod(v[2]); }
  template <class T>
  void list(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    // a damaged length must not become an allocation (libFuzzer: 100 GB from one changed byte);
    // every item takes at least one byte of the file
    if (n > (std::uint64_t{1} << 34) || n > bytes_left(is)) throw std::runtime_error("checkpoint corrupt (a list longer than the file)");
    v.resize(static_cast<std::size_t>(n));
    for (T& x : v) item(x);
  }
  template <class T>
  void item(T& x) {
    if constexpr (std::is_same_v<T, Vec3>) vec(x);
    else pod(x);
  }
  /// A bool from its byte: a damaged byte other than 0 or 1 must not become a bool (reading it is
  /// undefined behaviour; UBSan caught load() reading one).
  void flag(bool& b) {
    std::uint8_t v = 0;
    pod(v);
    if (v > 1) throw std::runtime_error("checkpoint corrupt (a flag that is neither 0 nor 1)");
    b = v == 1;
  }
  void item(ContactState& c) { vec(c.tangential_force), pod(c.tangential_energy), pod(c.normal_force), flag(c.touching), flag(c.sliding); }
  void item(ThorntonRandallState& t) { pod(t.branch), vec(t.axis), pod(t.turning_load), pod(t.turning_unload), pod(t.previous_normal); }
};

}  // namespace

void World::save(std::ostream& os) const {
  Out o{os};
  o.pod(static_cast<std::uint64_t>(p_.size()));
  o.list(p_.position), o.list(p_.velocity), o.list(p_.angular_velocity), o.list(p_.force), o.list(p_.torque), o.list(p_.rotation);
  o.list(p_.radius), o.list(p_.mass), o.list(p_.inertia), o.list(p_.material), o.list(p_.motion);
  o.list(p_.driven_velocity), o.list(p_.driven_angular_velocity), o.list(p_.body);
  o.pod(static_cast<std::uint64_t>(bodies_.size()));
  for (const RigidBody& b : bodies_) o.list(b.members), o.vec(b.velocity), o.pod(b.driven), o.vec(b.external_force), o.vec(b.contact_force), o.pod(b.mass);
  o.pod(time_), o.pod(steps_), o.pod(dt_);
  o.list(original_);
  o.vec(box_.lo), o.vec(box_.hi), o.vec(cell_.rate());
  const NeighbourList& list = neighbours_;
  o.list(list.pairs), o.list(list.state), o.list(forces_.plane_state), o.list(list.tr), o.list(forces_.plane_tr);
  o.list(list.history), o.list(forces_.plane_history);
  o.list(list.built_at);
  o.pod(static_cast<std::uint64_t>(list.finished.size()));
  for (const auto& [key, r] : list.finished) o.pod(r);
  o.pod(energy_);
  o.vec(list.stretch_since_build());  // the cell's stretch since the list build (a compaction strains the cell): the rebuild test reads it
  if (!os) throw std::runtime_error("cannot write the checkpoint");
}

void World::load(std::istream& is) {
  In in{is};
  std::uint64_t n = 0;
  in.pod(n);
  if (n != p_.size()) throw std::runtime_error("the checkpoint holds " + std::to_string(n) + " particles, the scene " + std::to_string(p_.size()));
  in.list(p_.position), in.list(p_.velocity), in.list(p_.angular_velocity), in.list(p_.force), in.list(p_.torque), in.list(p_.rotation);
  in.list(p_.radius), in.list(p_.mass), in.list(p_.inertia), in.list(p_.material), in.list(p_.motion);
  in.list(p_.driven_velocity), in.list(p_.driven_angular_velocity), in.list(p_.body);
  // the lists must hold the announced particles (fuzz_world_state: lists of length 0 all agreed with
  // each other, and a world of no particles was loaded into a scene of two)
  if (p_.size() != n) throw std::runtime_error("checkpoint corrupt (a particle array of another length)");
  std::uint64_t bodies = 0;
  in.pod(bodies);
  if (bodies != bodies_.size()) throw std::runtime_error("the checkpoint has another number of rigid bodies");
  for (RigidBody& b : bodies_) {
    in.list(b.members), in.vec(b.velocity);
    for (bool& d : b.driven) in.flag(d);
    in.vec(b.external_force), in.vec(b.contact_force), in.pod(b.mass);
  }
  in.pod(time_), in.pod(steps_), in.pod(dt_);
  in.list(original_);
  inverse_.clear();
  Vec3 rate = Vec3::Zero();
  in.vec(box_.lo), in.vec(box_.hi), in.vec(rate);
  cell_.restore_rate(rate);
  NeighbourList& list = neighbours_;
  const std::size_t planes = forces_.plane_state.size();
  in.list(list.pairs), in.list(list.state), in.list(forces_.plane_state), in.list(list.tr), in.list(forces_.plane_tr);
  in.list(list.history), in.list(forces_.plane_history);
  if (forces_.plane_state.size() != planes) throw std::runtime_error("the checkpoint has another number of planes");
  std::uint64_t count = 0;
  in.list(list.built_at);
  in.pod(count);
  list.finished.clear();
  for (std::uint64_t k = 0; k < count; ++k) {
    ContactRecord r;
    in.pod(r);
    list.finished[{r.i, r.j}] = r;
  }
  in.pod(energy_);
  Vec3 stretch = Vec3::Ones();
  in.vec(stretch);
  neighbours_.restore_stretch(stretch);
  check_loaded_indices();
  // what the force evaluation that made the saved forces summed
  forces_.recompute_affine_virial(p_, neighbours_, split_, box_, parallel());
}

void World::check_loaded_indices() const {
  // a damaged checkpoint may read in full and still index outside the arrays: refuse it here,
  // before affine_virial() or a step follows its indices
  const std::size_t n = p_.size();
  const auto corrupt = [](const char* what) { throw std::runtime_error(std::string("checkpoint corrupt (") + what + ")"); };
  const auto same_size = [n](const auto&... v) { return ((v.size() == n) && ...); };
  if (!same_size(p_.position, p_.velocity, p_.angular_velocity, p_.force, p_.torque, p_.rotation, p_.radius, p_.mass, p_.inertia,
                 p_.material, p_.motion, p_.driven_velocity, p_.driven_angular_velocity, p_.body, original_, neighbours_.built_at))
    corrupt("a particle array of another length");
  // a damaged number must not become the state (fuzz_world_state: a NaN position was loaded)
  const auto finite = [](const auto& v) {
    for (const auto& x : v)
      if constexpr (std::is_same_v<std::decay_t<decltype(x)>, double>) {
        if (!std::isfinite(x)) return false;
      } else if (!x.allFinite()) {
        return false;
      }
    return true;
  };
  if (!finite(p_.position) || !finite(p_.velocity) || !finite(p_.angular_velocity) || !finite(p_.force) || !finite(p_.torque) ||
      !finite(p_.rotation) || !finite(p_.radius) || !finite(p_.mass) || !finite(p_.inertia) || !finite(p_.driven_velocity) ||
      !finite(p_.driven_angular_velocity) || !std::isfinite(time_) || !std::isfinite(dt_))
    corrupt("a non-finite number");
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.material[i] < 0 || static_cast<std::size_t>(p_.material[i]) >= materials_.size()) corrupt("a material index out of range");
    if (p_.body[i] < -1 || p_.body[i] >= static_cast<int>(bodies_.size())) corrupt("a rigid body index out of range");
    if (original_[i] < 0 || static_cast<std::size_t>(original_[i]) >= n) corrupt("a particle number out of range");
    if (static_cast<int>(p_.motion[i]) > static_cast<int>(Motion::driven)) corrupt("an unknown motion");
  }
  for (const RigidBody& b : bodies_)
    for (int m : b.members)
      if (m < 0 || static_cast<std::size_t>(m) >= n) corrupt("a rigid body member out of range");
  const NeighbourList& list = neighbours_;
  for (const PairIndex& pr : list.pairs) {
    if (pr.i < 0 || pr.j < 0 || static_cast<std::size_t>(pr.i) >= n || static_cast<std::size_t>(pr.j) >= n) corrupt("a pair index out of range");
    if (same_body(p_, static_cast<std::size_t>(pr.i), static_cast<std::size_t>(pr.j)))
      corrupt("a pair of one rigid body is listed: a checkpoint of another build; run again without --resume");
  }
  for (std::size_t k = 1; k < list.pairs.size(); ++k)
    if (!(list.pairs[k - 1] < list.pairs[k])) corrupt("the pair list is not sorted");
  if (list.state.size() != list.pairs.size() || (use_tr() && list.tr.size() != list.pairs.size()) ||
      (s_.record_contacts && list.history.size() != list.pairs.size()))
    corrupt("pair lists of different lengths");
  const std::size_t plane_contacts = forces_.plane_state.size();
  if ((use_tr() && forces_.plane_tr.size() != plane_contacts) || (s_.record_contacts && forces_.plane_history.size() != plane_contacts))
    corrupt("plane lists of different lengths");
}

}  // namespace shearperm::dem

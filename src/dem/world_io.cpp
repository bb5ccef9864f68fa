// World::save / World::load: a plain binary dump of the dynamic state (native byte order; a
// checkpoint is read back by the same build on the same machine).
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
  o.vec(box_.lo), o.vec(box_.hi), o.vec(box_rate_);
  o.list(pairs_), o.list(pair_state_), o.list(plane_state_), o.list(pair_tr_), o.list(plane_tr_);
  o.list(pair_history_), o.list(plane_history_);
  o.list(built_at_);
  o.pod(static_cast<std::uint64_t>(finished_.size()));
  for (const auto& [key, r] : finished_) o.pod(r);
  o.pod(energy_);
  o.vec(built_stretch_);  // the cell's stretch since the list build (a compaction strains the cell): the rebuild test reads it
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
  in.vec(box_.lo), in.vec(box_.hi), in.vec(box_rate_);
  const std::size_t planes = plane_state_.size();
  in.list(pairs_), in.list(pair_state_), in.list(plane_state_), in.list(pair_tr_), in.list(plane_tr_);
  in.list(pair_history_), in.list(plane_history_);
  if (plane_state_.size() != planes) throw std::runtime_error("the checkpoint has another number of planes");
  std::uint64_t count = 0;
  in.list(built_at_);
  in.pod(count);
  finished_.clear();
  for (std::uint64_t k = 0; k < count; ++k) {
    ContactRecord r;
    in.pod(r);
    finished_[{r.i, r.j}] = r;
  }
  in.pod(energy_);
  in.vec(built_stretch_);
  check_loaded_indices();
  affine_virial_ = affine_virial();  // what the force evaluation that made the saved forces summed
}

void World::check_loaded_indices() const {
  // a damaged checkpoint may read in full and still index outside the arrays: refuse it here,
  // before affine_virial() or a step follows its indices
  const std::size_t n = p_.size();
  const auto corrupt = [](const char* what) { throw std::runtime_error(std::string("checkpoint corrupt (") + what + ")"); };
  const auto same_size = [n](const auto&... v) { return ((v.size() == n) && ...); };
  if (!same_size(p_.position, p_.velocity, p_.angular_velocity, p_.force, p_.torque, p_.rotation, p_.radius, p_.mass, p_.inertia,
                 p_.material, p_.motion, p_.driven_velocity, p_.driven_angular_velocity, p_.body, original_, built_at_))
    corrupt("a particle array of another length");
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.material[i] < 0 || static_cast<std::size_t>(p_.material[i]) >= materials_.size()) corrupt("a material index out of range");
    if (p_.body[i] < -1 || p_.body[i] >= static_cast<int>(bodies_.size())) corrupt("a rigid body index out of range");
    if (original_[i] < 0 || static_cast<std::size_t>(original_[i]) >= n) corrupt("a particle number out of range");
    if (static_cast<int>(p_.motion[i]) > static_cast<int>(Motion::driven)) corrupt("an unknown motion");
  }
  for (const RigidBody& b : bodies_)
    for (int m : b.members)
      if (m < 0 || static_cast<std::size_t>(m) >= n) corrupt("a rigid body member out of range");
  for (const PairIndex& pr : pairs_) {
    if (pr.i < 0 || pr.j < 0 || static_cast<std::size_t>(pr.i) >= n || static_cast<std::size_t>(pr.j) >= n) corrupt("a pair index out of range");
    if (same_body(static_cast<std::size_t>(pr.i), static_cast<std::size_t>(pr.j)))
      corrupt("a pair of one rigid body is listed: a checkpoint of another build; run again without --resume");
  }
  for (std::size_t k = 1; k < pairs_.size(); ++k)
    if (!(pairs_[k - 1] < pairs_[k])) corrupt("the pair list is not sorted");
  if (pair_state_.size() != pairs_.size() || (use_tr() && pair_tr_.size() != pairs_.size()) ||
      (s_.record_contacts && pair_history_.size() != pairs_.size()))
    corrupt("pair lists of different lengths");
  if ((use_tr() && plane_tr_.size() != plane_state_.size()) || (s_.record_contacts && plane_history_.size() != plane_state_.size()))
    corrupt("plane lists of different lengths");
}

}  // namespace shearperm::dem

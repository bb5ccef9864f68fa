#include "shear/time_loop.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "dem/world.hpp"

namespace shearperm::shear {

void run_loop(const std::function<bool()>& finished, const std::function<long()>& advance, const std::vector<Observer*>& observers) {
  while (!finished()) {
    const long step = advance();
    for (Observer* o : observers) o->after_step(step);
  }
}

StabilityCheck::StabilityCheck(const dem::World& w, long every, const std::string& source)
    : Every(every, [&w, source](long) {
        try {
          w.check_stability();
        } catch (const std::runtime_error& e) {
          throw RuntimeError(source + ": " + e.what());
        }
      }) {}

}  // namespace shearperm::shear

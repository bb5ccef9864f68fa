#pragma once
// The one time loop of every run (the compaction, the shear, a `dem` scene): advance one step,
// then let each observer look, in the order given (a row before the checkpoint that follows it).
// The observers are what a run does besides integrating: the stability check, history rows,
// snapshots, checkpoints, progress.
#include <functional>
#include <string>
#include <vector>

#include "core/progress.hpp"

namespace shearperm::dem {
class World;
}

namespace shearperm::shear {

class Observer {
public:
  virtual ~Observer() = default;
  /// After each step; `step` counts the run's own steps (not the World's: a shear starts late).
  virtual void after_step(long step) = 0;
};

/// advance() (returns the step count after it) until finished(); the observers after each step.
void run_loop(const std::function<bool()>& finished, const std::function<long()>& advance, const std::vector<Observer*>& observers);

/// Calls `f(step)` every `every` steps.
class Every : public Observer {
public:
  Every(long every, std::function<void(long)> f) : every_(every), f_(std::move(f)) {}
  void after_step(long step) override {
    if (step % every_ == 0) f_(step);
  }

private:
  long every_;
  std::function<void(long)> f_;
};

/// World::check_stability every `every` steps; its failure becomes RuntimeError "SOURCE: what".
class StabilityCheck : public Every {
public:
  StabilityCheck(const dem::World& w, long every, const std::string& source);
};

/// A progress line every `every` steps (Progress throttles it off a terminal).
class ProgressLine : public Every {
public:
  ProgressLine(Progress& progress, long every, std::function<std::string(long)> line)
      : Every(every, [&progress, line = std::move(line)](long step) { progress(line(step)); }) {}
};

}  // namespace shearperm::shear

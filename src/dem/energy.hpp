#pragma once
// A World's energy bookkeeping: what is stored now, what has been dissipated and what the drivers
// have put in since the start. Plain data; nothing here throws.

namespace shearperm::dem {

struct Energy {
  double kinetic = 0, elastic = 0;                           // J at t_n (translation + rotation)
  double friction = 0, viscous = 0, mass_damping = 0;         // J dissipated since the start (mass_damping: mass damping and numerical relaxation)
  double external_work = 0;                                   // J done on the system by drivers and gravity
  double initial = 0;                                         // kinetic + elastic at the start
  /// kinetic + elastic + dissipated - external work - initial: zero up to the time-stepping error.
  double balance() const { return kinetic + elastic + friction + viscous + mass_damping - external_work - initial; }
};

}  // namespace shearperm::dem

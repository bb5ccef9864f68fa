#pragma once
// What the shear records in history.csv: per row the means over its interval of Eq. 3 over the
// grains between the platens (micro::sample_stress), porosity, coordination, sliding, and the
// platen's stresses; the energies at the row's step.
#include <string>

#include <Eigen/Core>

#include "dem/simple_shear.hpp"

namespace shearperm::shear {

struct ShearMeasures {
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();  // Eq. 3 over V_Ω = A H, compression positive, Pa
  double mean_stress = 0;
  double stress_ratio = 0;     // -σ_xy/σ_yy
  double porosity = 0;         // 1 - solid volume between the platens' inner faces / A H (exact caps)
  double coordination = 0;     // contacts per free grain (a grain-platen contact counts once)
  double sliding_fraction = 0; // of the touching contacts
  std::size_t contacts = 0;
};

ShearMeasures measure(const dem::SimpleShear& shear);

/// Means over one history interval: the platen's stresses every step, the measures every few
/// steps. A row of instants would alias the sample's elastic ringing (slip events in the band set
/// off vertical oscillations of a few 1e-4 s that move the Eq. 3 σ_yy by ±30% late in a run).
struct IntervalMean {
  ShearMeasures sum;
  double platen_normal = 0, platen_shear = 0;
  long samples = 0, platen_samples = 0;
  void add(const ShearMeasures& m);
  void add_platen(double normal, double shear);
  ShearMeasures mean() const;
};

/// The history.csv header and one row (the means of `interval`; emptied after).
std::string history_header();
std::string history_row(const dem::SimpleShear& shear, IntervalMean& interval, double wall_s);

}  // namespace shearperm::shear

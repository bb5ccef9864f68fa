#pragma once
// The micro stage of a shear run (the paper's Sect. 3.1.2-3.1.3, Figs. 8-9) on two snapshots of the
// assembly: height profiles of porosity, shear strain increment, rotation increment and horizontal
// stress (Eq. 3 per slab), the contact fabric inside and outside the band, the band's centre and
// thickness (locate_band) and the paper's 12 unit cells. Plain arrays in, numbers out: any
// snapshot reader can feed it (src/shear reads a run directory's).
#include <iosfwd>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/periodic_box.hpp"
#include "micro/fabric.hpp"
#include "micro/profiles.hpp"

namespace shearperm::micro {

/// One snapshot of the sheared assembly, grain g at index g (platen 0: a free grain).
struct ShearState {
  std::vector<Eigen::Vector3d> position;
  std::vector<double> radius, rotation_z, platen;
  struct Contact {
    std::size_t i = 0, j = 0;
    Eigen::Vector3d branch, force;  // i's centre to j's; the force on j
  };
  std::vector<Contact> contacts;
  double strain = 0, bottom = 0, top = 0, d50 = 0, stress = 0;  // platen faces (m), D50 (m), σ_yy* (Pa)
  PeriodicBox box;
};

struct BandOptions {
  double slab = 0;  // m, 0: D50
  double cell = 0;  // m, 0: 4 D50
  int bins = 18;
};

struct BandAnalysis {
  Slabs slabs;
  std::vector<double> porosity, strain_increment, rotation_increment;
  std::vector<Eigen::Matrix3d> stress;  // Eq. 3 per slab
  double strain_from = 0, strain_to = 0, reference_stress = 0;
  PlaneFabric initial, band, host;      // roses (Fig. 9)
  nlohmann::json summary;               // band.json's object
};

/// The increment from `a` to `b` (b later), the initial fabric from `initial`.
BandAnalysis analyse_band(const ShearState& initial, const ShearState& a, const ShearState& b, const BandOptions& options);

/// profiles.csv (Fig. 8) and fabric.csv (Fig. 9) of an analysis.
void write_profiles(std::ostream& os, const BandAnalysis& r);
void write_fabric(std::ostream& os, const BandAnalysis& r, int bins);

}  // namespace shearperm::micro

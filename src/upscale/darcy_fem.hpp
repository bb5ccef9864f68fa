#pragma once
// Steady single-phase Darcy flow through a box of unit cells, each of constant permeability:
// -div(K grad p) = 0, p = 1 on the face normal to `axis` at its start and 0 at its end, no flow
// through the other four faces; trilinear hexahedra (Q1) on a structured grid with `refine`
// elements per cell edge. The effective permeability k_eff = Q L / (A Δp) takes Q from the nodal
// reactions of the assembled system, which conserve mass exactly for the discrete problem (Hughes,
// Engel, Mazzei & Larson 2000, J. Comput. Phys. 163:467, "The continuous Galerkin method is
// locally conservative"), not from differentiated pressures.
#include <array>
#include <cstddef>
#include <string>

#include "upscale/averages.hpp"
#include "upscale/cell_field.hpp"

namespace shearperm::upscale {

struct DarcyOptions {
  std::array<int, 3> refine{1, 1, 1};  // elements per cell edge along x, y, z
  double tolerance = 1e-10;            // relative residual |b - A p| / |b| of the iterative solve
  std::size_t direct_below = 5000;     // unknowns: below, sparse Cholesky (LDLT, no supernodes: its fill-in grows fast in 3-D); above, CG + incomplete Cholesky
};

struct DarcyResult {
  double k_eff = 0;          // m²
  double inflow = 0;         // m³/s through the inlet for Δp = 1 Pa and viscosity 1 Pa s
  double outflow = 0;        // m³/s through the outlet, same units
  double flux_mismatch = 0;  // |inflow - outflow| / inflow (0 without flow)
  bool open_path = false;    // some path of open cells joins the two faces
  std::size_t elements = 0, nodes = 0, unknowns = 0;
  std::size_t closed_cells = 0, removed_nodes = 0;  // zero-k cells; nodes no flow reaches (removed)
  std::string solver;        // "direct" (SimplicialLDLT), "cg-ichol" or "none" (nothing to solve)
  long iterations = 0;       // CG iterations (0 for the direct solver)
  double residual = 0;       // relative residual of the solved system
  CellAverages averages;     // of the cells along the axis, with the Wiener bounds
};

/// Solves the problem on `field` (validated: see validate()) along `axis` (0, 1, 2). A field with no
/// open path between the two faces gives k_eff = 0 without solving.
/// Throws std::invalid_argument for a bad axis or refinement, RuntimeError when the iterative
/// solver does not reach the tolerance or k_eff leaves the Wiener bounds (a defect, not bad input).
DarcyResult solve_darcy(const CellField& field, int axis, const DarcyOptions& options = {});

}  // namespace shearperm::upscale

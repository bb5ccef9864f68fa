// FEM Darcy upscaling (src/upscale) against closed forms: homogeneous and layered blocks, a
// rotated layered tensor, the 2-D checkerboard (Keller's duality), discrete mass conservation and
// the Wiener bounds on random fields, closed cells.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "upscale/darcy_fem.hpp"

namespace shearperm::upscale {
namespace {

const Eigen::Vector3d mm4(4e-3, 4e-3, 4e-3);

DarcyOptions refined(int r) {
  DarcyOptions o;
  o.refine = {r, r, r};
  return o;
}

TEST(DarcyFem, HomogeneousScalarBlockGivesItsPermeabilityAlongEachAxis) {
  const CellField f = uniform_field({2, 3, 2}, Eigen::Vector3d(1e-3, 2e-3, 1.5e-3), 3e-12 * Eigen::Matrix3d::Identity());
  for (int r = 1; r <= 4; ++r)
    for (int axis = 0; axis < 3; ++axis) {
      const DarcyResult res = solve_darcy(f, axis, refined(r));
      EXPECT_NEAR(res.k_eff / 3e-12, 1.0, 1e-10) << "refine " << r << " axis " << axis;
    }
}

TEST(DarcyFem, DiagonalAnisotropicBlockGivesTheComponentAlongTheAxis) {
  const Eigen::Vector3d k(1e-12, 5e-12, 2e-11);
  const CellField f = uniform_field({3, 2, 2}, mm4, k.asDiagonal());
  for (int r = 1; r <= 4; ++r)
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(solve_darcy(f, axis, refined(r)).k_eff / k[axis], 1.0, 1e-10) << "refine " << r << " axis " << axis;
}

TEST(DarcyFem, LayersInSeriesGiveTheHarmonicMeanAndInParallelTheArithmetic) {
  const double layer_k[4] = {1e-12, 8e-12, 3e-13, 2e-12};
  CellField series = uniform_field({4, 1, 1}, mm4, Eigen::Matrix3d::Identity());
  CellField parallel = uniform_field({1, 4, 1}, mm4, Eigen::Matrix3d::Identity());
  double inverse_sum = 0, sum = 0;
  for (int i = 0; i < 4; ++i) {
    series.k[i] = parallel.k[i] = layer_k[i] * Eigen::Matrix3d::Identity();
    inverse_sum += 1 / layer_k[i], sum += layer_k[i];
  }
  for (int r = 1; r <= 3; ++r) {
    EXPECT_NEAR(solve_darcy(series, 0, refined(r)).k_eff / (4 / inverse_sum), 1.0, 1e-10);
    EXPECT_NEAR(solve_darcy(parallel, 0, refined(r)).k_eff / (sum / 4), 1.0, 1e-10);
  }
  const CellAverages a = cell_averages(series, 0);
  EXPECT_NEAR(a.harmonic / (4 / inverse_sum), 1.0, 1e-14);
  EXPECT_NEAR(a.arithmetic / (sum / 4), 1.0, 1e-14);
  EXPECT_NEAR(a.geometric, std::pow(layer_k[0] * layer_k[1] * layer_k[2] * layer_k[3], 0.25), 1e-14 * a.geometric);
}

/// A finely layered medium of k1 and k2 in equal parts, its layers' normal n: k_par along the
/// layers, k_perp across them, K = k_par I + (k_perp - k_par) n nᵀ.
Eigen::Matrix3d layered_tensor(double k1, double k2, const Eigen::Vector3d& n) {
  const double k_par = 0.5 * (k1 + k2), k_perp = 2 / (1 / k1 + 1 / k2);
  return k_par * Eigen::Matrix3d::Identity() + (k_perp - k_par) * n.normalized() * n.normalized().transpose();
}

TEST(DarcyFem, RotatedLayeredTensorAlongItsLayersGivesTheirArithmeticMean) {
  // layers tilted by 30° about x (normal in the y-z plane): a linear pressure in x drives a flux
  // K e_x = k_par e_x with no component through the side walls, so k_eff = k_par exactly, with the
  // off-diagonal yz entries in every element matrix
  const double k1 = 1e-12, k2 = 9e-12, a = M_PI / 6;
  const CellField f = uniform_field({2, 2, 2}, mm4, layered_tensor(k1, k2, Eigen::Vector3d(0, std::cos(a), std::sin(a))));
  ASSERT_GT(std::abs(f.k[0](1, 2)), 1e-13);
  for (int r = 1; r <= 3; ++r) EXPECT_NEAR(solve_darcy(f, 0, refined(r)).k_eff / (0.5 * (k1 + k2)), 1.0, 1e-10);
}

TEST(DarcyFem, TensorCoupledToTheFlowAxisLiesBetweenItsTwoLimits) {
  // layers tilted by 30° about z: the flux along x drags a y component the side walls stop. A long
  // thin box (L >> W) tends to 1 / (K^-1)_xx, a short wide one to K_xx (Wiener's two bounds).
  const Eigen::Matrix3d k = layered_tensor(1e-12, 9e-12, Eigen::Vector3d(std::cos(M_PI / 6), std::sin(M_PI / 6), 0));
  const double upper = k(0, 0), lower = 1 / k.inverse()(0, 0);
  DarcyOptions o;
  o.refine = {8, 8, 1};
  const double k_long = solve_darcy(uniform_field({16, 1, 1}, mm4, k), 0, o).k_eff;
  const double k_wide = solve_darcy(uniform_field({1, 16, 1}, mm4, k), 0, o).k_eff;
  EXPECT_GT(k_long, lower);
  EXPECT_LT(k_wide, upper);
  EXPECT_LT(k_long, k_wide);
  EXPECT_NEAR(k_long / lower, 1.0, 0.05);
  EXPECT_NEAR(k_wide / upper, 1.0, 0.05);
}

CellField checkerboard(double k1, double k2) {
  CellField f = uniform_field({4, 4, 1}, mm4, Eigen::Matrix3d::Identity());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) f.k[f.index(i, j, 0)] = ((i + j) % 2 ? k2 : k1) * Eigen::Matrix3d::Identity();
  return f;
}

TEST(DarcyFem, CheckerboardConvergesToTheGeometricMean) {
  // Keller (1964) / Matheron: an even two-dimensional checkerboard has k_eff = √(k1 k2) exactly.
  // The corners of the squares are singular, so Q1 converges slowly, at an order of about 0.8.
  // `reference` is k_fem / √(k1 k2) - 1 of the same discrete problem (bilinear elements, 2-D, which
  // the one-element-thick Q1 field equals) from an independent numpy/scipy solve written from the
  // equations: tests/upscale/checkerboard_reference.py, printed by
  //   /usr/bin/python3 tests/upscale/checkerboard_reference.py
  // (ctest upscale.checkerboard_reference runs it against `shearperm upscale` at every level).
  // Measured k / k_reference - 1: +4.0e-12, -5.0e-13, -8.8e-13, -4.2e-12, -2.3e-11 (the direct solver
  // at 4, CG + incomplete Cholesky to a relative residual of 1e-10 beyond); bound 1e-10.
  const double k1 = 1e-12, k2 = 1e-11, exact = std::sqrt(k1 * k2);
  const CellField f = checkerboard(k1, k2);
  const int levels[5] = {4, 8, 16, 32, 64};
  const double reference[5] = {1.1729388606e-01, 6.6394367801e-02, 3.8099832234e-02, 2.2008352264e-02, 1.2758097044e-02};
  double error[5];
  for (int l = 0; l < 5; ++l) {
    DarcyOptions o;
    o.refine = {levels[l], levels[l], 1};
    const double k = solve_darcy(f, 0, o).k_eff;
    error[l] = k / exact - 1;
    std::printf("[ checkerboard ] %2d elements per cell edge: k / sqrt(k1 k2) - 1 = %+.10e, k / k_reference - 1 = %+.1e\n", levels[l], error[l],
                (1 + error[l]) / (1 + reference[l]) - 1);
    EXPECT_NEAR((1 + error[l]) / (1 + reference[l]), 1.0, 1e-10) << levels[l] << " elements per cell edge";
  }
  // The observed order log2(e_h / e_{h/2}) from the three finest refinements, 16 -> 32 -> 64
  // (measured 0.792 and 0.787; the reference script's 0.821, 0.801, 0.792, 0.787 from 4 to 64):
  // held to 0.79 ± 0.03. A first-order method would give 1, the smooth-solution Q1 rate 2.
  for (int l = 2; l < 4; ++l) {
    const double order = std::log2(error[l] / error[l + 1]);
    std::printf("[ checkerboard ] observed order %d -> %d: %.4f\n", levels[l], levels[l + 1], order);
    EXPECT_NEAR(order, 0.79, 0.03) << levels[l] << " -> " << levels[l + 1];
  }
  EXPECT_LT(std::abs(error[4]), 0.015);
  // Richardson (Aitken) extrapolation of the last three levels, the order estimated from them
  // (measured +2.5e-4, held within 1e-3)
  const double d1 = error[3] - error[2], d2 = error[4] - error[3];
  const double extrapolated = error[4] - d2 * d2 / (d2 - d1);
  std::printf("[ checkerboard ] Aitken extrapolation of 16, 32, 64: %+.3e\n", extrapolated);
  EXPECT_LT(std::abs(extrapolated), 1e-3);
}

CellField log_normal_field(std::array<int, 3> cells, unsigned seed) {
  CellField f = uniform_field(cells, mm4, Eigen::Matrix3d::Identity());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto& k : f.k) k = 2e-12 * std::exp(1.2 * normal(rng)) * Eigen::Matrix3d::Identity();
  return f;
}

TEST(DarcyFem, RandomFieldsConserveMassAndRespectTheWienerBounds) {
  struct Case {
    std::array<int, 3> cells, refine;
  };
  for (const Case& c : {Case{{3, 3, 1}, {16, 16, 1}}, Case{{4, 4, 4}, {6, 6, 6}}})
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const CellField f = log_normal_field(c.cells, seed);
      DarcyOptions o;
      o.refine = c.refine;
      for (int axis = 0; axis < 3; ++axis) {
        const DarcyResult r = solve_darcy(f, axis, o);
        EXPECT_LT(r.flux_mismatch, 1e-8) << "seed " << seed << " axis " << axis;
        // strictly inside, except along a one-cell-thick axis (cells in parallel: the arithmetic mean)
        const bool parallel = c.cells[axis] == 1;
        EXPECT_GT(r.k_eff, r.averages.harmonic);
        if (parallel)
          EXPECT_NEAR(r.k_eff / r.averages.arithmetic, 1.0, 1e-10);
        else
          EXPECT_LT(r.k_eff, r.averages.arithmetic);
        EXPECT_LE(r.residual, 1e-10);
      }
    }
}

TEST(DarcyFem, IterativeAndDirectSolversAgree) {
  const CellField f = log_normal_field({4, 4, 4}, 7);
  DarcyOptions direct = refined(4), iterative = refined(4);
  iterative.direct_below = 0;
  const DarcyResult a = solve_darcy(f, 1, direct), b = solve_darcy(f, 1, iterative);
  EXPECT_EQ(a.solver, "direct");
  EXPECT_EQ(b.solver, "cg-ichol");
  EXPECT_GT(b.iterations, 0);
  EXPECT_NEAR(a.k_eff / b.k_eff, 1.0, 1e-8);
}

TEST(DarcyFem, ClosedCellsBlockingEveryPathGiveZero) {
  CellField f = log_normal_field({3, 3, 1}, 2);
  for (int j = 0; j < 3; ++j) f.k[f.index(1, j, 0)].setZero();  // a closed wall across x
  const DarcyResult r = solve_darcy(f, 0, refined(2));
  EXPECT_FALSE(r.open_path);
  EXPECT_EQ(r.k_eff, 0.0);
  EXPECT_EQ(r.closed_cells, 3u);
  EXPECT_TRUE(solve_darcy(f, 1, refined(2)).open_path);  // along y the two other columns still pass
}

TEST(DarcyFem, AnOpenPocketNoFlowReachesIsRemovedAndChangesNothing) {
  // a 3 x 3 x 3 field, the centre cell open and its six face neighbours... closed cells touch at
  // edges and corners in Q1, so the pocket is sealed by closing the whole shell around it
  CellField pocket = uniform_field({5, 5, 5}, mm4, 1e-12 * Eigen::Matrix3d::Identity());
  for (int k = 1; k <= 3; ++k)
    for (int j = 1; j <= 3; ++j)
      for (int i = 1; i <= 3; ++i) pocket.k[pocket.index(i, j, k)].setZero();
  pocket.k[pocket.index(2, 2, 2)] = 5e-12 * Eigen::Matrix3d::Identity();
  CellField sealed = pocket;
  sealed.k[sealed.index(2, 2, 2)].setZero();
  const DarcyResult a = solve_darcy(pocket, 0, refined(2)), b = solve_darcy(sealed, 0, refined(2));
  EXPECT_GT(a.removed_nodes, 0u);
  EXPECT_EQ(b.removed_nodes, 0u);
  EXPECT_NEAR(a.k_eff / b.k_eff, 1.0, 1e-12);
}

TEST(DarcyFem, RefusesABadAxisOrRefinement) {
  const CellField f = uniform_field({1, 1, 1}, mm4, Eigen::Matrix3d::Identity());
  EXPECT_THROW(solve_darcy(f, 3), std::invalid_argument);
  DarcyOptions o;
  o.refine = {1, 0, 1};
  EXPECT_THROW(solve_darcy(f, 0, o), std::invalid_argument);
}

TEST(CellField, ValidateRefusesNegativeNonSymmetricIndefiniteAndWrongCounts) {
  CellField f = uniform_field({2, 1, 1}, mm4, Eigen::Matrix3d::Identity());
  EXPECT_NO_THROW(validate(f, "f.json"));
  f.k[1].setZero();
  EXPECT_NO_THROW(validate(f, "f.json"));  // a closed cell is allowed
  f.k[1] = -Eigen::Matrix3d::Identity();
  EXPECT_THROW(validate(f, "f.json"), InputError);
  f.k[1] = Eigen::Vector3d(1, 0, 1).asDiagonal();  // semi-definite
  EXPECT_THROW(validate(f, "f.json"), InputError);
  f.k[1] = Eigen::Matrix3d::Identity(), f.k[1](0, 1) = 2, f.k[1](1, 0) = 2;  // symmetric, indefinite
  EXPECT_THROW(validate(f, "f.json"), InputError);
  f.k[1](1, 0) = 0.5;
  EXPECT_THROW(validate(f, "f.json"), InputError);
  f.k[1] = Eigen::Matrix3d::Identity();
  f.k.pop_back();
  EXPECT_THROW(validate(f, "f.json"), InputError);
}

TEST(Anisotropy, IsTheNormalOverTheParallelPermeability) {
  EXPECT_DOUBLE_EQ(band_anisotropy(4e-12, 1e-12), 0.25);
  EXPECT_THROW(band_anisotropy(0.0, 1e-12), std::invalid_argument);
}

}  // namespace
}  // namespace shearperm::upscale

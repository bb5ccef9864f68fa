// The shipped shear scenes against the paper's own numbers (Sect. 2.1.2): their sieve curve has the
// paper's D10, D50 and Cu, and at the paper's porosity 0.337 its grains number 129,000 ± 1% in the
// paper's 50.6 x 118 x 12.7 mm box, both by the curve's mean grain volume and by a draw of the
// grains the scene would place.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dem/shear_scene.hpp"

using namespace shearperm;

namespace {

constexpr double kPaperGrains = 129000, kPaperPorosity = 0.337;
constexpr double kPaperBox = 50.6e-3 * 118e-3 * 12.7e-3;  // m³
const std::string kScenes = SHEARPERM_SCENES;

}  // namespace

TEST(Scenes, PaperSceneCurveHasThePapersQuantiles) {
  const dem::ShearScene sc = dem::load_shear_scene(kScenes + "/paper.toml", {});
  ASSERT_TRUE(sc.psd.is_curve());
  EXPECT_NEAR(sc.psd.quantile_by_volume(0.1), 0.754e-3, 1e-9);
  EXPECT_NEAR(sc.psd.quantile_by_volume(0.5), 1.00e-3, 1e-9);
  EXPECT_NEAR(sc.psd.quantile_by_volume(0.6) / sc.psd.quantile_by_volume(0.1), 1.4, 1e-4);
  EXPECT_NEAR(sc.size.prod(), kPaperBox, 1e-12);
  EXPECT_NEAR(sc.expected_solid_fraction, 1 - kPaperPorosity, 1e-12);
}

TEST(Scenes, PaperSceneHoldsThePapersGrainCountAtItsPorosity) {
  const dem::ShearScene sc = dem::load_shear_scene(kScenes + "/paper.toml", {});
  const double solid = (1 - kPaperPorosity) * kPaperBox;
  EXPECT_NEAR(solid / summarize(sc.psd).mean_grain_volume / kPaperGrains, 1, 0.01);
  std::mt19937_64 rng(sc.seed);
  const std::vector<double> drawn = sample_diameters(sc.psd, solid, rng);
  EXPECT_NEAR(drawn.size() / kPaperGrains, 1, 0.01);
}

TEST(Scenes, DefaultSceneTakesThePaperScenesGrains) {
  const dem::ShearScene paper = dem::load_shear_scene(kScenes + "/paper.toml", {});
  const dem::ShearScene demo = dem::load_shear_scene(kScenes + "/default.toml", {});
  ASSERT_TRUE(demo.psd.is_curve());
  const auto& a = paper.psd.curve().points();
  const auto& b = demo.psd.curve().points();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].d, b[i].d) << "point " << i;
    EXPECT_EQ(a[i].passing, b[i].passing) << "point " << i;
  }
  EXPECT_EQ(paper.expected_solid_fraction, demo.expected_solid_fraction);
}

TEST(Scenes, LogNormalScenesKeepTheFormerGrains) {
  for (const char* name : {"/paper_lognormal.toml", "/default_lognormal.toml"}) {
    const dem::ShearScene sc = dem::load_shear_scene(kScenes + name, {});
    ASSERT_FALSE(sc.psd.is_curve()) << name;
    EXPECT_NEAR(sc.psd.quantile_by_volume(0.1), 0.754e-3, 1e-12) << name;
    EXPECT_NEAR(sc.psd.d50(), 1.00e-3, 1e-12) << name;
  }
}

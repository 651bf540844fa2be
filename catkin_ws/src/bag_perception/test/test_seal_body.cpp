// seal_aware's body and outline rules measured from the cloud itself: the body floor from
// the cluster's own relief (flange level to top), whatever the dome height, and the
// outline margin from the sensor's pixel footprint at the cluster's depth.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "bag_perception/seal/grid.h"
#include "bag_perception/seal/noise.h"
#include "bag_perception/seal_aware.h"

namespace bp = bag_perception;

namespace {

// Camera at the origin looking along +z, the table the plane z = 0.8 (normal -z).
constexpr float kTableZ = 0.8f;
constexpr float kStep = 0.005f;

bp::PlaneModel tablePlane() {
  bp::PlaneModel plane;
  plane.normal = Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  plane.d = kTableZ;
  return plane;
}

// h(x, y) above the table on a kStep lattice over [-hx, hx] x [-hy, hy], plus Gaussian
// height noise sigma.
bp::Cloud::Ptr heightField(float hx, float hy, const std::function<float(float, float)>& h, float sigma = 0.0f) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, sigma > 0.0f ? sigma : 1.0f);
  bp::Cloud::Ptr cloud(new bp::Cloud);
  const int nx = static_cast<int>(std::lround(2.0f * hx / kStep)), ny = static_cast<int>(std::lround(2.0f * hy / kStep));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      const float x = -hx + i * kStep, y = -hy + j * kStep;
      cloud->push_back(bp::Point(x, y, kTableZ - h(x, y) - (sigma > 0.0f ? noise(rng) : 0.0f)));
    }
  return cloud;
}

// A 140 x 100 mm bag: a flat-topped body of 120 x 80 mm `dome` above a 10 mm flange that
// lies 5 mm above the table.
bp::Cloud::Ptr flatToppedBag(float dome) {
  return heightField(0.07f, 0.05f, [dome](float x, float y) {
    const bool body = std::abs(x) <= 0.06f + 1e-4f && std::abs(y) <= 0.04f + 1e-4f;
    return 0.005f + (body ? dome : 0.0f);
  });
}

bp::seal::PlaneGrid gridOf(const bp::Cloud::Ptr& cloud, const bp::SealAwareConfig& config = bp::SealAwareConfig()) {
  return bp::seal::buildGrid(*cloud, tablePlane(), Eigen::Vector3f::Zero(), config);
}

// The body distance of the grid cell holding point p.
float bodyDistanceAt(const bp::seal::PlaneGrid& g, const bp::Point& p) {
  int c = -1;
  EXPECT_TRUE(g.cell(p.getVector3fMap(), &c));
  return c < 0 ? -1.0f : g.body_distance[c];
}

// Checks that the body is exactly the 120 x 80 mm top: every top point's body distance is
// its distance to the top's edge (within half a cell: the distances run to the centre of
// the outermost inside cell), and every flange point is outside the body.
void expectBodyIsTheTop(const bp::Cloud::Ptr& cloud, const bp::seal::PlaneGrid& g) {
  int top = 0, flange = 0;
  for (const auto& p : cloud->points) {
    const float to_top_edge = std::min(0.06f - std::abs(p.x), 0.04f - std::abs(p.y));
    if (to_top_edge >= -1e-4f) {
      ++top;
      EXPECT_NEAR(bodyDistanceAt(g, p), to_top_edge, 0.5f * kStep + 1e-4f) << p.x << "," << p.y;
    } else {
      ++flange;
      EXPECT_EQ(bodyDistanceAt(g, p), 0.0f) << p.x << "," << p.y;
    }
  }
  EXPECT_EQ(top, 25 * 17);
  EXPECT_GT(flange, 0);
}

}  // namespace

TEST(SealAwareBody, AFlangeTenMillimetresBelowAFlatTopIsExcluded) {
  // The old fixed 20 mm drop below the top took this flange for body. Midway (5 mm below
  // the top) lies within the 6.7 mm 3 sigma_z of the D435 at 0.79 m, so the floor is
  // that far below the top: still 3.3 mm above the flange.
  const auto bag = flatToppedBag(0.010f);
  const bp::SealAwareConfig config;
  const bp::seal::PlaneGrid g = gridOf(bag, config);
  EXPECT_NEAR(g.top - g.flange_level, 0.010f, 1e-4f);
  EXPECT_NEAR(bp::seal::noiseBand(config, g.depth), 3.0 * 3.6e-3 * 0.79 * 0.79, 2e-4);
  EXPECT_NEAR(g.top - g.body_floor, bp::seal::noiseBand(config, g.depth), 1e-5f);
  expectBodyIsTheTop(bag, g);
}

TEST(SealAwareBody, AFlatTopped15mmDomeKeepsItsWholeBody) {
  const auto bag = flatToppedBag(0.015f);
  const bp::seal::PlaneGrid g = gridOf(bag);
  EXPECT_NEAR(g.top - g.body_floor, 0.0075f, 1e-4f);
  expectBodyIsTheTop(bag, g);
}

TEST(SealAwareBody, ATallBodyKeepsItsUpperHalfWhateverItsHeight) {
  // A 50 mm body: flat for |x| <= 20 mm, its sides sloping to the flange at |x| = 65 mm,
  // the flange out to |x| = 90 mm. The floor is half the relief, 25 mm, reached at
  // |x| = 42.5 mm: the body's outermost cells are those at |x| = 40 mm. A fixed 20 mm
  // drop below the top ended it at the cells of |x| = 35 mm.
  const auto bag = heightField(0.09f, 0.05f, [](float x, float) {
    return 0.05f * std::clamp((0.065f - std::abs(x)) / 0.045f, 0.0f, 1.0f);
  });
  const bp::seal::PlaneGrid g = gridOf(bag);
  EXPECT_NEAR(g.top - g.flange_level, 0.05f, 1e-4f);
  EXPECT_NEAR(g.top - g.body_floor, 0.025f, 1e-4f);
  for (const auto& p : bag->points) {
    if (std::abs(p.y) > 0.02f) continue;  // away from the ends: the body edge is the floor line
    if (std::abs(p.x) < 0.0375f) EXPECT_GT(bodyDistanceAt(g, p), 0.0f) << p.x;
    if (std::abs(p.x) > 0.0375f) EXPECT_EQ(bodyDistanceAt(g, p), 0.0f) << p.x;
  }
}

TEST(SealAwareBody, ANoiseOnlyReliefLeavesTheWholeFaceBody) {
  // A flat face with 0.6 mm of height noise (a voxel-averaged D435 face at 0.77 m): its
  // 5th to 95th percentile relief is noise. Half of it would cut the face into speckle;
  // the floor stays 3 sigma_z (6.4 mm at 0.77 m) below the top, so every cell is body.
  const auto face = heightField(0.07f, 0.05f, [](float, float) { return 0.03f; }, 0.0006f);
  const bp::SealAwareConfig config;
  const bp::seal::PlaneGrid g = gridOf(face, config);
  EXPECT_LT(g.top - g.flange_level, 0.003f);
  EXPECT_NEAR(g.top - g.body_floor, bp::seal::noiseBand(config, g.depth), 1e-5f);
  for (const auto& p : face->points) {
    const float to_edge = std::min(0.07f - std::abs(p.x), 0.05f - std::abs(p.y));
    EXPECT_NEAR(bodyDistanceAt(g, p), to_edge, 0.5f * kStep + 0.002f) << p.x << "," << p.y;
  }
}

TEST(SealAwareOutline, TheMarginIsThePixelFootprintBeyondHalfACell) {
  bp::SealAwareConfig c;  // 2 px, f = 447 px, 5 mm cells
  EXPECT_DOUBLE_EQ(bp::seal::outlineMargin(c, 0.55), 0.0);  // 2.46 mm < 2.5 mm
  EXPECT_NEAR(bp::seal::outlineMargin(c, 1.5), 2.0 * 1.5 / 447.0 - 0.0025, 1e-9);
  EXPECT_DOUBLE_EQ(bp::seal::outlineMargin(c, std::nan("")), 0.0);
  c.edge_pixels = 0.0;
  EXPECT_DOUBLE_EQ(bp::seal::outlineMargin(c, 1.5), 0.0);
}

TEST(SealAwareOutline, APatchThatFitsTheCupNearTheCameraIsAnEdgeFarFromIt) {
  // A flat 60 mm square: its centre cell lies 30 mm from the outline (to the centre of
  // the outermost cell). At 0.6 m the footprint is the 25 mm radius and 0.2 mm and fits;
  // at 1.8 m one pixel is 4 mm, the margin 5.6 mm, and the same patch is an edge.
  auto square = [](float z) {
    bp::Cloud::Ptr cloud(new bp::Cloud);
    for (int i = 0; i <= 12; ++i)
      for (int j = 0; j <= 12; ++j) cloud->push_back(bp::Point(-0.03f + i * kStep, -0.03f + j * kStep, z));
    return cloud;
  };
  bp::ScoringConfig scoring;
  scoring.max_candidates = 1000;
  bp::SealAwareConfig config;
  config.candidate_stride = 1;
  for (const float z : {0.6f, 1.8f}) {
    bp::PlaneModel table = tablePlane();
    table.d = z + 0.03f;
    const bp::SealAwareResult r = bp::sealAwareGrasps(square(z), table, bp::NormalConfig(), scoring, config);
    ASSERT_FALSE(r.terms.empty());
    const bp::SealAwareTerms& best = r.terms.front();
    EXPECT_NEAR(best.boundary_distance, 0.030f, 1e-4f);
    if (z < 1.0f) {
      EXPECT_TRUE(best.valid) << best.reasons;
    } else {
      EXPECT_FALSE(best.valid);
      EXPECT_EQ(best.reasons.rfind("rejected: edge", 0), 0u) << best.reasons;
    }
  }
}


// seal_aware against a real sensor: what it publishes when nothing is predicted to seal,
// the depth-noise model that widens the seal limits with depth, coverage counted in cells
// sized to the cloud's sampling, and the bag priors that apply to bags only.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bag_perception/grasp.h"
#include "bag_perception/seal_aware_strategy.h"
#include "bag_perception/seal/noise.h"
#include "bag_perception/seal_aware.h"

namespace bp = bag_perception;

namespace {

// Camera at the origin looking along +z; a table at depth table_z (normal toward the camera).
bp::PlaneModel tableAt(float table_z) {
  bp::PlaneModel plane;
  plane.normal = Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  plane.d = table_z;
  return plane;
}

// A flat face at depth z, facing the camera: a `step` lattice over [-half, half]^2 with
// Gaussian depth noise sigma per point.
bp::Cloud::Ptr flatFace(float z, float half, float step, float sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, sigma);
  bp::Cloud::Ptr cloud(new bp::Cloud);
  const int n = static_cast<int>(std::lround(2.0f * half / step));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) cloud->push_back(bp::Point(-half + i * step, -half + j * step, z + noise(rng)));
  return cloud;
}

// The plane z = depth within 34 mm of the axis sampled as a voxel grid samples a far
// surface: one point at a random place in each cell of a `step` lattice; with half_only,
// only where y > 0 (a rim over an edge).
bp::Cloud::Ptr sparseDisc(float depth, float step, bool half_only, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, step);
  bp::Cloud::Ptr cloud(new bp::Cloud);
  for (float x0 = -0.034f; x0 < 0.034f; x0 += step) {
    for (float y0 = -0.034f; y0 < 0.034f; y0 += step) {
      const float x = x0 + u(rng), y = y0 + u(rng);
      if (x * x + y * y > 0.034f * 0.034f || (half_only && y < 0.0f)) continue;
      cloud->push_back(bp::Point(x, y, depth));
    }
  }
  return cloud;
}

bp::SealAwareResult runAt(const bp::Cloud::Ptr& cloud, float table_z, const bp::SealAwareConfig& config) {
  bp::ScoringConfig scoring;
  scoring.max_candidates = 100000;  // every candidate, to check each one
  return bp::sealAwareGrasps(cloud, tableAt(table_z), bp::NormalConfig(), scoring, config);
}

}  // namespace

TEST(SealAwarePublish, NoPoseWhereNoCandidateIsPredictedToSeal) {
  // 40 x 40 mm: no footprint fits. The Grasp nodelet and grasp_cli publish nothing for it
  // unless publish_best_invalid; a strategy that predicts no seal always has its best.
  const auto small = flatFace(0.77f, 0.02f, 0.005f, 0.0f, 1);
  bp::GraspConfig config;
  config.strategy = "seal_aware";
  const bp::GraspStrategy& seal_aware = bp::strategyNamed("seal_aware");
  const bp::GraspResult none = bp::computeCloudGrasps(small, tableAt(0.8f), config);
  ASSERT_FALSE(none.candidates.empty());
  ASSERT_FALSE(none.extrasAs<bp::SealAwareExtras>()->terms.front().valid);
  EXPECT_TRUE(seal_aware.predictsSeal());
  EXPECT_EQ(bp::graspToPublish(none, seal_aware, false), nullptr);
  EXPECT_EQ(bp::graspToPublish(none, seal_aware, true), &none.candidates.front());
  const std::string why = bp::noSealablePatchSummary(none, seal_aware);
  EXPECT_EQ(why.rfind("no_sealable_patch: none of ", 0), 0u) << why;
  EXPECT_NE(why.find("rejected: edge"), std::string::npos) << why;
  for (const std::string s : {"normal_error", "z_error", "ascc"}) {
    EXPECT_FALSE(bp::strategyNamed(s).predictsSeal());
    EXPECT_EQ(bp::graspToPublish(none, bp::strategyNamed(s), false), &none.candidates.front());
  }
  // 200 x 200 mm: the best is valid and is published.
  const bp::GraspResult some = bp::computeCloudGrasps(flatFace(0.77f, 0.1f, 0.005f, 0.0f, 1), tableAt(0.8f), config);
  const auto* seal = some.extrasAs<bp::SealAwareExtras>();
  ASSERT_TRUE(seal->terms.front().valid) << seal->terms.front().reasons;
  EXPECT_EQ(bp::graspToPublish(some, seal_aware, false), &some.candidates.front());
  EXPECT_EQ(bp::graspToPublish(bp::GraspResult(), bp::strategyNamed("normal_error"), false), nullptr);
}

TEST(SealAwareNoise, LimitsWidenWithTheSensorNoiseAtDepth) {
  // Facing the camera, a rim bin of area A = 2 band 2 pi R / bins at depth z averages
  // A f^2 / z^2 pixels of sigma_z = c z^2: its mean's noise is c z^3 / (f sqrt(A)).
  const bp::SealAwareConfig c;
  const Eigen::Vector3f axis(0.0f, 0.0f, -1.0f), eye = Eigen::Vector3f::Zero();
  const double area = 2.0 * c.rim_band * 2.0 * M_PI * c.cup_radius / c.rim_bins;
  for (float z : {0.6f, 1.6f}) {
    const bp::seal::SealTolerances t = bp::seal::sealTolerances(c, Eigen::Vector3f(0, 0, z), axis, eye, 16);
    const double expected = c.depth_noise * std::pow(z, 3) / (c.focal_px * std::sqrt(area));
    EXPECT_NEAR(t.bin_noise, expected, 1e-3 * expected) << z;
    EXPECT_NEAR(t.rim_deviation, std::sqrt(std::pow(c.max_rim_deviation, 2) + 9.0 * expected * expected), 1e-6);
    EXPECT_GT(t.interior_rise, c.max_interior_rise);
    EXPECT_GT(t.perimeter_stretch, c.max_perimeter_stretch);
  }
  // bag_sim's working depth (~0.6 m): within 10 % of the frozen limit; the milk carton's
  // 1.6 m: several times it.
  EXPECT_LT(bp::seal::sealTolerances(c, Eigen::Vector3f(0, 0, 0.6f), axis, eye, 16).rim_deviation, 1.1 * c.max_rim_deviation);
  EXPECT_GT(bp::seal::sealTolerances(c, Eigen::Vector3f(0, 0, 1.6f), axis, eye, 16).rim_deviation, 3.0 * c.max_rim_deviation);
  bp::SealAwareConfig off = c;
  off.depth_noise = 0.0;
  const bp::seal::SealTolerances t = bp::seal::sealTolerances(off, Eigen::Vector3f(0, 0, 1.6f), axis, eye, 16);
  EXPECT_FLOAT_EQ(t.rim_deviation, static_cast<float>(c.max_rim_deviation));
  EXPECT_FLOAT_EQ(t.interior_rise, static_cast<float>(c.max_interior_rise));
  EXPECT_NEAR(t.perimeter_stretch, c.max_perimeter_stretch, 1e-6);
}

TEST(SealAwareNoise, ANoisyFlatFaceFarAwayIsNotARejectedRim) {
  // A flat 120 x 120 mm face at 1.6 m, each 5 mm voxel 2.5 mm off in depth (a Kinect-class
  // sensor there: ~4 mm per pixel, ~3 pixels per voxel): with the noise model it has valid
  // candidates; with the fixed 2 mm limit (depth_noise 0) noise alone breaks the rim.
  const auto face = flatFace(1.6f, 0.06f, 0.005f, 0.0025f, 7);
  bp::SealAwareConfig config;
  const bp::SealAwareResult r = runAt(face, 1.7f, config);
  ASSERT_TRUE(r.terms.front().valid) << r.terms.front().reasons;
  EXPECT_GT(r.terms.front().rim_noise, 0.0f);
  config.depth_noise = 0.0;
  const bp::SealAwareResult fixed = runAt(face, 1.7f, config);
  EXPECT_FALSE(fixed.terms.front().valid);
  EXPECT_NE(fixed.terms.front().reasons.find("rim_planarity"), std::string::npos) << fixed.terms.front().reasons;
}

TEST(SealAwareCoverage, ASparselySampledFaceIsCoveredAndARimOverAnEdgeIsNot) {
  // One point per 40 mm^2 (the milk carton face at 1.6 m after the 5 mm voxel grid): about
  // 1.3 points per 15 deg rim bin, a quarter of the 24 bins empty on a flat face. Counted
  // in sectors of ~3 points the face is covered; a rim half off the surface is not.
  const bp::SealAwareConfig config;
  const Eigen::Vector3f centre(0.0f, 0.0f, 1.6f), axis(0.0f, 0.0f, -1.0f);
  int covered = 0, holes_ok = 0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    for (bool half : {false, true}) {
      const auto disc = sparseDisc(1.6f, std::sqrt(40e-6f), half, seed);
      std::vector<int> all(disc->size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
      const bp::RimProjection rim = bp::projectRim(*disc, all, centre, axis, config);
      if (half) {
        EXPECT_LE(rim.coverage, 0.6f) << "seed " << seed;
        EXPECT_GE(rim.hole_fraction, 0.4f) << "seed " << seed;
      } else {
        covered += rim.coverage >= config.min_rim_coverage;
        holes_ok += rim.hole_fraction <= config.max_hole_fraction;
      }
    }
  }
  // Counted in the 24 bins, 80 % of these faces fall short of 90 % coverage.
  EXPECT_GE(covered, 19);
  EXPECT_GE(holes_ok, 19);
}

TEST(SealAwareBagPriors, TheFlangePriorAppliesOnlyToABag) {
  // A 50 mm box with a 10 mm ledge beside it (200 x 120 and 80 x 120 mm tops): the ledge
  // lies 40 mm below the top, more than body_drop. Taken for a bag, the ledge is a seam
  // flange (port_or_seam); not taken for one (the default without a detector box), the rim
  // checks alone judge it, and every reason says that no port check was made.
  bp::Cloud::Ptr box(new bp::Cloud);
  for (int i = 0; i <= 56; ++i)
    for (int j = 0; j <= 24; ++j) {
      const float x = -0.1f + 0.005f * i, y = -0.06f + 0.005f * j;
      box->push_back(bp::Point(x, y, 0.8f - (x <= 0.1f ? 0.05f : 0.01f)));
    }
  bp::SealAwareConfig bag;
  bag.bag_priors = 1;
  const bp::SealAwareResult as_bag = runAt(box, 0.8f, bag);
  const bp::SealAwareResult as_object = runAt(box, 0.8f, bp::SealAwareConfig());
  EXPECT_TRUE(as_bag.bag_priors);
  EXPECT_FALSE(as_object.bag_priors);
  int port_rejections = 0;
  for (const auto& t : as_bag.terms) port_rejections += t.reasons.find("port_or_seam") != std::string::npos;
  for (const auto& t : as_object.terms) {
    EXPECT_EQ(t.reasons.find("port_or_seam:"), std::string::npos) << t.reasons;
    EXPECT_NE(t.reasons.find("not taken for a bag"), std::string::npos) << t.reasons;
  }
  EXPECT_GT(port_rejections, 0);
  EXPECT_TRUE(as_object.terms.front().valid) << as_object.terms.front().reasons;
  // On the ledge, a footprint away from the step: valid only when not taken for a bag.
  auto validOnLowTop = [](const bp::SealAwareResult& r) {
    int n = 0;
    for (std::size_t k = 0; k < r.candidates.size(); ++k) n += r.terms[k].valid && r.candidates[k].position.x() > 0.12f;
    return n;
  };
  EXPECT_EQ(validOnLowTop(as_bag), 0);
  EXPECT_GT(validOnLowTop(as_object), 0);
}

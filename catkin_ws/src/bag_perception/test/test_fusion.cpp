// Depth fusion: per-pixel median / mean over organized frames, with known answers.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "bag_perception/fusion.h"
#include "bag_perception/parameters.h"

namespace bp = bag_perception;

namespace {

// A fronto-parallel plane at depth z through a 40x30 pinhole (f = 50 px), ray noise sigma.
bp::Cloud::Ptr planeFrame(float z, float sigma, unsigned seed) {
  bp::Cloud::Ptr c(new bp::Cloud(40, 30));
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, sigma);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      const float d = z + noise(rng);
      c->at(u, v) = bp::Point((u - 20) / 50.0f * d, (v - 15) / 50.0f * d, d);
    }
  return c;
}

float rmsDepthError(const bp::Cloud& c, float z) {
  double s = 0;
  for (const auto& p : c.points) s += (p.z - z) * (p.z - z);
  return static_cast<float>(std::sqrt(s / c.size()));
}

}  // namespace

TEST(Fusion, MedianAndMeanReduceNoiseAndKeepTheRays) {
  std::vector<bp::Cloud::ConstPtr> frames;
  for (unsigned k = 0; k < 9; ++k) frames.push_back(planeFrame(1.0f, 0.01f, k + 1));
  const float single = rmsDepthError(*frames[0], 1.0f);
  bp::FusionConfig config;
  config.frames = 9;
  const bp::Cloud::Ptr median = bp::fuseFrames(frames, config);
  config.method = bp::FusionMethod::kMean;
  const bp::Cloud::Ptr mean = bp::fuseFrames(frames, config);
  // Mean of 9: sigma / 3; median: sigma * sqrt(pi / 2) / 3 (asymptotically).
  EXPECT_NEAR(rmsDepthError(*mean, 1.0f) / single, 1.0f / 3.0f, 0.05f);
  EXPECT_NEAR(rmsDepthError(*median, 1.0f) / single, std::sqrt(M_PI / 2.0) / 3.0, 0.07f);
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 40; ++u) {
      const bp::Point& p = median->at(u, v);
      EXPECT_NEAR(p.x / p.z, (u - 20) / 50.0f, 1e-5f);
      EXPECT_NEAR(p.y / p.z, (v - 15) / 50.0f, 1e-5f);
    }
  EXPECT_TRUE(median->isOrganized());
}

TEST(Fusion, MedianIgnoresAFlyingPixelAndCountsValidSamples) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<bp::Cloud::ConstPtr> frames;
  for (unsigned k = 0; k < 5; ++k) {
    bp::Cloud::Ptr f = planeFrame(1.0f, 0.0f, 1);
    if (k == 2) f->at(5, 5).getVector3fMap() *= 1.5f;              // a flying pixel
    if (k < 3) f->at(7, 7).x = f->at(7, 7).y = f->at(7, 7).z = nan;  // valid in 2 of 5
    frames.push_back(f);
  }
  bp::FusionConfig config;
  config.frames = 5;
  bp::Cloud::Ptr fused = bp::fuseFrames(frames, config);
  EXPECT_FLOAT_EQ(fused->at(5, 5).z, 1.0f);
  EXPECT_TRUE(std::isnan(fused->at(7, 7).z));  // majority (3) needed by default
  config.min_valid = 2;
  fused = bp::fuseFrames(frames, config);
  EXPECT_FLOAT_EQ(fused->at(7, 7).z, 1.0f);
  // Even counts: the mean of the two middle depths.
  std::vector<bp::Cloud::ConstPtr> four;
  for (float z : {1.0f, 4.0f, 2.0f, 3.0f}) four.push_back(planeFrame(z, 0.0f, 1));
  config = bp::FusionConfig();
  config.frames = 4;
  EXPECT_FLOAT_EQ(bp::fuseFrames(four, config)->at(3, 3).z, 2.5f);
}

TEST(Fusion, WindowSlidesAndBadInputIsRefused) {
  bp::FusionConfig config;
  config.frames = 2;
  config.min_valid = 1;
  bp::TemporalFusion window(config);
  EXPECT_FLOAT_EQ(window.push(planeFrame(1.0f, 0.0f, 1))->at(0, 0).z, 1.0f);
  EXPECT_FLOAT_EQ(window.push(planeFrame(2.0f, 0.0f, 1))->at(0, 0).z, 1.5f);
  EXPECT_FLOAT_EQ(window.push(planeFrame(4.0f, 0.0f, 1))->at(0, 0).z, 3.0f);  // 1.0 left the window
  EXPECT_EQ(window.size(), 2u);
  bp::Cloud::Ptr other(new bp::Cloud(20, 10));
  for (auto& p : other->points) p = bp::Point(0.0f, 0.0f, 5.0f);
  EXPECT_FLOAT_EQ(window.push(other)->at(0, 0).z, 5.0f);  // size change restarts
  EXPECT_EQ(window.size(), 1u);
  try {
    bp::fuseFrames({planeFrame(1.0f, 0.0f, 1), other}, config);
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kNotOrganized);
  }
  bp::PipelineConfig pc;
  EXPECT_EQ(bp::setParameter(&pc, "fusion_frames", 0), "");
  EXPECT_EQ(bp::validate(pc.fusion).rfind("fusion_frames", 0), 0u);
  bp::FusionMethod m;
  EXPECT_TRUE(bp::parseFusionMethod("mean", &m));
  EXPECT_EQ(m, bp::FusionMethod::kMean);
  EXPECT_FALSE(bp::parseFusionMethod("max", &m));
}

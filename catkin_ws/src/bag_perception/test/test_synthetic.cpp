// Core pipeline on ray-cast scenes with exact geometry: table + box (flat top found,
// normals within 2 deg), a tilted table, a sphere patch (curvature vs theory), bad input.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "bag_perception/grasp.h"
#include "bag_perception/point_scoring.h"
#include "bag_perception/preprocess.h"
#include "synthetic_scenes.h"

namespace bp = bag_perception;
namespace bt = bag_perception::testing;

namespace {

double angleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * 180.0 / M_PI;
}

// Distance from p (on the top face) to the face's nearest edge, in the face plane.
float distanceToTopEdge(const bt::Box& box, const Eigen::Vector3f& p) {
  const Eigen::Vector3f local = box.rotation.transpose() * (p - box.centre);
  return std::min(box.half_extents.x() - std::abs(local.x()), box.half_extents.y() - std::abs(local.y()));
}

float heightAboveTop(const bt::Box& box, const Eigen::Vector3f& p) {
  return (box.rotation.transpose() * (p - box.centre)).z() - box.half_extents.z();
}

struct PipelineRun {
  bp::PreprocessResult pre;
  bp::GraspResult grasp;
};

PipelineRun runPipeline(const bt::Scene& scene, const std::string& strategy) {
  bp::PreprocessConfig pre_config;
  bp::GraspConfig grasp_config;
  grasp_config.strategy = strategy;
  PipelineRun run;
  run.pre = bp::preprocess(*bt::render(scene), pre_config);
  run.grasp = bp::computeCloudGrasps(run.pre.bag_cloud, run.pre.table, grasp_config);
  return run;
}

bt::Scene flatScene() {
  bt::Scene scene;
  scene.boxes.push_back(bt::boxOnTable(scene, {0.02f, -0.03f}, {0.20f, 0.12f, 0.05f}, 0.3f));
  return scene;
}

bt::Scene tiltedScene(float tilt_deg) {
  bt::Scene scene;
  scene.table_normal = bt::tiltedNormal(tilt_deg * M_PI / 180.0);
  scene.boxes.push_back(bt::boxOnTable(scene, {0.0f, 0.01f}, {0.18f, 0.14f, 0.04f}, -0.4f));
  return scene;
}

}  // namespace

TEST(SyntheticPlaneAndBox, TableFoundAndRemoved) {
  const bt::Scene scene = flatScene();
  const PipelineRun run = runPipeline(scene, "normal_error");
  EXPECT_LT(angleDeg(run.pre.table.normal, scene.table_normal), 0.1);
  EXPECT_NEAR(run.pre.table.signedDistance(scene.table_point), 0.0f, 1e-3f);
  const bp::PreprocessConfig config;
  for (const auto& p : run.pre.bag_cloud->points) {
    EXPECT_GT(run.pre.table.signedDistance(p.getVector3fMap()), config.plane_distance_threshold);
  }
}

TEST(SyntheticPlaneAndBox, BagCloudIsTheBoxTop) {
  const bt::Scene scene = flatScene();
  const PipelineRun run = runPipeline(scene, "normal_error");
  ASSERT_GT(run.pre.bag_cloud->size(), 100u);
  for (const auto& p : run.pre.bag_cloud->points) {
    // Voxel centroids of the top face lie on it.
    EXPECT_NEAR(heightAboveTop(scene.boxes[0], p.getVector3fMap()), 0.0f, 1e-3f);
  }
}

TEST(SyntheticPlaneAndBox, NormalsWithinTwoDegrees) {
  const bt::Scene scene = flatScene();
  bp::PreprocessConfig pre_config;
  const bp::PreprocessResult pre = bp::preprocess(*bt::render(scene), pre_config);
  const bp::NormalConfig normal_config;
  const bp::SurfaceFeatures features = bp::computeSurfaceFeatures(pre.bag_cloud, normal_config);
  int checked = 0;
  for (std::size_t i = 0; i < pre.bag_cloud->size(); ++i) {
    const Eigen::Vector3f p = pre.bag_cloud->points[i].getVector3fMap();
    if (distanceToTopEdge(scene.boxes[0], p) < normal_config.normal_radius) continue;
    EXPECT_LT(angleDeg(features.normals->points[i].getNormalVector3fMap(), scene.table_normal), 2.0);
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(SyntheticPlaneAndBox, EveryStrategyPicksTheFlatTop) {
  const bt::Scene scene = flatScene();
  for (const std::string s : {"normal_error", "z_error", "ascc"}) {
    const PipelineRun run = runPipeline(scene, s);
    ASSERT_FALSE(run.grasp.candidates.empty());
    const bp::GraspCandidate& best = run.grasp.candidates.front();
    EXPECT_NEAR(heightAboveTop(scene.boxes[0], best.position), 0.0f, 1e-3f) << s;
    EXPECT_GT(distanceToTopEdge(scene.boxes[0], best.position), 0.0f) << s;
    EXPECT_LT(angleDeg(best.normal, scene.table_normal), 2.0) << s;
    EXPECT_GT(best.neighbours, bp::ScoringConfig().min_neighbours);
    // A flat face scores (near) zero error on every strategy.
    EXPECT_LT(best.score, s == "ascc" ? 1e-3f : 0.02f) << s;
    for (std::size_t i = 1; i < run.grasp.candidates.size(); ++i) {
      EXPECT_LE(run.grasp.candidates[i - 1].score, run.grasp.candidates[i].score);
    }
  }
}

TEST(SyntheticTiltedPlane, ZErrorUsesTheTableNormal) {
  const bt::Scene scene = tiltedScene(25.0f);
  const PipelineRun run = runPipeline(scene, "z_error");
  EXPECT_LT(angleDeg(run.pre.table.normal, scene.table_normal), 0.1);
  const bp::GraspCandidate& best = run.grasp.candidates.front();
  EXPECT_NEAR(heightAboveTop(scene.boxes[0], best.position), 0.0f, 1.5e-3f);
  EXPECT_LT(angleDeg(best.normal, scene.table_normal), 2.0);
  EXPECT_LT(best.score, 0.03f);  // rad: the top is parallel to the table
}

TEST(SyntheticTiltedPlane, ZErrorScoresATiltedFaceByItsTilt) {
  // A box whose top is tilted 20 deg from the table: on the face's interior, eq. 9's
  // error (vs the table normal) is 20 deg while eq. 7's (vs the local normal) is ~0.
  bt::Scene scene;
  bt::Box box = bt::boxOnTable(scene, {0.0f, 0.0f}, {0.20f, 0.20f, 0.04f}, 0.0f);
  box.rotation = Eigen::AngleAxisf(20.0f * M_PI / 180.0f, Eigen::Vector3f::UnitX()).toRotationMatrix() * box.rotation;
  box.centre.z() = 0.74f;
  scene.boxes = {box};
  bp::PreprocessConfig pre_config;
  pre_config.keep_nearest_fraction = 1.0;
  const bp::PreprocessResult pre = bp::preprocess(*bt::render(scene), pre_config);
  const bp::NormalConfig normal_config;
  const bp::SurfaceFeatures features = bp::computeSurfaceFeatures(pre.bag_cloud, normal_config);
  const bp::ScoringConfig scoring;
  const bp::PointScores ze = bp::scorePoints(features, "z_error", pre.table.normal, scoring.query_radius);
  const bp::PointScores ne = bp::scorePoints(features, "normal_error", pre.table.normal, scoring.query_radius);
  int interior = 0;
  for (std::size_t i = 0; i < pre.bag_cloud->size(); ++i) {
    const Eigen::Vector3f p = pre.bag_cloud->points[i].getVector3fMap();
    if (std::abs(heightAboveTop(box, p)) > 1e-3f ||
        distanceToTopEdge(box, p) < scoring.query_radius + normal_config.normal_radius) continue;
    EXPECT_NEAR(ze.score[i] * 180.0 / M_PI, 20.0, 0.5);
    EXPECT_LT(ne.score[i] * 180.0 / M_PI, 0.5);
    ++interior;
  }
  EXPECT_GT(interior, 50);
}

TEST(SpherePatch, CurvatureMatchesTheory) {
  // Uniform (Fibonacci) samples of a sphere; the PCA of a radius-r neighbourhood is a
  // spherical cap of half-angle a = 2 asin(r / 2R). With cos(theta) ~ U[cos a, 1]:
  // lambda_n = R^2 (1-cos a)^2 / 12, lambda_t = R^2 (1 - (1 + c + c^2)/3) / 2 each.
  const float R = 0.1f;
  const int n = 400000;
  bp::Cloud::Ptr sphere(new bp::Cloud);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rad = std::sqrt(1.0 - z * z);
    sphere->push_back(bp::Point(R * rad * std::cos(golden * i), R * rad * std::sin(golden * i), R * z + 0.5f));
  }
  for (double r : {0.01, 0.02, 0.03}) {
    const double a = 2.0 * std::asin(r / (2.0 * R));
    const double c = std::cos(a);
    const double lambda_n = (1.0 - c) * (1.0 - c) / 12.0;
    const double lambda_t = (1.0 - (1.0 + c + c * c) / 3.0) / 2.0;
    const double expected = lambda_n / (lambda_n + 2.0 * lambda_t);
    // Query at the pole nearest the viewpoint (origin), i.e. z = 0.4.
    std::vector<int> idx;
    const Eigen::Vector3f pole(0.0f, 0.0f, 0.5f - R);
    for (int i = 0; i < n; ++i) {
      if ((sphere->points[i].getVector3fMap() - pole).norm() <= r) idx.push_back(i);
    }
    Eigen::Vector3f normal;
    float curvature = 0.0f;
    ASSERT_TRUE(bp::fitPlanePca(*sphere, idx, &normal, &curvature));
    EXPECT_NEAR(curvature, expected, 0.05 * expected) << "r = " << r;
    EXPECT_LT(angleDeg(bp::orientToward(normal, pole, Eigen::Vector3f::Zero()), {0, 0, -1}), 0.5);
  }
}

TEST(BadInput, EmptyCloud) {
  try {
    bp::preprocess(bp::Cloud(), bp::PreprocessConfig());
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kEmptyInput);
  }
}

TEST(BadInput, AllNaN) {
  bp::Cloud cloud(64, 48);
  for (auto& p : cloud.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  try {
    bp::preprocess(cloud, bp::PreprocessConfig());
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kNoValidPoints);
  }
}

TEST(BadInput, NoPlaneInAVolumeOfPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  bp::Cloud cloud;
  for (int i = 0; i < 20000; ++i) cloud.push_back(bp::Point(u(rng), u(rng), 1.0f + u(rng)));
  try {
    bp::preprocess(cloud, bp::PreprocessConfig());
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kNoPlane) << e.what();
  }
}

TEST(BadInput, NothingOnTheTable) {
  bt::Scene scene;  // table only
  try {
    bp::preprocess(*bt::render(scene), bp::PreprocessConfig());
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kNoCluster) << e.what();
  }
}

TEST(BadInput, BadConfigIsRejected) {
  bp::PreprocessConfig config;
  config.voxel_leaf_size = 0.0;
  try {
    bp::preprocess(*bt::render(flatScene()), config);
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kBadConfig);
    EXPECT_NE(std::string(e.what()).find("voxel_leaf_size"), std::string::npos);
  }
}

TEST(EuclideanClusters, ChainsBlobsAndSizeLimits) {
  // A chain of 40 points 19 mm apart (one cluster at 20 mm tolerance, 40 singletons at
  // 10 mm), and a 5x5x5 blob (5 mm lattice) 30 mm beyond the chain's end.
  bp::Cloud cloud;
  for (int i = 0; i < 40; ++i) cloud.push_back(bp::Point(0.019f * i, 0.0f, 0.5f));
  const float x0 = 0.019f * 39 + 0.030f + 0.02f;  // blob's near face 30 mm away
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) cloud.push_back(bp::Point(x0 - 0.005f * i, 0.005f * j, 0.5f + 0.005f * k));
  auto clusters = bp::euclideanClusters(cloud, 0.02, 1, 1000);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 125u);  // largest first
  EXPECT_EQ(clusters[0].front(), 40);    // indices sorted
  EXPECT_EQ(clusters[1].size(), 40u);
  EXPECT_TRUE(std::is_sorted(clusters[1].begin(), clusters[1].end()));
  // 10 mm: the chain falls apart into singletons, which min_size 2 drops.
  clusters = bp::euclideanClusters(cloud, 0.01, 2, 1000);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].size(), 125u);
  // max_size drops the blob; 35 mm joins everything.
  EXPECT_EQ(bp::euclideanClusters(cloud, 0.02, 1, 100).size(), 1u);
  EXPECT_EQ(bp::euclideanClusters(cloud, 0.035, 1, 1000).front().size(), 165u);
  // Negative coordinates and an empty cloud.
  bp::Cloud mirrored;
  for (const auto& p : cloud.points) mirrored.push_back(bp::Point(-p.x, -p.y, -p.z));
  EXPECT_EQ(bp::euclideanClusters(mirrored, 0.02, 1, 1000).size(), 2u);
  EXPECT_TRUE(bp::euclideanClusters(bp::Cloud(), 0.02, 1, 1000).empty());
}

TEST(ClusterExclusion, PassesOverAnExcludedBagAndSaysWhenNoneIsLeft) {
  // Two boxes on the table: the larger is the bag until its centre is excluded.
  bt::Scene scene;
  scene.boxes.push_back(bt::boxOnTable(scene, {-0.12f, 0.0f}, {0.16f, 0.12f, 0.04f}, 0.0f));
  scene.boxes.push_back(bt::boxOnTable(scene, {0.12f, 0.0f}, {0.10f, 0.08f, 0.04f}, 0.0f));
  const bp::Cloud::Ptr cloud = bt::render(scene);
  bp::PreprocessConfig config;
  config.keep_nearest_fraction = 1.0;
  auto centre = [](const bp::Cloud& c) {
    Eigen::Vector3f m = Eigen::Vector3f::Zero();
    for (const auto& p : c.points) m += p.getVector3fMap();
    return Eigen::Vector3f(m / static_cast<float>(c.size()));
  };
  const bp::PreprocessResult first = bp::preprocess(*cloud, config);
  ASSERT_EQ(first.clusters, 2);
  EXPECT_EQ(first.excluded_clusters, 0);
  const Eigen::Vector3f big = centre(*first.bag_cloud);
  EXPECT_LT((big - scene.boxes[0].centre).norm(), 0.04f);  // top face + sides: above the centre
  // A point 3 cm from the big box's cluster centroid (a failed grasp on it): the other box.
  config.exclude_points = {big + Eigen::Vector3f(0.03f, 0.0f, 0.0f)};
  const bp::PreprocessResult second = bp::preprocess(*cloud, config);
  EXPECT_EQ(second.excluded_clusters, 1);
  EXPECT_LT((centre(*second.bag_cloud) - scene.boxes[1].centre).norm(), 0.04f);
  // Both excluded: kNoCluster, saying why.
  config.exclude_points.push_back(centre(*second.bag_cloud));
  try {
    bp::preprocess(*cloud, config);
    FAIL() << "no exception";
  } catch (const bp::PerceptionError& e) {
    EXPECT_EQ(e.code(), bp::ErrorCode::kNoCluster);
    EXPECT_NE(std::string(e.what()).find("exclude_radius"), std::string::npos);
  }
}

// The peer strategies' fast contact loop against a brute-force reference: every point
// against every other for the cup patch, a two-pass PCA, SuctionNet's published seal and
// wrench (peer_strategies.h) at every contact, all ranked. The column grid must find the same
// points as the k-d tree's float radius test, and suctionnet's wrench-ordered early stop
// must list the same candidates with the same scores, on synthetic bags (heavy: the stop
// cuts early; light: it cannot) and on the real captures' clusters.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>

#include "bag_perception/grasp.h"
#include "bag_perception/peer_strategies.h"
#include "bag_perception/preprocess.h"

namespace bp = bag_perception;

namespace {

constexpr float kTableZ = 0.8f;

struct Neighbourhood {
  std::vector<int> reach, inside;
};

// The k-d tree's criterion (PCL radiusSearch over FLANN's L2_Simple): float squared distance,
// query minus point, summed x, y, z; strictly below the float of the squared double radius.
Neighbourhood bruteForce(const bp::Cloud& cloud, int q, double radius, double margin) {
  const float sq_reach = static_cast<float>((radius + margin) * (radius + margin));
  const float sq_radius = static_cast<float>(radius * radius);
  const bp::Point& c = cloud.points[q];
  Neighbourhood n;
  for (std::size_t j = 0; j < cloud.size(); ++j) {
    const bp::Point& p = cloud.points[j];
    const float dx = c.x - p.x, dy = c.y - p.y, dz = c.z - p.z;
    float sq = dx * dx;
    sq += dy * dy;
    sq += dz * dz;
    if (sq < sq_reach) n.reach.push_back(static_cast<int>(j));
    if (sq < sq_reach && sq <= sq_radius) n.inside.push_back(static_cast<int>(j));
  }
  return n;
}

// Two-pass PCA about the mean, the iterative eigensolver: the smallest axis, toward the viewpoint.
Eigen::Vector3f referenceNormal(const bp::Cloud& cloud, const std::vector<int>& inside, const Eigen::Vector3f& viewpoint,
                                const Eigen::Vector3f& contact) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : inside) mean += cloud.points[i].getVector3fMap().cast<double>();
  mean /= static_cast<double>(inside.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i : inside) {
    const Eigen::Vector3d d = cloud.points[i].getVector3fMap().cast<double>() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance / static_cast<double>(inside.size()));
  Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>().normalized();
  return normal.dot(viewpoint - contact) < 0.0f ? Eigen::Vector3f(-normal) : normal;
}

struct Reference {
  int index;
  float score;
  int neighbours;
  Eigen::Vector3f normal;
};

// Every contact scored, best first (score, then cloud order), the list's length kept.
std::vector<Reference> referenceSuctionNet(const bp::Cloud::Ptr& bag, const bp::PlaneModel& table,
                                           const bp::GraspConfig& config) {
  const double r = config.scoring.query_radius;
  const bp::SuctionNetConfig& sn = config.suctionnet;
  const bp::BagMassEstimate mass = bp::estimateBagMass(*bag, table, config.mass);
  std::vector<Reference> all;
  for (std::size_t q = 0; q < bag->size(); ++q) {
    const Neighbourhood n = bruteForce(*bag, static_cast<int>(q), r, sn.rim_band);
    if (static_cast<int>(n.inside.size()) <= config.scoring.min_neighbours || n.inside.size() < 3) continue;
    const Eigen::Vector3f contact = bag->points[q].getVector3fMap();
    const Eigen::Vector3f normal = referenceNormal(*bag, n.inside, config.normals.viewpoint, contact);
    const double seal = bp::suctionNetSeal(*bag, n.reach, contact, normal, r, sn).seal;
    const float score = static_cast<float>(seal * bp::suctionNetWrench(contact, mass, table.normal, r, sn));
    if (seal > 0.0 && score > 0.0f) all.push_back({static_cast<int>(q), score, static_cast<int>(n.inside.size()), normal});
  }
  std::sort(all.begin(), all.end(), [](const Reference& a, const Reference& b) {
    return a.score != b.score ? a.score > b.score : a.index < b.index;
  });
  all.resize(std::min<std::size_t>(all.size(), config.scoring.max_candidates));
  return all;
}

// Rank by rank the same contact and score; a different contact only where the reference
// holds it with the same score to rounding (a tie the rounding can order either way).
void expectSameList(const bp::GraspResult& fast, const std::vector<Reference>& reference) {
  ASSERT_EQ(fast.candidates.size(), reference.size());
  ASSERT_FALSE(reference.empty());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const bp::GraspCandidate& c = fast.candidates[i];
    EXPECT_NEAR(c.score, reference[i].score, 1e-5f) << "rank " << i;
    if (c.index == reference[i].index) {
      EXPECT_EQ(c.neighbours, reference[i].neighbours) << "rank " << i;
      EXPECT_LT((c.normal - reference[i].normal).norm(), 1e-4f) << "rank " << i;
      continue;
    }
    const auto same = std::find_if(reference.begin(), reference.end(), [&](const Reference& r) {
      return r.index == c.index && std::abs(r.score - reference[i].score) <= 1e-5f;
    });
    EXPECT_NE(same, reference.end()) << "rank " << i << ": contact " << c.index << " is not the reference's "
                                     << reference[i].index << " nor a tie with it";
  }
}

// A filled bag lying on the table: a pillow z = h (1 - (x/a)^2)(1 - (y/b)^2) on the 5 mm
// lattice, each point jittered inside its voxel as a voxel centroid is, tilted about y.
bp::Cloud::Ptr pillow(float a, float b, float h, float tilt, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.002f, 0.002f);
  auto cloud = bp::Cloud::Ptr(new bp::Cloud);
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(tilt, Eigen::Vector3f::UnitY()).toRotationMatrix();
  for (float x = -a; x <= a; x += 0.005f) {
    for (float y = -b; y <= b; y += 0.005f) {
      const float height = h * (1.0f - (x / a) * (x / a)) * (1.0f - (y / b) * (y / b));
      const Eigen::Vector3f local(x + jitter(rng), y + jitter(rng), -height + jitter(rng));
      const Eigen::Vector3f p = turn * local + Eigen::Vector3f(0.01f, -0.02f, kTableZ - 0.002f);
      bp::Point point;
      point.x = p.x();
      point.y = p.y();
      point.z = p.z();
      cloud->push_back(point);
    }
  }
  return cloud;
}

bp::PlaneModel cameraTable() {
  bp::PlaneModel table;
  table.normal = Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  table.d = kTableZ;
  return table;
}

bp::GraspConfig suctionNet() {
  bp::GraspConfig config;
  config.strategy = "suctionnet";
  return config;
}

// The finder's patch of every contact: the reference's points (as sets) and plane.
void expectSamePatches(const bp::Cloud::Ptr& cloud, double radius, double margin, int min_neighbours) {
  bp::CupPatchFinder finder(cloud, radius, margin, min_neighbours, Eigen::Vector3f::Zero());
  int found = 0;
  for (std::size_t q = 0; q < cloud->size(); ++q) {
    Neighbourhood n = bruteForce(*cloud, static_cast<int>(q), radius, margin);
    bp::CupPatch patch;
    const bool expected = static_cast<int>(n.inside.size()) > min_neighbours && n.inside.size() >= 3;
    ASSERT_EQ(finder.find(static_cast<int>(q), &patch), expected) << "contact " << q;
    if (!expected) continue;
    ++found;
    std::vector<int> reach = *patch.reach;
    std::sort(reach.begin(), reach.end());
    ASSERT_EQ(reach, n.reach) << "contact " << q;
    EXPECT_EQ(patch.points, static_cast<int>(n.inside.size()));
    EXPECT_LT((patch.normal - referenceNormal(*cloud, n.inside, Eigen::Vector3f::Zero(), patch.position)).norm(), 1e-4f);
  }
  EXPECT_GT(found, static_cast<int>(cloud->size()) / 2);
}

}  // namespace

TEST(CupPatchFinder, SamePointsAsBruteForceOnPillowsAndAWideScatter) {
  expectSamePatches(pillow(0.10f, 0.06f, 0.03f, 0.0f, 1), 0.025, 0.005, 20);
  expectSamePatches(pillow(0.12f, 0.07f, 0.05f, 0.5f, 2), 0.025, 0.0, 20);
  // Points metres apart and a dense cluster: the grid widens its columns past 2^20 of them.
  bp::Cloud::Ptr scatter = pillow(0.05f, 0.05f, 0.02f, 0.0f, 3);
  for (float x : {-30.0f, 40.0f}) {
    bp::Point p;
    p.x = x;
    p.y = -x;
    p.z = 2.0f;
    scatter->push_back(p);
  }
  expectSamePatches(scatter, 0.025, 0.005, 20);
}

TEST(CupPatchFinder, NonFinitePointsHaveNoPatchAndAreNoNeighbour) {
  bp::Cloud::Ptr cloud = pillow(0.05f, 0.05f, 0.02f, 0.0f, 4);
  bp::Point nan_point;
  nan_point.x = nan_point.y = nan_point.z = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back(nan_point);
  bp::CupPatchFinder finder(cloud, 0.025, 0.005, 20, Eigen::Vector3f::Zero());
  bp::CupPatch patch;
  EXPECT_FALSE(finder.find(static_cast<int>(cloud->size()) - 1, &patch));
  ASSERT_TRUE(finder.find(0, &patch));
  EXPECT_EQ(std::count(patch.reach->begin(), patch.reach->end(), static_cast<int>(cloud->size()) - 1), 0);
}

// Heavy bags (the wrench ordering stops early) and light ones (a density of 100 kg/m^3, the
// least allowed: wrench near 1 everywhere, nearly every contact is scored).
TEST(SuctionNetFastPath, SameListAsScoringEveryContactOnSyntheticBags) {
  const struct {
    float a, b, h, tilt;
    double density;
  } bags[] = {{0.10f, 0.06f, 0.03f, 0.0f, 917.0},
              {0.12f, 0.07f, 0.04f, 0.35f, 917.0},
              {0.08f, 0.05f, 0.02f, -0.2f, 100.0},
              {0.11f, 0.06f, 0.035f, 0.1f, 100.0}};
  unsigned seed = 10;
  for (const auto& bag : bags) {
    SCOPED_TRACE("pillow seed " + std::to_string(seed));
    const bp::Cloud::Ptr cloud = pillow(bag.a, bag.b, bag.h, bag.tilt, seed++);
    bp::GraspConfig config = suctionNet();
    config.mass.density = bag.density;
    expectSameList(bp::computeCloudGrasps(cloud, cameraTable(), config), referenceSuctionNet(cloud, cameraTable(), config));
  }
}

// A flat plate on the exact lattice, 20 mm high: every inner contact seals 1, and contacts
// mirrored about the centroid share their wrench, so the list is decided by ties in score
// (the earlier contact first) right where the wrench ordering stops.
TEST(SuctionNetFastPath, SameListAsScoringEveryContactOnAFlatPlateOfTies) {
  auto cloud = bp::Cloud::Ptr(new bp::Cloud);
  for (int i = -20; i <= 20; ++i) {
    for (int j = -12; j <= 12; ++j) {
      bp::Point p;
      p.x = 0.0025f + i * 0.005f;
      p.y = 0.0025f + j * 0.005f;
      p.z = kTableZ - 0.02f;
      cloud->push_back(p);
    }
  }
  const bp::GraspConfig config = suctionNet();
  const bp::GraspResult fast = bp::computeCloudGrasps(cloud, cameraTable(), config);
  expectSameList(fast, referenceSuctionNet(cloud, cameraTable(), config));
  EXPECT_NEAR(fast.candidates.front().score, 1.0f, 1e-5f);
}

TEST(SuctionNetFastPath, SameListAsScoringEveryContactOnRealCaptures) {
  const char* env = std::getenv("BAGPICK_REAL_DATA");
  const std::string dir = env != nullptr && *env != '\0' ? env : BAGPICK_DEFAULT_REAL_DATA;
  for (const std::string name : {"table_scene_mug_stereo_textured", "milk_cartoon_all_small_clorox"}) {
    const std::string path = dir + "/" + name + ".pcd";
    if (!std::ifstream(path).good()) GTEST_SKIP() << "real captures not found at " << path << " (set BAGPICK_REAL_DATA)";
    SCOPED_TRACE(name);
    bp::Cloud cloud;
    ASSERT_EQ(pcl::io::loadPCDFile(path, cloud), 0);
    bp::PreprocessConfig pre_config;
    pre_config.keep_nearest_fraction = 1.0;  // the suctionnet preset's
    const bp::PreprocessResult pre = bp::preprocess(cloud, pre_config);
    expectSamePatches(pre.bag_cloud, 0.025, 0.005, 20);
    const bp::GraspConfig config = suctionNet();
    expectSameList(bp::computeCloudGrasps(pre.bag_cloud, pre.table, config),
                   referenceSuctionNet(pre.bag_cloud, pre.table, config));
  }
}

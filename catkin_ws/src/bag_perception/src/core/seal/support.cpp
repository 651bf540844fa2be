#include "bag_perception/seal/support.h"

#include <limits>

#include "bag_perception/preprocess.h"

namespace bag_perception {
namespace seal {

namespace {

// Smaller clusters are not searched for a support.
constexpr std::size_t kMinClusterPoints = 50;
// The support's RANSAC (preprocess's fitTablePlane): on every 4th point, since a support
// is large; a 6 mm band and 100 iterations.
constexpr int kSampleStride = 4;
constexpr double kPlaneBand = 0.006;
constexpr int kPlaneIterations = 100;
// A support has at least this many points above it and this many times more above than
// below; a bag's own top face has the body sides and the flange below it.
constexpr int kMinPointsAbove = 50;
constexpr int kAboveToBelow = 4;
constexpr int kMinBagPoints = 30;

// The RANSAC plane of every kSampleStride-th point, normal toward the viewpoint; false when
// it holds less than support_min_fraction of those points.
bool fitSupportPlane(const Cloud& cloud, const Eigen::Vector3f& viewpoint, const SealAwareConfig& config,
                     PlaneModel* plane) {
  Cloud::Ptr samples(new Cloud);
  for (std::size_t i = 0; i < cloud.size(); i += kSampleStride) samples->push_back(cloud.points[i]);
  PreprocessConfig ransac;
  ransac.plane_distance_threshold = kPlaneBand;
  ransac.plane_max_iterations = kPlaneIterations;
  ransac.viewpoint = viewpoint;
  try {
    *plane = fitTablePlane(samples, ransac);
  } catch (const PerceptionError& e) {
    if (e.code() != ErrorCode::kNoPlane) throw;
    return false;
  }
  return plane->inliers >= config.support_min_fraction * static_cast<double>(samples->size());
}

bool bagLiesOnPlane(const Cloud& cloud, const PlaneModel& plane, float clearance) {
  int above = 0, below = 0;
  for (const auto& p : cloud.points) {
    const float s = plane.signedDistance(p.getVector3fMap());
    if (s > clearance) ++above;
    else if (s < -clearance) ++below;
  }
  return above >= kMinPointsAbove && above >= kAboveToBelow * below;
}

// The largest Euclidean cluster of the points more than clearance above the plane; null
// when there is none.
Cloud::Ptr largestClusterAbove(const Cloud& cloud, const PlaneModel& plane, float clearance, double tolerance) {
  Cloud::Ptr rest(new Cloud);
  for (const auto& p : cloud.points) {
    if (plane.signedDistance(p.getVector3fMap()) > clearance) rest->push_back(p);
  }
  const std::vector<std::vector<int>> clusters =
      euclideanClusters(*rest, tolerance, kMinBagPoints, std::numeric_limits<int>::max());
  if (clusters.empty()) return nullptr;
  Cloud::Ptr out(new Cloud);
  out->reserve(clusters.front().size());
  for (int i : clusters.front()) out->push_back(rest->points[i]);
  out->header = cloud.header;
  return out;
}

}  // namespace

SupportRemoval removeSupport(const Cloud::ConstPtr& cloud, const Eigen::Vector3f& viewpoint,
                             const SealAwareConfig& config) {
  SupportRemoval none;
  none.body = cloud;
  if (cloud->size() < kMinClusterPoints) return none;
  PlaneModel plane;
  if (!fitSupportPlane(*cloud, viewpoint, config, &plane)) return none;
  const float clearance = static_cast<float>(config.support_clearance);
  if (!bagLiesOnPlane(*cloud, plane, clearance)) return none;
  Cloud::Ptr body = largestClusterAbove(*cloud, plane, clearance, config.cluster_tolerance);
  if (!body) return none;
  SupportRemoval removal;
  removal.body = body;
  removal.removed = true;
  removal.normal = plane.normal;
  return removal;
}

}  // namespace seal
}  // namespace bag_perception

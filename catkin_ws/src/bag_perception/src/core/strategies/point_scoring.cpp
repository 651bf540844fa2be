// PointScoringStrategy: the per-point flow the paper's three cloud strategies share.
#include "bag_perception/point_scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bag_perception/grasp.h"
#include "bag_perception/stage_timer.h"

namespace bag_perception {

float angleBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.dot(b), -1.0f, 1.0f));
}

PointScores PointScoringStrategy::score(const SurfaceFeatures& features, const Eigen::Vector3f& table_normal,
                                        double query_radius) const {
  const Cloud& cloud = *features.points;
  const NormalCloud& normals = *features.normals;
  const std::size_t n = cloud.size();
  if (needsSmallPlanes() && features.small_plane_curvature.size() != n) {
    throw PerceptionError(ErrorCode::kBadConfig, "ascc needs features computed with small planes");
  }
  const Eigen::Vector3f z_ref = table_normal.normalized();
  PointScores scores;
  scores.score.assign(n, std::numeric_limits<float>::quiet_NaN());
  scores.neighbours.assign(n, 0);
  std::vector<int> sphere;
  std::vector<float> sq_dist;
  for (std::size_t q = 0; q < n; ++q) {
    const Eigen::Vector3f n_q = normals.points[q].getNormalVector3fMap();
    if (!n_q.allFinite()) continue;
    features.tree->radiusSearch(cloud.points[q], query_radius, sphere, sq_dist);
    double sum = 0.0;
    int k = 0;
    for (int i : sphere) {
      const Eigen::Vector3f n_i = normals.points[i].getNormalVector3fMap();
      if (!n_i.allFinite()) continue;
      sum += neighbourError(features, n_q, n_i, z_ref, i);
      ++k;
    }
    scores.neighbours[q] = k;
    if (k > 0) scores.score[q] = static_cast<float>(sum / k);
  }
  return scores;
}

GraspResult PointScoringStrategy::graspBag(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                                           const GraspConfig& config, const BoxPrior*) const {
  GraspResult result;
  StageTimer timer(&result.timings);
  const SurfaceFeatures features = computeSurfaceFeatures(bag_cloud, config.normals, needsSmallPlanes());
  timer.mark("normals");
  const PointScores scores = score(features, table.normal, config.scoring.query_radius);
  timer.mark("scoring");
  result.candidates = selectCandidates(features, scores, config.scoring);
  timer.mark("selection");
  return result;
}

PointScores scorePoints(const SurfaceFeatures& features, const std::string& strategy,
                        const Eigen::Vector3f& table_normal, double query_radius) {
  const auto* scoring = dynamic_cast<const PointScoringStrategy*>(&strategyNamed(strategy));
  if (scoring == nullptr) {
    throw PerceptionError(ErrorCode::kBadConfig, strategy + " does not score cloud points one by one");
  }
  return scoring->score(features, table_normal, query_radius);
}

}  // namespace bag_perception

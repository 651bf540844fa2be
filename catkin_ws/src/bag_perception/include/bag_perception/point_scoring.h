// The paper's per-point strategies as one base: normals (eq. 2-3), the mean of a per-neighbour
// error over the r_q sphere around each point, eq. 8's selection. A subclass gives the error
// one neighbour adds (Normal Error eq. 7, Z-Error eq. 9, ASCC eq. 11).
#pragma once

#include <string>

#include "bag_perception/grasp_strategy.h"
#include "bag_perception/normals.h"
#include "bag_perception/strategies.h"

namespace bag_perception {

class PointScoringStrategy : public GraspStrategy {
 public:
  StrategyInputs inputs() const override { return {}; }
  GraspResult graspBag(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table, const GraspConfig& config,
                       const BoxPrior* box) const override;
  // Per-point mean error over the r_q sphere; table_normal is ZE's reference.
  PointScores score(const SurfaceFeatures& features, const Eigen::Vector3f& table_normal, double query_radius) const;

 protected:
  // The features need the small-plane curvature (ASCC's eq. 10).
  virtual bool needsSmallPlanes() const { return false; }
  // What neighbour i (unit normal n_i) adds to the mean at a point of unit normal n_q;
  // z_ref is the table normal.
  virtual float neighbourError(const SurfaceFeatures& features, const Eigen::Vector3f& n_q,
                               const Eigen::Vector3f& n_i, const Eigen::Vector3f& z_ref, int i) const = 0;
};

// Angle (rad) between two unit vectors.
float angleBetween(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

// The named strategy's per-point scores; kBadConfig when it does not score points one by one.
PointScores scorePoints(const SurfaceFeatures& features, const std::string& strategy,
                        const Eigen::Vector3f& table_normal, double query_radius);

}  // namespace bag_perception

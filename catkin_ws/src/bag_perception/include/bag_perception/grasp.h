// One call per frame for the cloud strategies: normals, per-point score, eq. 8 selection.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/box_grasp.h"
#include "bag_perception/normals.h"
#include "bag_perception/seal_aware.h"
#include "bag_perception/strategies.h"

namespace bag_perception {

struct GraspConfig {
  Strategy strategy = Strategy::kNormalError;
  NormalConfig normals;
  ScoringConfig scoring;
  BoxGraspConfig box;
  SealAwareConfig seal;
};

std::string validate(const GraspConfig& config);

struct GraspResult {
  std::vector<GraspCandidate> candidates;  // best first
  std::vector<SealAwareTerms> seal_terms;  // seal_aware only: the reasons, same order
  // seal_aware only: the cluster it worked on (after support removal) and what it did.
  Cloud::Ptr seal_body_cloud;
  bool seal_support_removed = false;
  int seal_evaluated = 0;
  Eigen::Vector3f seal_centre_of_mass = Eigen::Vector3f::Zero();
  StageTimings timings;
};

// NE / ZE / ASCC / seal_aware on the preprocessed bag cloud; the table normal is ZE's
// reference. `box` (seal_aware only, may be null) adds a detector's box.
GraspResult computeCloudGrasps(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                               const GraspConfig& config, const BoxPrior* box = nullptr);

}  // namespace bag_perception

// One call per frame for the cloud strategies: normals, per-point score, eq. 8 selection.
#pragma once

#include <string>
#include <vector>

#include "bag_perception/box_grasp.h"
#include "bag_perception/normals.h"
#include "bag_perception/strategies.h"

namespace bag_perception {

struct GraspConfig {
  Strategy strategy = Strategy::kNormalError;
  NormalConfig normals;
  ScoringConfig scoring;
  BoxGraspConfig box;
};

std::string validate(const GraspConfig& config);

struct GraspResult {
  std::vector<GraspCandidate> candidates;  // best first
  StageTimings timings;
};

// NE / ZE / ASCC on the preprocessed bag cloud; the table normal is ZE's reference.
GraspResult computeCloudGrasps(const Cloud::ConstPtr& bag_cloud, const PlaneModel& table,
                               const GraspConfig& config);

}  // namespace bag_perception

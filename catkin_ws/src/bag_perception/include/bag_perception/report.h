// JSON view of a pipeline run, used by the CLI (and so by tests and benchmarks).
#pragma once

#include <nlohmann/json.hpp>

#include "bag_perception/box_grasp.h"
#include "bag_perception/grasp.h"
#include "bag_perception/preprocess.h"
#include "bag_perception/seal/terms.h"

namespace bag_perception {

nlohmann::json toJson(const GraspCandidate& candidate);
nlohmann::json toJson(const PlaneModel& plane);
nlohmann::json toJson(const StageTimings& timings);
nlohmann::json toJson(const SealAwareTerms& terms);

}  // namespace bag_perception

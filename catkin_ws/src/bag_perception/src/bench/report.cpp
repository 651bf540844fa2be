#include "bag_perception/report.h"

#include <cmath>

#include "bag_perception/orientation.h"

namespace bag_perception {

namespace {

nlohmann::json quaternionJson(const Eigen::Quaterniond& q) {
  return {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
}

nlohmann::json vectorJson(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json toJson(const GraspCandidate& c) {
  const Eigen::Vector3d n = c.normal.cast<double>();
  return {{"position", vectorJson(c.position)},
          {"normal", vectorJson(c.normal)},
          {"quaternion_eq6", quaternionJson(paperQuaternion(n))},
          {"bag_frame_quaternion", quaternionJson(bagFrameOrientation(n))},
          {"approach_quaternion", quaternionJson(approachOrientation(n))},
          {"score", c.score},
          {"neighbours", c.neighbours}};
}

nlohmann::json toJson(const PlaneModel& plane) {
  const Eigen::Vector4f k = plane.coefficients();
  return {{"coefficients", {k[0], k[1], k[2], k[3]}}, {"inliers", plane.inliers}};
}

nlohmann::json toJson(const SealAwareTerms& t) {
  nlohmann::json out = {{"valid", t.valid}, {"reasons", t.reasons}};
  // An infinite term (a degenerate rim fit) is null: JSON has no infinity.
  forEachSealTerm([&](const char* name, float v) { out[name] = std::isfinite(v) ? nlohmann::json(v) : nullptr; }, t);
  return out;
}

nlohmann::json toJson(const StageTimings& timings) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& stage : timings) out[stage.first] = stage.second;
  return out;
}

}  // namespace bag_perception

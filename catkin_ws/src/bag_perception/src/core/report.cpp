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
  auto finite = [](float v) -> nlohmann::json { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"valid", t.valid},
          {"reasons", t.reasons},
          {"boundary_distance", finite(t.boundary_distance)},
          {"body_distance", finite(t.body_distance)},
          {"rim_coverage", finite(t.rim_coverage)},
          {"rim_rms", finite(t.rim_rms)},
          {"rim_max_deviation", finite(t.rim_max_deviation)},
          {"perimeter_stretch", finite(t.perimeter_stretch)},
          {"support_angle", finite(t.support_angle)},
          {"hole_fraction", finite(t.hole_fraction)},
          {"interior_rise", finite(t.interior_rise)},
          {"approach_angle", finite(t.approach_angle)},
          {"moment_arm", finite(t.moment_arm)},
          {"seal_cost", finite(t.seal_cost)},
          {"hold_cost", finite(t.hold_cost)},
          {"angle_cost", finite(t.angle_cost)},
          {"total", finite(t.total)}};
}

nlohmann::json toJson(const StageTimings& timings) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& stage : timings) out[stage.first] = stage.second;
  return out;
}

}  // namespace bag_perception

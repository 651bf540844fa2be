// Shared types of the bag_perception core (PCL + Eigen, no ROS).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace bag_perception {

// Geometry only: colour plays no part in the grasp search, and XYZ keeps copies small.
using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using NormalCloud = pcl::PointCloud<pcl::Normal>;

enum class ErrorCode {
  kBadConfig,
  kEmptyInput,
  kNoValidPoints,
  kNoPlane,
  kNoCluster,
  kNoCandidate,
  kNotOrganized,
  kBoxOutsideImage,
  kNoValidPixel,
  kMalformedCloud,
  kMalformedTable,
  kMalformedBoxes,
};

const char* toString(ErrorCode code);

// Every failure of the core is one of these, with a message a user can act on.
class PerceptionError : public std::runtime_error {
 public:
  PerceptionError(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// Table plane n·p + d = 0 with |n| = 1 and n pointing toward the camera.
struct PlaneModel {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.0f;
  int inliers = 0;

  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
  Eigen::Vector4f coefficients() const { return {normal.x(), normal.y(), normal.z(), d}; }
};

// Wall-clock milliseconds per named stage, in execution order.
using StageTimings = std::vector<std::pair<std::string, double>>;

}  // namespace bag_perception

// Common value types of the ur5_suction_control core (no ROS).
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>
#include "ur5_suction_control/causes.h"

namespace ur5sc {

constexpr int kDof = 6;
using JointVector = Eigen::Matrix<double, kDof, 1>;
using Pose = Eigen::Isometry3d;

// Outcome of a check or a step: ok, or the cause (bag_msgs/PickCause, typed) + a
// human-readable detail.
struct Status {
  bool ok = true;
  Cause cause = Cause::kNone;
  std::string detail;
  static Status Ok() { return Status(); }
  static Status Fail(Cause cause, const std::string& detail) {
    Status s;
    s.ok = false;
    s.cause = cause;
    s.detail = detail;
    return s;
  }
};

// Pose from position + quaternion (x, y, z, w); the quaternion is normalised.
Pose makePose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
std::string formatJoints(const JointVector& q);

}  // namespace ur5sc

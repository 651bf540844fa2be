#include "ur5_suction_control/types.h"
#include <cstdio>

namespace ur5sc {

Pose makePose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

std::string formatJoints(const JointVector& q) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "[%.4f, %.4f, %.4f, %.4f, %.4f, %.4f]", q[0], q[1], q[2],
                q[3], q[4], q[5]);
  return buf;
}

}  // namespace ur5sc

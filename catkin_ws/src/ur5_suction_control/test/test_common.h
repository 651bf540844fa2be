#pragma once
#include <random>
#include "ur5_suction_control/pick_sequence.h"

namespace ur5sc_test {
inline std::shared_ptr<ur5sc::RobotModel> model(const std::string& tip = "suction_cup") {
  return ur5sc::RobotModel::fromFile(UR5SC_DEFAULT_URDF, "base_link", tip);
}
inline ur5sc::ControllerConfig config() { return ur5sc::loadControllerConfig(UR5SC_DEFAULT_CONFIG); }
inline ur5sc::JointVector randomJoints(const ur5sc::RobotModel& m, std::mt19937& r) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ur5sc::JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = m.lower()[i] + u(r) * (m.upper()[i] - m.lower()[i]);
  return q;
}
inline ur5sc::Pose down(double x, double y, double z) {  // tool +z pointing down
  return ur5sc::makePose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(0, 1, 0, 0));
}
}  // namespace ur5sc_test

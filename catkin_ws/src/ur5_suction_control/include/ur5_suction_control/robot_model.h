// URDF (urdfdom) -> KDL chain at run time; FK, Jacobian, joint limits and the link
// collision capsules taken from the URDF's cylinder/sphere collision elements.
// ROS-free: the URDF -> KDL::Tree conversion is done here on urdfdom directly, because
// Debian's kdl_parser links roscpp/rosconsole (a gtest checks equality with kdl_parser).
#pragma once
#include <kdl/chain.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <memory>
#include "ur5_suction_control/types.h"

namespace ur5sc {

// Build a KDL tree from URDF XML; throws std::runtime_error on a parse error.
KDL::Tree kdlTreeFromUrdf(const std::string& urdf_xml, std::string* root_name = nullptr);

struct Capsule {
  std::string link;
  int frame_index = -1;  // index into RobotModel::linkFrames() (0 = root/base)
  Eigen::Vector3d p0, p1;  // axis end points in the link frame
  double radius = 0.0;
};

class RobotModel {
 public:
  // Throws std::runtime_error naming the problem (parse error, missing frame, dof != 6).
  RobotModel(const std::string& urdf_xml, const std::string& base_frame,
             const std::string& tip_frame);
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;
  // Not thread-safe (KDL solver scratch state): one instance per thread.
  static std::shared_ptr<RobotModel> fromFile(const std::string& urdf_path,
                                              const std::string& base_frame,
                                              const std::string& tip_frame);

  const KDL::Chain& chain() const { return chain_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const JointVector& lower() const { return lower_; }
  const JointVector& upper() const { return upper_; }
  const JointVector& velocityLimits() const { return vel_limits_; }
  const std::string& baseFrame() const { return base_; }
  const std::string& tipFrame() const { return tip_; }

  Pose fk(const JointVector& q) const;  // base -> tip
  // Frames of the root (index 0) and of every chain segment's child link, in base.
  std::vector<Pose> linkFrames(const JointVector& q) const;
  const std::vector<std::string>& linkNames() const { return link_names_; }
  Eigen::Matrix<double, 6, 6> jacobian(const JointVector& q) const;  // at tip, base axes
  // Pose of frame `link` in base (one of linkNames()); throws if unknown.
  Pose linkPose(const JointVector& q, const std::string& link) const;
  const std::vector<Capsule>& capsules() const { return capsules_; }
  bool withinLimits(const JointVector& q, double tol = 1e-9) const;

 private:
  KDL::Chain chain_;
  std::string base_, tip_;
  std::vector<std::string> joint_names_, link_names_;
  JointVector lower_, upper_, vel_limits_;
  std::vector<Capsule> capsules_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_solver_;
};

}  // namespace ur5sc

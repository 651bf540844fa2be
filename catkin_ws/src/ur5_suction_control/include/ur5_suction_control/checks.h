// Singularity, collision and safety-envelope checks (ROS-free).
#pragma once
#include <memory>
#include "ur5_suction_control/backend.h"
#include "ur5_suction_control/robot_model.h"
#include "ur5_suction_control/trajectory.h"
#include "ur5_suction_control/ur_dh.h"

namespace ur5sc {

struct SingularityConfig {
  double min_abs_sin_q5 = 0.05;
  double min_abs_sin_q3 = 0.05;
  double min_wrist_center_radius = 0.08;  // m
  double min_manipulability = 1e-3;
};

struct Box {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // full edge lengths, axis-aligned
};

struct CollisionConfig {
  double margin = 0.01;
  double table_z = 0.0;
  std::vector<std::string> table_exempt_links{"base_link", "shoulder_link"};
  double path_joint_step = 0.02;
  std::vector<Box> boxes;
};

struct SafetyConfig {
  Eigen::Vector3d workspace_min{-0.9, -0.9, 0.0};
  Eigen::Vector3d workspace_max{0.9, 0.9, 1.0};
  double min_tcp_height = 0.0;  // above the table plane
  double table_z = 0.0;
};

// Named singularity measures at q.
struct SingularityMeasures {
  double abs_sin_q5, abs_sin_q3, wrist_center_radius, manipulability;
};
SingularityMeasures singularityMeasures(const RobotModel& model, const JointVector& q,
                                        const DhParams& dh = DhParams());
// "singular" with the measure that failed, or ok.
Status checkSingularity(const RobotModel& model, const JointVector& q,
                        const SingularityConfig& cfg, const DhParams& dh = DhParams());

// Distance between segment [a, b] and an axis-aligned box (0 if they intersect).
double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Box& box);

class CollisionChecker {
 public:
  CollisionChecker(std::shared_ptr<const RobotModel> model, const CollisionConfig& cfg);
  // "collision" naming the link and the obstacle, or ok.
  Status check(const JointVector& q) const;
  // Every configuration of the joint polyline, densified to path_joint_step.
  Status checkPath(const std::vector<JointVector>& path) const;
  const CollisionConfig& config() const { return cfg_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  CollisionConfig cfg_;
  std::vector<bool> table_exempt_;  // per capsule
};

// Targets and executed paths must stay in the configured box and above the table, and
// trajectories within the velocity limits, "whatever sent it".
class SafetyEnvelope {
 public:
  SafetyEnvelope(std::shared_ptr<const RobotModel> model, const SafetyConfig& cfg,
                 const JointVector& max_velocity);
  Status checkTarget(const Pose& tcp) const;  // outside_workspace / below_table
  // TCP of every sample in the envelope, joint speeds within limits (speed_limit).
  Status checkTrajectory(const Trajectory& traj) const;

 private:
  std::shared_ptr<const RobotModel> model_;
  SafetyConfig cfg_;
  JointVector vmax_;
};

// The cup axis (tool +z, pointing into the surface) must lie within max_tilt (rad) of
// straight down, the table normal reversed: a cup pushed sideways or upwards drives the
// arm against the table or the bag off it. approach_not_downward, or ok.
Status checkApproachDirection(const Eigen::Vector3d& approach, double max_tilt);

// The joint state is usable to plan or move from: the newest data was plausible
// (implausible_state), it is at most max_age old (stale_state), and it is finite and
// within the joint limits (implausible_state).
Status checkJointState(const StateSample& s, const RobotModel& model, double max_age);

}  // namespace ur5sc

// What controller_node publishes of the arm: joint_states, vacuum_pressure, the arm's TF
// from KDL forward kinematics (no robot_state_publisher in Debian), tcp_pose, and each
// planned trajectory and suction command. The state shown is the last one set.
#pragma once
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>
#include <memory>
#include <mutex>
#include "ur5_suction_control/config.h"
#include "ur5_suction_control/robot_model.h"
#include "ur5_suction_control/trajectory.h"

namespace ur5sc {

class StatePublisher {
 public:
  StatePublisher(ros::NodeHandle& nh, const ControllerConfig& cfg, std::shared_ptr<RobotModel> tf_model,
                 double publish_rate);
  void setDisplayed(const JointVector& q, double pressure, bool vacuum_on);
  // The displayed state: joint_states, vacuum_pressure, TF and tcp_pose, one stamp.
  void publish();
  // Publishes when `event` or when a publish period has passed since the last.
  void publishIfDue(bool event);
  void publishTrajectory(const Trajectory& t);
  void publishSuction(bool on);

 private:
  void broadcastArm(const JointVector& q, const ros::Time& stamp);
  const ControllerConfig& cfg_;
  std::shared_ptr<RobotModel> tf_model_;
  double publish_rate_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher pub_js_, pub_traj_, pub_suction_, pub_pressure_, pub_tcp_;
  std::mutex disp_mu_, pub_mu_;
  JointVector disp_q_ = JointVector::Zero();
  double disp_p_ = 0.0;
  bool disp_vac_ = false;
  ros::WallTime last_pub_;
};

}  // namespace ur5sc
